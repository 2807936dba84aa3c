"""ParaView's Information panel on a sparse grid image: the GUI's own table shows the grid's
summary (level, boundary, points, memory, equivalent full grid) and its value range, once, built
in and against two pvserver ranks (playback of the real GUI)."""

# ctest labels: paraview mpi
import functools
import pathlib
import re
import subprocess

import sparsegrid
from sgtesting.processes import MPI_ENV, pvserver

SCRIPTS = pathlib.Path(__file__).parent / "scripts"

TABLE = (
    "pqClientMainWindow/informationDock/informationWidgetFrame/informationScrollArea/"
    "qt_scrollarea_viewport/informationWidget/dataArraysTable"
)


def playback(rows):
    """Open the Information tab, then check each (row, column, text) of its data arrays table."""
    events = ['  <pqevent object="pqClientMainWindow/1QTabBar1" command="set_tab_with_text" arguments="Information" />']
    for row, column, text in rows:
        events.append(f'  <pqcheck object="{TABLE}" property="modelItemData" arguments="{row}.{column},{text}" />')
    return '<?xml version="1.0" ?>\n<pqevents>\n' + "\n".join(events) + "\n</pqevents>\n"


@functools.cache  # one pvbatch for both tests
def expected_rows():
    """What the data information says the panel must show, from pvbatch."""
    script = SCRIPTS / "information_rows.py"
    result = subprocess.run(["pvbatch", str(script)], capture_output=True, text=True, timeout=120, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr[-3000:]
    return dict(line[4:].split(" = ", 1) for line in result.stdout.splitlines() if line.startswith("ROW "))


def run_gui(tmp_path, rows, server=None):
    config = tmp_path / "config" / "ParaView"
    config.mkdir(parents=True, exist_ok=True)
    (config / "ParaView5.11.0.ini").write_text("[General]\nGeneralSettings.ShowWelcomeDialog=false\n")
    (tmp_path / "information.xml").write_text(playback(rows))
    command = [
        "paraview",
        f"--script={SCRIPTS / 'information_show.py'}",
        f"--test-script={tmp_path / 'information.xml'}",
        "--exit",
    ]
    if server:
        command.insert(1, f"--server-url={server}")
    env = dict(MPI_ENV, XDG_CONFIG_HOME=str(tmp_path / "config"))
    return subprocess.run(command, capture_output=True, text=True, timeout=180, env=env)


def check_rows():
    rows = expected_rows()
    grid = sparsegrid.scene("galaxy", 6)
    nodal = grid.nodal_values()
    # The value row is the nodal range; the summary names the grid itself (checked here against
    # the Python package, not only against what the plugin wrote).
    assert rows["galaxy"] == f"[{float(nodal.min())!r}, {float(nodal.max())!r}]"
    summary = rows["SparseGridSummary"]
    match = re.fullmatch(
        r"level 6 with boundary: (\d+) points, ([0-9.]+) KB of coefficients; "
        r"equivalent full grid 65\^3 = 274625 points",
        summary,
    )
    assert match, summary
    assert int(match[1]) == grid.num_points and abs(float(match[2]) - 8 * grid.num_points / 1000) < 0.01
    # The table sorts arrays by name: galaxy, then the grid's own arrays.
    return [(0, 0, "galaxy"), (0, 2, rows["galaxy"]), (3, 0, "SparseGridSummary"), (3, 2, summary)]


def test_the_information_panel_shows_the_grid(tmp_path):
    result = run_gui(tmp_path, check_rows())
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]


def test_the_information_panel_shows_the_grid_once_on_two_server_ranks(tmp_path):
    rows = check_rows()
    with pvserver(2, MPI_ENV) as (port, server):
        result = run_gui(tmp_path, rows, f"cs://localhost:{port}")
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:] + server.text[-3000:]
