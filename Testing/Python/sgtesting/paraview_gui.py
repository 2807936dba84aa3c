"""The ParaView GUI in tests: its settings, and ParaView's own test playback (QtTesting XML)."""

import json
import os
import pathlib
import signal
import subprocess

from sgtesting.images import read_png
from sgtesting.paths import ROOT

GUI_DATA = pathlib.Path(ROOT) / "ParaViewPlugin" / "Testing" / "Data" / "GUI"


def gui_env(tmp_path, env, window_size=None, **extra):
    """The GUI's environment: its own settings (no welcome dialog, which would block a connection to a
    server given on the command line), and nothing from the user's. `window_size` (width, height) sets
    the main window's, which must leave room for a 300 x 300 test view beside the docks."""
    config = pathlib.Path(tmp_path) / "config"
    (config / "ParaView").mkdir(parents=True, exist_ok=True)
    settings = "[General]\nGeneralSettings.ShowWelcomeDialog=false\n"
    if window_size:
        settings += f"\n[MainWindow]\nSize=@Size({window_size[0]} {window_size[1]})\n"
    (config / "ParaView" / "ParaView5.11.0.ini").write_text(settings)
    return dict(env, XDG_CONFIG_HOME=str(config), SPARSEGRID_GUI_OUT=str(tmp_path), **extra)


def run_gui_script(tmp_path, script, result_file, env, server=None, timeout=120):
    """`paraview --script=SCRIPT` (against `server`, a cs:// URL, when given) in the environment `env`
    made by gui_env; returns the GUI's run and its result file's JSON. SCRIPT is a child script that
    writes `result_file` and error.txt into $SPARSEGRID_GUI_OUT (`tmp_path`) as the GUI scripts of
    ParaViewPlugin/Testing/Python/scripts do (gui_refinement.py). The failure shows the GUI's output,
    the traceback it kept and what it wrote so far."""
    command = ["paraview", f"--script={script}"]
    if server:
        command.insert(1, f"--server-url={server}")
        env = dict(env, SPARSEGRID_GUI_SERVER=server)
    result = subprocess.run(command, capture_output=True, text=True, timeout=timeout, env=env)
    error, outcome = pathlib.Path(tmp_path) / "error.txt", pathlib.Path(tmp_path) / result_file
    assert result.returncode == 0, (
        result.stdout + result.stderr + "".join(p.read_text() for p in (error, outcome) if p.exists())
    )
    return result, json.loads(outcome.read_text())


def play_gui_test(script, test_directory, env, server=None, timeout=240):
    """`paraview --test-script=SCRIPT --exit`: the GUI plays the XML events (menus, dialogs, widgets) and
    quits, with status 1 when an event fails (a widget not found, a value a combo box lacks, a pqcheck
    that differs). $PARAVIEW_TEST_ROOT in the script's file names is `test_directory`. The GUI runs in a
    session of its own, killed with everything it started should it outlive `timeout` (a modal dialog
    the script does not expect waits for ever). Returns its output."""
    command = ["paraview", f"--test-directory={test_directory}", f"--test-script={script}", "--exit"]
    if server:
        command.insert(1, f"--server-url={server}")
    log = pathlib.Path(env["SPARSEGRID_GUI_OUT"]) / (pathlib.Path(script).stem + ".log")
    with open(log, "w") as sink:
        gui = subprocess.Popen(
            command, stdout=sink, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, env=env, start_new_session=True
        )
        try:
            status = gui.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            status = None
        finally:
            if gui.poll() is None:
                os.killpg(gui.pid, signal.SIGKILL)
                gui.wait()
    output = log.read_text(errors="replace")
    assert status is not None, f"{script}: the GUI still ran after {timeout} s (killed):\n{output[-6000:]}"
    assert status == 0, f"{script}: the playback failed (status {status}):\n{output[-6000:]}"
    return output


def plugin_errors(log):
    """The plugin's error messages in a ParaView log (vtkErrorMacro: "ERR| vtkSparseGrid... (0x...)")."""
    return [line for line in log.splitlines() if "ERR|" in line and "SparseGrid" in line]


def play_and_record(script, test_directory, out, env, server=None, window=(1260, 1000), view_size=(300, 300)):
    """Plays GUI_DATA/`script` in a fresh GUI whose sg_record calls (GUI_DATA/record.py) write into
    `out`; returns {record: (json, image)}. `window`: the main window's size, with room for the
    `view_size` test view beside the docks the script opens."""
    env = gui_env(out, env, window_size=window, SPARSEGRID_GUI_RECORD=str(GUI_DATA / "record.py"))
    output = play_gui_test(GUI_DATA / script, test_directory, env, server)
    error = pathlib.Path(out) / "error.txt"
    assert not error.exists(), error.read_text() + output[-4000:]
    assert not plugin_errors(output), output[-6000:]
    records = {}
    for path in sorted(pathlib.Path(out).glob("*.json")):
        record = json.loads(path.read_text())
        assert record["view_size"] == list(view_size) and record["image_size"] == list(view_size), (path.name, record)
        records[path.stem] = (record, read_png(path.with_suffix(".png")))
    return records
