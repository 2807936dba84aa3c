"""The SparseGridVis ParaView plugin through paraview.simple (pvpython, pvbatch)."""

# ctest labels: paraview mpi
import ast
import json
import os
import subprocess

import numpy as np
import pytest

import sparsegrid
import sparsegrid.interop
from sgtesting.images import read_png
from sgtesting.paraview_gui import gui_env, gui_script, run_gui_script
from sgtesting.paraview_scripts import PASSES_AND_RANKS_CLIENT
from sgtesting.paths import PVSGRENDER, shared_data
from sgtesting.processes import MPI_ENV, pvserver

# `source build/env.sh` (and ctest) put the plugin on PV_PLUGIN_PATH, which ParaView loads at start-up
# in every process: pvpython, pvbatch ranks, pvserver ranks and the GUI.
PREAMBLE = """
from paraview.simple import *
"""


def run_paraview(tmp_path, body, program="pvpython", ranks=None):
    script = tmp_path / "script.py"
    script.write_text(PREAMBLE + body)
    command = [program, str(script)]
    if ranks:
        command = ["mpiexec", "-n", str(ranks)] + command
    result = subprocess.run(command, capture_output=True, text=True, timeout=120, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr
    return result


def test_source_reader_writer_and_filters(tmp_path):
    out = tmp_path / "galaxy.sgrid"
    result = run_paraview(
        tmp_path,
        f"""
src = SparseGridSource(Scene="galaxy", Level=6)
src.UpdatePipeline()
print("SOURCE", src.GetDataInformation().GetBounds(), src.GetDataInformation().GetNumberOfPoints())
print("REPRESENTATION", Show(src).Representation)
SaveData(r"{out}", proxy=src)
reader = OpenDataFile(r"{out}")
reader.UpdatePipeline()
print("READER", reader.GetXMLName(), reader.GetDataInformation().GetBounds())
probe = SparseGridProbe(Input=Line(Point1=[-1, -1, -1], Point2=[1, 1, 1], Resolution=20), Source=reader)
probe.UpdatePipeline()
fetched = servermanager.Fetch(probe)
values = fetched.GetPointData().GetArray("galaxy")
print("PROBE", " ".join(repr(values.GetValue(k)) for k in range(values.GetNumberOfTuples())))
head = XMLImageDataReader(FileName=[r"{shared_data("ct_head_64x64x93.vti")}"])
grid = VolumeToSparseGrid(Input=head, Level=6, Scalars=['POINTS', 'scalars'])
grid.UpdatePipeline()
print("VOLUME", grid.GetDataInformation().GetBounds())
""",
    )
    lines = {
        line.split()[0]: line.split(maxsplit=1)[1]
        for line in result.stdout.splitlines()
        if line.split() and line.split()[0].isupper()
    }
    assert lines["SOURCE"] == "(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0) 274625"
    assert lines["REPRESENTATION"] == "'Sparse Grid Volume'"  # never expands the 2^n extent
    assert lines["READER"].startswith("SparseGridReader (-1.0, 1.0")
    # 64 x 64 x 93 voxels of 3.2 x 3.2 x 1.5 (the bounds, not their floating-point spelling).
    assert ast.literal_eval(lines["VOLUME"]) == pytest.approx((0.0, 63 * 3.2, 0.0, 63 * 3.2, 0.0, 92 * 1.5))
    # The probe through ParaView equals the core evaluation of the file it wrote.
    grid = sparsegrid.SparseGrid.load(str(out))
    # vtkLineSource stores float32 points: evaluate where the probe did.
    points = (np.linspace(-1, 1, 21)[:, None] * np.ones((1, 3))).astype(np.float32).astype(np.float64)
    assert [float(v) for v in lines["PROBE"].split()] == list(grid.evaluate(points))
    assert sparsegrid.SparseGrid.load(str(out)).surpluses.tobytes() == sparsegrid.scene("galaxy", 6).surpluses.tobytes()


def test_every_sparse_grid_producer_shows_as_a_sparse_grid_volume(tmp_path):
    """Show() (and the GUI's first Apply) picks the Sparse Grid Volume for the source, the three
    readers and Volume To Sparse Grid, and that default draws the volume."""
    grid = sparsegrid.scene("orbital", 5)
    grid.save(str(tmp_path / "g.sgrid"))
    sparsegrid.interop.write_sgpp(grid, tmp_path / "g.sgpp")
    sparsegrid.interop.write_tasmanian(grid, tmp_path / "g.tsg")
    result = run_paraview(
        tmp_path,
        f"""
head = XMLImageDataReader(FileName=[r"{shared_data("ct_head_64x64x93.vti")}"])
producers = {{
    "source": SparseGridSource(Scene="orbital", Level=5),
    "sgrid": OpenDataFile(r"{tmp_path / "g.sgrid"}"),
    "sgpp": OpenDataFile(r"{tmp_path / "g.sgpp"}"),
    "tasmanian": OpenDataFile(r"{tmp_path / "g.tsg"}"),
    "volume": VolumeToSparseGrid(Input=head, Level=5, Scalars=['POINTS', 'scalars']),
}}
for name, producer in producers.items():
    view = CreateView("RenderView")
    view.ViewSize = [64, 48]
    view.OrientationAxesVisibility = 0
    print("SHOWN", name, Show(producer, view).Representation)
    view.ResetCamera()
    Render(view)
    SaveScreenshot(r"{tmp_path}/" + name + ".png", view)
    Hide(producer, view)
    SaveScreenshot(r"{tmp_path}/" + name + "_hidden.png", view)
""",
    )
    shown = [line.split()[1:] for line in result.stdout.splitlines() if line.startswith("SHOWN")]
    assert shown == [
        [name, "'Sparse", "Grid", "Volume'"] for name in ("source", "sgrid", "sgpp", "tasmanian", "volume")
    ]
    for name, _, _, _ in shown:
        image = read_png(tmp_path / f"{name}.png")[:, :3].astype(int)
        hidden = read_png(tmp_path / f"{name}_hidden.png")[:, :3].astype(int)
        drawn = (np.abs(image - hidden).sum(axis=1) > 30).mean()
        assert drawn > 0.01, f"{name}: the default Show drew {drawn:.1%} of the view"


STATE_SAVED = """
from paraview import smstate
src = SparseGridSource(Scene="marschner-lobb", Level=6)
view = CreateView("RenderView")
view.ViewSize = [120, 90]
view.OrientationAxesVisibility = 0
rep = Show(src, view)
lut = GetColorTransferFunction("marschner-lobb")
lut.ApplyPreset("Inferno (matplotlib)", True)
opacity = GetOpacityTransferFunction("marschner-lobb")
opacity.Points = [0.0, 0.0, 0.5, 0.0, 0.6, 0.0, 0.5, 0.0, 1.0, 0.8, 0.5, 0.0]
rep.LookupTable = lut
rep.ScalarOpacityFunction = opacity
rep.SparseGridRenderMode = "Maximum Intensity"
rep.SparseGridEpsilon = 0.01
rep.SparseGridLevelOfDetail = "Global"
view.CameraPosition = [3.0, 2.0, 4.0]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
Render(view)
SaveScreenshot(r"{out}/saved.png", view)
SaveState(r"{out}/state.pvsm")
open(r"{out}/state.py", "w").write(smstate.get_state())
"""

STATE_LOADED = """
import sys
path = sys.argv[1]
if path.endswith(".pvsm"):
    LoadState(path)
else:
    exec(open(path).read())
view = GetActiveViewOrCreate("RenderView")
rep = GetDisplayProperties(FindSource("SparseGridSource1"), view)
print("LOADED", rep.Representation, rep.SparseGridRenderMode, rep.SparseGridEpsilon, rep.SparseGridLevelOfDetail)
Render(view)
SaveScreenshot(sys.argv[2], view)
"""


def test_state_files_restore_the_sparse_grid_volume(tmp_path):
    """Save State (.pvsm) and the Python state (smstate) restore the Sparse Grid Volume with its
    colour preset, opacity, mode and level-of-detail settings: the same image, bit for bit."""
    run_paraview(tmp_path, STATE_SAVED.replace("{out}", str(tmp_path)))
    loader = tmp_path / "load.py"
    loader.write_text(PREAMBLE + STATE_LOADED)
    saved = read_png(tmp_path / "saved.png")
    for state in ("state.pvsm", "state.py"):
        result = subprocess.run(
            ["pvpython", str(loader), str(tmp_path / state), str(tmp_path / f"{state}.png")],
            capture_output=True,
            text=True,
            timeout=120,
            env=MPI_ENV,
        )
        assert result.returncode == 0, result.stdout + result.stderr
        assert "LOADED 'Sparse Grid Volume' 'Maximum Intensity' 0.01 'Global'" in result.stdout, result.stdout
        loaded = read_png(tmp_path / f"{state}.png")
        assert loaded.shape == saved.shape
        differ = int((loaded != saved).any(axis=-1).sum())
        assert differ == 0, f"{state}: {differ} pixels differ from the saved view"
    # Not a blank view: the state holds the volume.
    assert saved.std() > 5


def test_bad_files_give_errors_not_crashes(tmp_path):
    bad = tmp_path / "bad.sgrid"
    bad.write_bytes(b"SGVISGRD" + bytes(100))
    result = run_paraview(
        tmp_path,
        f"""
reader = SparseGridReader(FileName=r"{bad}")
reader.UpdatePipeline()
print("POINTS", reader.GetDataInformation().GetNumberOfPoints())
""",
    )
    assert "unsupported format version 0" in result.stderr
    assert "POINTS 0" in result.stdout


def test_pvbatch_on_two_ranks_writes_one_file(tmp_path):
    out = tmp_path / "orbital.sgrid"
    run_paraview(
        tmp_path,
        f"""
src = SparseGridSource(Scene="orbital", Level=5)
SaveData(r"{out}", proxy=src)
""",
        program="pvbatch",
        ranks=2,
    )
    assert (
        sparsegrid.SparseGrid.load(str(out)).surpluses.tobytes() == sparsegrid.scene("orbital", 5).surpluses.tobytes()
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["orbital.sgrid", "script.py"]


def test_pvbatch_renders_progressively_with_the_sparse_grid_volume(tmp_path):
    for ranks in (1, 2):
        out = tmp_path / f"r{ranks}"
        command = [
            "pvbatch",
            PVSGRENDER,
            "--scene",
            "galaxy",
            "--level",
            "6",
            "--size",
            "120",
            "90",
            "--out",
            str(out),
            "--previews",
            "0.625,6.25",
            "--stats",
            str(out) + ".json",
        ]
        result = subprocess.run(
            ["mpiexec", "-n", str(ranks)] + command, capture_output=True, text=True, timeout=120, env=MPI_ENV
        )
        assert result.returncode == 0, result.stdout + result.stderr
        stats = json.loads((tmp_path / f"r{ranks}.json").read_text())
        assert len(stats["ranks"]) == ranks
        assert sum(r["rays"] for r in stats["ranks"]) == 120 * 90
        assert all(r["rays"] > 0 and r["samples"] > 0 for r in stats["ranks"])
        images = [
            read_png(f"{out}_preview_0.625.png"),
            read_png(f"{out}_preview_6.25.png"),
            read_png(f"{out}_final.png"),
        ]
        assert not np.array_equal(images[0], images[1]) and not np.array_equal(images[1], images[2])
        assert images[2].std() > 5  # the volume and outline are there, not a flat background


@pytest.mark.parametrize("mode", ["dvr", "iso"])
def test_pvbatch_images_do_not_depend_on_the_rank_count(mode, tmp_path, baselines):
    """1, 2 and 3 pvbatch ranks (IceT composites from 2 on; the outline exists on rank 0 only)
    give bit-identical previews and final images, which match the baseline."""
    images = {}
    for ranks in (1, 2, 3):
        out = tmp_path / f"r{ranks}"
        # 6.25 % of 160 x 120 is 1200 rays: whole slots for 1, 2 and 3 ranks.
        command = [
            "pvbatch",
            PVSGRENDER,
            "--scene",
            "galaxy",
            "--level",
            "7",
            "--size",
            "160",
            "120",
            "--mode",
            mode,
            "--out",
            str(out),
            "--previews",
            "6.25",
        ]
        result = subprocess.run(
            ["mpiexec", "-n", str(ranks)] + command, capture_output=True, text=True, timeout=120, env=MPI_ENV
        )
        assert result.returncode == 0, result.stdout + result.stderr
        images[ranks] = [read_png(f"{out}_preview_6.25.png"), read_png(f"{out}_final.png")]
    for ranks in (2, 3):
        for k in range(2):
            differ = int((images[ranks][k] != images[1][k]).any(axis=-1).sum())
            assert differ == 0, f"{ranks} ranks: {differ} pixels differ from 1 rank ({['preview', 'final'][k]})"
    assert images[1][1].std() > 5
    baselines.assert_png_matches(tmp_path / "r1_final.png", f"galaxy_{mode}")


DEFAULT_LOOK = """
src = SparseGridSource(Scene="galaxy", Level=6)
view = CreateView("RenderView")
view.ViewSize = [120, 90]
view.OrientationAxesVisibility = 0
rep = Show(src, view)
info = src.GetDataInformation()
print("LOOK", rep.ScalarOpacityUnitDistance, info.GetNumberOfPoints(), info.GetNumberOfCells())
SaveScreenshot(r"{out}", view, ImageResolution=[120, 90])
"""


def test_the_default_look_does_not_depend_on_the_rank_count(tmp_path):
    """Show() with every default: ParaView derives the opacity unit distance from the data
    information, which sums over ranks; every rank's output holds the grid, but only piece 0 its
    extent, so the defaults, the counts and the picture are those of one rank."""
    looks, images = {}, {}
    for ranks in (1, 2, 3):
        out = tmp_path / f"look{ranks}.png"
        result = run_paraview(tmp_path, DEFAULT_LOOK.replace("{out}", str(out)), "pvbatch", ranks)
        looks[ranks] = next(line for line in result.stdout.splitlines() if line.startswith("LOOK"))
        images[ranks] = read_png(out)
    assert looks[2] == looks[1] and looks[3] == looks[1], looks
    assert looks[1].split()[2:] == [str(65**3), str(64**3)]
    assert np.array_equal(images[2], images[1]) and np.array_equal(images[3], images[1])


def test_client_server_renders_on_both_server_ranks(tmp_path):
    with pvserver(2, MPI_ENV) as (port, server):
        (tmp_path / "client.py").write_text(PASSES_AND_RANKS_CLIENT)
        out = tmp_path / "cs"
        result = subprocess.run(
            ["pvpython", str(tmp_path / "client.py"), str(port), str(out)],
            capture_output=True,
            text=True,
            timeout=240,
            env=MPI_ENV,
        )
    assert result.returncode == 0, result.stdout + result.stderr[-3000:] + "\nserver:\n" + server.text[-5000:]
    # The client rendered no ray itself: the server ranks did.
    assert "CLIENT-RAYS 0 RANKS 2" in result.stdout
    pixels = read_png(f"{out}_ranks.png").astype(int)
    rank0 = (pixels[:, 0] > pixels[:, 2] + 60).sum()  # rank 0 is drawn red, rank 1 blue
    rank1 = (pixels[:, 2] > pixels[:, 0] + 60).sum()
    assert rank0 > 100 and rank1 > 100, (rank0, rank1)
    # The progressive previews approach the last image, which equals the complete pvbatch one below.
    passes = [read_png(f"{out}_pass{k}.png").astype(int) for k in range(4)]
    errors = [np.abs(p - passes[-1]).mean() for p in passes]
    assert errors[0] > errors[1] > errors[2] > 0, errors
    # The same script in pvbatch (one process, no compositing) gives the same image bit for bit.
    script = tmp_path / "client.py"
    batch = subprocess.run(
        ["pvbatch", str(script), "builtin", str(tmp_path / "batch")],
        capture_output=True,
        text=True,
        timeout=120,
        env=MPI_ENV,
    )
    assert batch.returncode == 0, batch.stdout + batch.stderr
    reference = read_png(tmp_path / "batch_pass3.png").astype(int)
    differ = int((passes[-1] != reference).any(axis=-1).sum())
    assert differ == 0, f"client-server and pvbatch differ at {differ} pixels"
    assert reference.std() > 5


GUI_SCRIPT = """
import os, traceback
out = os.environ["SPARSEGRID_GUI_OUT"]
try:
    from paraview.simple import *
    src = SparseGridSource(Scene="galaxy", Level=6)
    view = GetActiveViewOrCreate("RenderView")
    rep = Show(src, view)
    rep.SetRepresentationType("Sparse Grid Volume")  # no colour map given: the representation's default
    rep.ScalarOpacityUnitDistance = 0.05
    view.ViewSize = [160, 120]
    view.OrientationAxesVisibility = 0
    ResetCamera(view)
    Render(view)
    SaveScreenshot(os.path.join(out, "gui.png"), view, ImageResolution=[160, 120])
    with open(os.path.join(out, "done.txt"), "w") as f:
        f.write(rep.GetProperty("Representation").GetElement(0))
    code = 0
except Exception:
    traceback.print_exc()
    code = 1
os._exit(code)  # the GUI would otherwise wait for its user
"""


def test_gui_starts_headless_with_the_plugin_and_runs_a_script(tmp_path):
    script = tmp_path / "gui.py"
    script.write_text(GUI_SCRIPT)
    result = subprocess.run(
        ["paraview", f"--script={script}"],
        capture_output=True,
        text=True,
        timeout=120,
        env=gui_env(tmp_path, os.environ),
    )
    assert result.returncode == 0, result.stdout + result.stderr
    assert (tmp_path / "done.txt").read_text() == "Sparse Grid Volume"
    image = read_png(tmp_path / "gui.png").reshape(120, 160, -1).astype(int)
    background = image[0, 0]
    # The volume, coloured by the default map, covers the middle; the corners show the background.
    middle = image[40:80, 60:100]
    assert (np.abs(middle - background).max(axis=-1) > 10).mean() > 0.5
    assert np.abs(image[:5, :5] - background).max() == 0


# Continuous refinement: after the script's one Render() the GUI's event loop renders pass after pass
# (pqSparseGridRefinement) until the image is complete, then stops (a phase ends after a second without
# a render); a simulated mouse drag pauses it and restarts the sequence, which completes again. Built-in: the
# passes are read from the mapper, and a one-pass render of the first camera equals the refined image.
# Client-server: the mapper is on the server, so only the renders are counted.
GUI_REFINEMENT_SCRIPT = gui_script(
    "refinement.json",
    """
import hashlib, time

try:
    from paraview.simple import *
    from vtkmodules.util.misc import calldata_type
    from vtkmodules.util.vtkConstants import VTK_INT
    from vtkmodules.vtkCommonCore import vtkUnsignedCharArray
    import sparsegrid.SparseGridRepresentation  # typed access to the mapper
    src = SparseGridSource(Scene="galaxy", Level=6)
    view = GetActiveViewOrCreate("RenderView")
    rep = Show(src, view)
    rep.SetRepresentationType("Sparse Grid Volume")
    rep.ScalarOpacityUnitDistance = 0.05
    ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
    rays_per_pass = 160 * 120 // (6 * ranks)  # six passes
    rep.SparseGridRaysPerPass = rays_per_pass
    view.ViewSize = [160, 120]
    view.OrientationAxesVisibility = 0
    ResetCamera(view)
    camera = view.GetActiveCamera()
    camera.Azimuth(20)  # restarts whatever the GUI rendered on Show
    interactor = view.GetInteractor()
    state = {"phase": 1, "log": [], "images": {}, "camera": None, "quiet": None, "dragging": False,
             "release": None, "drag_renders": None}

    def sparse_grid_mapper():  # the active representation exists once a render updated it
        return rep.GetClientSideObject().GetActiveRepresentation().GetMapper()

    def image():
        size, rgba = [0, 0], vtkUnsignedCharArray()
        sparse_grid_mapper().GetLastImage(size, rgba)
        return size, hashlib.sha256(bytes(memoryview(rgba))).hexdigest()

    def rendered(caller, event):
        try:
            mapper = sparse_grid_mapper()
            passes = mapper.GetNumberOfPassesDone() if builtin else None
            fraction = mapper.GetFractionDone() if builtin else None
            state["log"].append([state["phase"], passes, fraction, time.time()])
            if state["quiet"] is not None:
                interactor.DestroyTimer(state["quiet"])
                state["quiet"] = None
            if not state["dragging"]:
                state["quiet"] = interactor.CreateOneShotTimer(1000)
        except Exception:
            fail(4)

    def phase_done():
        phase = state["phase"]
        if builtin:
            state["images"][phase] = image()
        if phase == 1:
            # A mouse drag as ParaView's interactor helper sees it: an interactive render, the
            # button held for 1.5 s (nothing may render meanwhile), then released, which makes the
            # helper render once more (still).
            state["camera"] = [camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp()]
            state["phase"] = 2
            state["dragging"] = True
            interactor.InvokeEvent("StartInteractionEvent")
            camera.Azimuth(40)
            interactor.InvokeEvent("InteractionEvent")
            interactor.Render()
            state["release"] = interactor.CreateOneShotTimer(1500)
        elif phase == 2 and builtin:
            state["phase"] = 3
            rep.SparseGridRaysPerPass = 0
            position, focal, up = state["camera"]
            camera.SetPosition(position)
            camera.SetFocalPoint(focal)
            camera.SetViewUp(up)
            Render(view)
        else:
            finish(0, log=state["log"], images=state["images"], passes=6, ranks=ranks,
                   drag_renders=state["drag_renders"])

    @calldata_type(VTK_INT)
    def timer(caller, event, timer_id):
        try:
            if timer_id == state["watchdog"]:
                finish(3, log=state["log"][-20:], phase=state["phase"])
            if timer_id == state["quiet"]:
                state["quiet"] = None
                phase_done()
            if timer_id == state["release"]:
                state["dragging"] = False
                state["drag_renders"] = len([e for e in state["log"] if e[0] == 2])
                interactor.InvokeEvent("EndInteractionEvent")
        except Exception:
            fail(5)

    # Never leave a GUI behind (an event-loop timer: Python threads do not run while the GUI idles);
    # what happened so far goes to the test.
    state["watchdog"] = interactor.CreateOneShotTimer(60000)
    view.GetRenderWindow().AddObserver("EndEvent", rendered)
    interactor.AddObserver("TimerEvent", timer)
    Render(view)  # the first pass; the GUI renders the others
except Exception:
    fail(1)
""",
)


def run_gui_refinement(tmp_path, env, server=None):
    return run_gui_script(tmp_path, GUI_REFINEMENT_SCRIPT, "refinement.json", gui_env(tmp_path, env), server)[1]


def renders_of(outcome, phase):
    return [(p, f) for ph, p, f, _ in outcome["log"] if ph == phase]


def test_gui_refines_continuously_and_interaction_restarts(tmp_path):
    outcome = run_gui_refinement(tmp_path, os.environ)
    (width, height), _ = outcome["images"]["1"]
    assert (width, height) == (160, 120)
    for phase in (1, 2):
        steps = renders_of(outcome, phase)
        # Every pass rendered once, in order, up to the complete image, with no one driving but the GUI
        # (the interaction's render restarts at pass 1), and nothing rendered after it.
        assert [p for p, _ in steps] == list(range(1, outcome["passes"] + 1)), steps
        fractions = [f for _, f in steps]
        assert fractions == sorted(fractions) and fractions[-1] == 1.0
    assert outcome["drag_renders"] == 1  # the drag's own render: no refinement while the button is down
    # The interaction moved the camera (another image); the refined first image equals a one-pass render.
    assert outcome["images"]["2"][1] != outcome["images"]["1"][1]
    assert outcome["images"]["3"] == outcome["images"]["1"]
    assert renders_of(outcome, 3) == [(1, 1.0)]


def test_gui_refines_continuously_in_client_server_mode(tmp_path):
    # The GUI asks the first server rank whether to render again (the client's copy of the mapper has no
    # data): with two ranks each renders its share of every pass; the GUI renders the six passes, then
    # stops.
    with pvserver(2, MPI_ENV) as (port, _):
        outcome = run_gui_refinement(tmp_path, MPI_ENV, f"cs://localhost:{port}")
    assert outcome["ranks"] == 2
    assert outcome["drag_renders"] == 1
    # The client-server GUI renders up to twice more than there are passes (it pushes the value's
    # colour map, set up by Show(), to the server once more after the first render, which restarts
    # the sequence; 8 for 6 before the drag, 6 or 7 after it, here; exactly 6 built in); the
    # refinement itself stops, which the quiet second shows.
    for phase in (1, 2):
        assert outcome["passes"] <= len(renders_of(outcome, phase)) <= outcome["passes"] + 2, outcome["log"]


SHOT = """
def shot(source, path, value_range):
    view = CreateView("RenderView")
    view.ViewSize = [160, 120]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.1, 0.1, 0.12]
    rep = Show(source, view)
    rep.SetRepresentationType("Sparse Grid Volume")
    rep.LookupTable = GetColorTransferFunction("sparsegrid")
    rep.LookupTable.RescaleTransferFunction(*value_range)
    rep.ScalarOpacityFunction = GetOpacityTransferFunction("sparsegrid")
    rep.ScalarOpacityFunction.RescaleTransferFunction(*value_range)
    rep.ScalarOpacityUnitDistance = 0.5
    rep.SparseGridRaysPerPass = rep.SparseGridRaysLimit = 160 * 120  # the whole image in one pass
    view.ResetCamera()
    Render(view)
    SaveScreenshot(path, view, ImageResolution=[160, 120])
"""


def test_sgpp_and_tasmanian_files_open_in_pvpython_and_render_as_in_pvbatch(tmp_path):
    """Files written by SG++ and Tasmanian themselves open with OpenDataFile (the readers are
    chosen by content) and render as the same grids read from .sgrid files in pvbatch."""
    from sgtesting.fields import wavy
    from sgtesting.interop import BOXES, to_unit
    from sgtesting.sgpp_grids import pysgpp
    from sgtesting.tasmanian_grids import Tasmanian

    tasmanian = Tasmanian.makeLocalPolynomialGrid(3, 1, 5, 1, "localp")
    tasmanian.setDomainTransform(np.array(BOXES[1]))
    tasmanian.loadNeededPoints(wavy(to_unit(tasmanian.getNeededPoints(), BOXES[1])).reshape(-1, 1))
    tasmanian.write(str(tmp_path / "t.grid"), bUseBinaryFormat=False)
    sgpp = pysgpp.Grid.createLinearGrid(3)
    sgpp.getGenerator().regular(6)
    storage = sgpp.getStorage()
    unit = np.array([[storage.getPoint(i).getStandardCoordinate(d) for d in range(3)] for i in range(sgpp.getSize())])
    alpha = pysgpp.DataVector(wavy(unit))
    pysgpp.createOperationHierarchisation(sgpp).doHierarchisation(alpha)
    (tmp_path / "s.grid").write_text(sgpp.serialize())
    alpha.toFile(str(tmp_path / "s.alpha"))
    ranges = {}
    for name, grid in (
        ("t", sparsegrid.read_tasmanian(tmp_path / "t.grid")),
        ("s", sparsegrid.read_sgpp(tmp_path / "s.grid")),
    ):
        grid.save(str(tmp_path / f"{name}.sgrid"))
        values = grid.nodal_values()
        ranges[name] = (float(values.min()), float(values.max()))
    result = run_paraview(
        tmp_path,
        SHOT
        + "".join(
            f"""
reader = OpenDataFile(r"{tmp_path / name}.grid")
print("READER", reader.GetXMLName())
shot(reader, r"{tmp_path / name}_pvpython.png", {ranges[name]})
"""
            for name in "ts"
        ),
    )
    assert result.stdout.split("READER")[1:] == [" TasmanianReader\n", " SGppReader\n"]
    run_paraview(
        tmp_path,
        SHOT
        + "".join(
            f"""
shot(SparseGridReader(FileName=r"{tmp_path / name}.sgrid"), r"{tmp_path / name}_pvbatch.png", {ranges[name]})
"""
            for name in "ts"
        ),
        program="pvbatch",
    )
    for name in "ts":
        ours, reference = read_png(tmp_path / f"{name}_pvpython.png"), read_png(tmp_path / f"{name}_pvbatch.png")
        assert reference.std() > 5
        assert np.array_equal(ours, reference), f"{name}: {int((ours != reference).any(axis=-1).sum())} pixels differ"


def test_bad_sgpp_and_tasmanian_files_give_errors_not_crashes(tmp_path):
    (tmp_path / "bad.tsg").write_text("TASMANIAN SG 8.3\nWARNING: do not edit this manually\nglobal\n")
    (tmp_path / "bad.sgpp").write_text("linear\n9 3 1\n0\n0 1 0 0 0 1 0 0 0 1 0 0\n3\n1 1 1 1 1 1\n0\n")
    result = run_paraview(
        tmp_path,
        f"""
for path in (r"{tmp_path / "bad.tsg"}", r"{tmp_path / "bad.sgpp"}"):
    reader = OpenDataFile(path)
    reader.UpdatePipeline()
    print("POINTS", reader.GetXMLName(), reader.GetDataInformation().GetNumberOfPoints())
""",
    )
    assert "a Tasmanian 'global' grid: only local polynomial grids can be read" in result.stderr
    assert f"cannot open '{tmp_path / 'bad.alpha'}'" in result.stderr
    assert "POINTS TasmanianReader 0" in result.stdout and "POINTS SGppReader 0" in result.stdout


def test_pvsgrender_renders_sgpp_and_tasmanian_files_as_the_same_grid(tmp_path):
    grid = sparsegrid.scene("orbital", 6)
    grid.save(str(tmp_path / "g.sgrid"))
    sparsegrid.write_sgpp(grid, tmp_path / "g.grid")
    sparsegrid.write_tasmanian(grid, tmp_path / "g.tsg")
    images = {}
    for name in ("g.sgrid", "g.grid", "g.tsg"):
        command = [
            "pvbatch",
            PVSGRENDER,
            "--file",
            str(tmp_path / name),
            "--size",
            "90",
            "61",
            "--out",
            str(tmp_path / name),
        ]
        result = subprocess.run(command, capture_output=True, text=True, timeout=120, env=MPI_ENV)
        assert result.returncode == 0, result.stdout + result.stderr
        images[name] = read_png(tmp_path / f"{name}_final.png")
    assert images["g.sgrid"].std() > 5
    assert np.array_equal(images["g.grid"], images["g.sgrid"]) and np.array_equal(images["g.tsg"], images["g.sgrid"])
    # pvbatch's OpenDataFile chooses the reader by the file's content, whatever the extension.
    result = run_paraview(
        tmp_path,
        f"""
for path in (r"{tmp_path / "g.grid"}", r"{tmp_path / "g.tsg"}"):
    reader = OpenDataFile(path)
    reader.UpdatePipeline()
    print("READER", reader.GetXMLName(), reader.GetDataInformation().GetBounds())
""",
        program="pvbatch",
    )
    assert result.stdout.count("(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0)") == 2
    assert "READER SGppReader" in result.stdout and "READER TasmanianReader" in result.stdout
