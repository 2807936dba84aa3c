"""The ParaView GUI driven through its widgets by ParaView's own test playback (QtTesting XML in
ParaViewPlugin/Testing/Data/GUI), built in and against `mpiexec -n 2 pvserver`: File > Open a .sgrid
file and Apply, Color By (Solid Color and the value), the Color Map Editor (Restore Defaults, a preset
from the preset dialog, opacity points in the opacity editor and its table, a custom range, the data
range), the Sparse Grid Volume's settings in the Display section, Filters > Sparse Grid > Sparse Grid
Slice, Save State as .pvsm and .py and Load State in a fresh GUI, and the Python trace of these actions
replayed in pvpython."""

# ctest labels: paraview mpi
import json
import pathlib
import subprocess

import numpy as np
import pytest

import sparsegrid
from sgtesting.images import read_png
from sgtesting.paraview_gui import GUI_DATA, play_and_record, plugin_errors
from sgtesting.processes import MPI_ENV, pvserver

SCRIPTS = pathlib.Path(__file__).parent / "scripts"

WINDOW = (1260, 1000)  # room for the 300 x 300 test view beside the docks the scripts open
SIZE = [300, 300]
LEVEL = 6
# The records session.xml makes, in order; the trace ends after "settings".
STEPS = ["opened", "solid", "colored", "preset", "opacity", "custom_range", "rescaled", "settings", "slice"]
SAME_AS = {"colored": "opened", "rescaled": "opacity"}  # steps that give an earlier step's picture back
CUSTOM = (0.1, 0.6)  # the range typed into the custom range dialog
# ParaView's default colour map (Cool to Warm) and matplotlib's inferno start and end with these colours.
COOL_TO_WARM_ENDS = ([0.231373, 0.298039, 0.752941], [0.705882, 0.0156863, 0.14902])
INFERNO_ENDS = ([0.001462, 0.000466, 0.013866], [0.988362, 0.998364, 0.644924])


def value_range():
    values = sparsegrid.scene("galaxy", LEVEL).nodal_values()
    return float(values.min()), float(values.max())


def play(script, test_directory, out, env, server=None):
    """Plays GUI/`script` in a fresh GUI whose records go to `out`; returns {record: (json, image)}."""
    return play_and_record(script, test_directory, out, env, server, window=WINDOW, view_size=SIZE)


def with_server(mode, action):
    """action(server URL or None), against two fresh pvserver ranks in "cs" mode (the server's log is
    added to a failure)."""
    if mode == "builtin":
        return action(None)
    with pvserver(2, MPI_ENV) as (port, server):
        try:
            result = action(f"cs://localhost:{port}")
            assert not plugin_errors(server.text), "the server reported errors"
            return result
        except AssertionError as error:
            raise AssertionError(f"{error}\nserver:\n{server.text[-4000:]}") from None


@pytest.fixture(scope="module")
def sessions(tmp_path_factory):
    """session(mode): session.xml played once per mode ("builtin", "cs") in its own folder, which then
    holds galaxy.sgrid, the records, trace.py, state.pvsm and state.py."""
    done = {}

    def session(mode):
        if mode not in done:
            folder = tmp_path_factory.mktemp(f"session_{mode}")
            sparsegrid.scene("galaxy", LEVEL).save(str(folder / "galaxy.sgrid"))
            try:
                done[mode] = folder, with_server(mode, lambda url: play("session.xml", folder, folder, MPI_ENV, url))
            except AssertionError as error:
                done[mode] = error  # every test of the mode fails with it, without playing it again
        if isinstance(done[mode], AssertionError):
            raise done[mode]
        folder, records = done[mode]
        assert sorted(records) == sorted(STEPS)
        return folder, records

    return session


def volume(record):
    return record["shown"]["galaxy.sgrid"]


def check_step(step, records):
    """What each step of session.xml must leave in the representations, exactly where the widgets
    set numbers (typed values, the data range), to rounding where ParaView rescaled them."""
    lo, hi = value_range()
    shown = records[step][0]["shown"]
    rep = volume(records[step][0])
    assert rep["xml_name"] == "SparseGridReader" and rep["representation"] == "Sparse Grid Volume"
    if step == "solid":
        assert rep["color_by"][1] == ""  # no array: the representation's own look
        assert not np.array_equal(records["solid"][1], records["opened"][1])
        return
    assert rep["color_by"] == ["FIELD", "galaxy"]
    lut = rep["lut"]
    assert lut["name"] == "galaxy.PVLookupTable" and lut["same_opacity"]
    x, colours = lut["rgb_points"][0::4], np.reshape(lut["rgb_points"], (-1, 4))[:, 1:]
    opacity = lut["opacity"]
    if step in ("opened", "colored"):
        # Apply colours by the value over its range with an opacity fitted to the data: transparent at
        # the minimum, rising to the maximum (test_paraview_default_look.py checks its points); the
        # value chosen again in the combo box after Solid Color keeps them.
        assert [x[0], x[-1]] == [lo, hi] and colours[0].tolist() == COOL_TO_WARM_ENDS[0]
        assert colours[-1].tolist() == COOL_TO_WARM_ENDS[1]
        points = np.reshape(opacity, (-1, 4))
        assert points[0, :2].tolist() == [lo, 0.0] and points[-1, 0] == hi and len(points) > 2
        assert np.all(np.diff(points[:, 0]) >= 0) and np.all(np.diff(points[:, 1]) >= 0)
        assert records["colored"][0] == records["opened"][0]
        return
    settings = (rep["SparseGridRenderMode"], rep["SparseGridLevelOfDetail"], rep["SparseGridEpsilon"])
    ramp = [lo, 0.0, 0.5, 0.0, 0.2, 0.1, 0.5, 0.0, hi, 0.8, 0.5, 0.0]  # the points the table set
    if STEPS.index(step) < STEPS.index("settings"):
        assert settings == ("Emission-Absorption", "Blockwise", 0.0)
    else:
        assert settings == ("Maximum Intensity", "Global", 0.01)
    # From the preset on: inferno's colours, the data range or the custom one.
    assert colours[0].tolist() == INFERNO_ENDS[0] and colours[-1].tolist() == INFERNO_ENDS[1]
    assert len(colours) > 100 and x == sorted(x)
    if step == "preset":  # Restore Defaults gave ParaView's ramp over the range
        assert [x[0], x[-1]] == [lo, hi] and opacity == [lo, 0.0, 0.5, 0.0, hi, 1.0, 0.5, 0.0]
        assert lut["automatic_rescale"] == "Grow and update on 'Apply'"
    elif step == "opacity":
        assert [x[0], x[-1]] == [lo, hi] and opacity == ramp
    elif step == "custom_range":
        # "Rescale and disable automatic rescaling": the colours and the opacity points span the range.
        a, b = CUSTOM
        assert [x[0], x[-1]] == [a, b] and lut["automatic_rescale"] == "Never"
        assert opacity == pytest.approx(
            [a, 0.0, 0.5, 0.0, a + (b - a) * (0.2 - lo) / (hi - lo), 0.1, 0.5, 0.0, b, 0.8, 0.5, 0.0]
        )
    else:  # rescaled to the data range, then the settings, then the slice
        assert [x[0], x[-1]] == [lo, hi] and opacity == pytest.approx(ramp, abs=1e-15)
    if step == "slice":
        cut = shown["SparseGridSlice1"]
        assert cut["xml_name"] == "SparseGridSlice" and cut["representation"] == "Surface"
        # One colour map for both (the opacity function is the volume's alone).
        assert cut["color_by"] == ["POINTS", "galaxy"] and not cut["lut"]["same_opacity"]
        assert {**cut["lut"], "same_opacity": True} == lut
        assert sorted(shown) == ["SparseGridSlice1", "galaxy.sgrid"]
    else:
        assert list(shown) == ["galaxy.sgrid"]


@pytest.mark.parametrize("mode", ["builtin", "cs"])
@pytest.mark.parametrize("step", STEPS)
def test_gui_session_step(step, mode, sessions, baselines):
    """Each step through the GUI's widgets leaves the representation's colour map, opacity and settings
    as set and draws the picture of the baseline; the data must be visible."""
    folder, records = sessions(mode)
    check_step(step, records)
    image = records[step][1]
    assert image[:, :3].std() > 10, f"{step}: a flat view"
    if step == "settings":  # the mode, level of detail and epsilon reached the ray caster
        assert not np.array_equal(image, records["rescaled"][1])
    if step in SAME_AS:
        # The value chosen again: the first picture; back to the data range: the opacity step's (the
        # ramp's point back at 0.2 within rounding).
        assert np.array_equal(image, records[SAME_AS[step]][1])
        return
    baselines.assert_png_matches(folder / f"{step}.png", step)


def test_gui_pictures_are_the_same_built_in_and_on_two_server_ranks(sessions):
    _, builtin = sessions("builtin")
    _, cs = sessions("cs")
    for step in STEPS:
        assert cs[step][0] == builtin[step][0], step
        differ = int((cs[step][1] != builtin[step][1]).any(axis=-1).sum())
        assert differ == 0, f"{step}: {differ} pixels differ between the built-in and the client-server GUI"


@pytest.mark.parametrize("mode", ["builtin", "cs"])
@pytest.mark.parametrize("kind", ["pvsm", "py"])
def test_load_state_in_a_fresh_gui(kind, mode, sessions, tmp_path):
    """File > Load State of the session's state (.pvsm or .py) in a new GUI (a new server) restores the
    volume with its colour map, opacity, mode and level of detail, and the slice: the same picture,
    bit for bit."""
    folder, records = sessions(mode)
    loaded = with_server(mode, lambda url: play(f"load_state_{kind}.xml", folder, tmp_path, MPI_ENV, url))
    assert list(loaded) == [f"loaded_{kind}"]
    record, image = loaded[f"loaded_{kind}"]
    assert record == records["slice"][0]
    differ = int((image != records["slice"][1]).any(axis=-1).sum())
    assert differ == 0, f"{differ} pixels differ from the saved GUI's"


@pytest.mark.parametrize("mode", ["builtin", "cs"])
def test_python_trace_of_the_gui_replays_in_pvpython(mode, sessions, tmp_path):
    """The trace (Tools > Start Trace ... Stop Trace, saved from the trace editor) holds what the widgets
    did; pvpython (built in, or the client of two pvserver ranks) replays it to the GUI's colour map,
    opacity and settings at Stop Trace, and its picture, bit for bit."""
    folder, records = sessions(mode)
    trace = (folder / "trace.py").read_text()
    lo, hi = value_range()
    for line in [
        f"SparseGridReader(registrationName='galaxy.sgrid', FileName='{folder / 'galaxy.sgrid'}')",
        "ColorBy(galaxysgridDisplay, None)",
        "ColorBy(galaxysgridDisplay, ('FIELD', 'galaxy'))",
        "galaxyLUT.ApplyPreset('Inferno (matplotlib)', True)",
        f"galaxyPWF.Points = {[lo, 0.0, 0.5, 0.0, 0.2, 0.1, 0.5, 0.0, hi, 0.8, 0.5, 0.0]}",
        "galaxyLUT.RescaleTransferFunction(0.1, 0.6)",
        "galaxysgridDisplay.RescaleTransferFunctionToDataRange(False, True)",
        "galaxysgridDisplay.SparseGridRenderMode = 'Maximum Intensity'",
        "galaxysgridDisplay.SparseGridLevelOfDetail = 'Global'",
        "galaxysgridDisplay.SparseGridEpsilon = 0.01",
    ]:
        assert line in trace, f"not traced: {line}\n{trace}"

    def replay(url):
        target = "builtin" if url is None else url.rsplit(":", 1)[1]
        command = [
            "pvpython",
            str(SCRIPTS / "replay_trace.py"),
            target,
            str(folder / "trace.py"),
            str(GUI_DATA / "record.py"),
        ]
        env = dict(MPI_ENV, SPARSEGRID_GUI_OUT=str(tmp_path))
        result = subprocess.run(command, capture_output=True, text=True, timeout=180, env=env)
        assert result.returncode == 0, result.stdout + result.stderr[-4000:]
        assert not (tmp_path / "error.txt").exists(), (tmp_path / "error.txt").read_text()

    with_server(mode, replay)
    replayed = json.loads((tmp_path / "replayed.json").read_text())
    gui = json.loads(json.dumps(records["settings"][0]))  # a copy
    # ParaView 5.11 traces the custom range's RescaleTransferFunction but not the lock that "Rescale and
    # disable automatic rescaling" sets: the replay's colour map keeps the automatic rescaling (the
    # picture does not depend on it).
    assert volume(gui)["lut"]["automatic_rescale"] == "Never"
    volume(gui)["lut"]["automatic_rescale"] = "Grow and update on 'Apply'"
    assert replayed == gui
    image = read_png(tmp_path / "replayed.png")
    differ = int((image != records["settings"][1]).any(axis=-1).sum())
    assert differ == 0, f"{differ} pixels differ from the GUI's picture at Stop Trace"
