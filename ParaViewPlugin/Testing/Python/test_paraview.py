"""The SparseGridVis ParaView plugin through paraview.simple (pvpython, pvbatch)."""

# ctest labels: paraview mpi
import ast
import functools
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import sparsegrid
import sparsegrid.interop
from sgtesting.images import read_png
from sgtesting.paraview_gui import gui_env, run_gui_script
from sgtesting.paths import PVSGRENDER, shared_data
from sgtesting.processes import MPI_ENV, pvserver, run_scripts

# The child scripts (each runnable alone: see its docstring). `source build/env.sh` (and ctest) put
# the plugin on PV_PLUGIN_PATH, which ParaView loads at start-up in every process: pvpython, pvbatch
# ranks, pvserver ranks and the GUI.
SCRIPTS = pathlib.Path(__file__).parent / "scripts"


def run_paraview(script, *args, program="pvpython", ranks=None):
    command = [program, str(SCRIPTS / script), *map(str, args)]
    if ranks:
        command = ["mpiexec", "-n", str(ranks)] + command
    result = subprocess.run(command, capture_output=True, text=True, timeout=120, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr
    return result


# The checks below need a pvpython (or pvbatch) process but nothing of each other: they share the
# processes of PROCESSES (run_scripts: a start-up costs seconds, a check a fraction of one), each
# in a ParaView session and a folder of its own; each test asserts on its check's output.
# prepare_<check>(folder) writes a check's input files and returns its script and arguments.


def prepare_state_saved(folder):
    return ["state_saved.py", folder]


def prepare_source_reader_writer(folder):
    return ["source_reader_writer.py", folder / "galaxy.sgrid", shared_data("ct_head_64x64x93.vti")]


def prepare_every_producer(folder):
    grid = sparsegrid.scene("orbital", 5)
    grid.save(str(folder / "g.sgrid"))
    sparsegrid.interop.write_sgpp(grid, folder / "g.sgpp")
    sparsegrid.interop.write_tasmanian(grid, folder / "g.tsg")
    return ["every_producer.py", folder, shared_data("ct_head_64x64x93.vti")]


def prepare_bad_sgrid(folder):
    (folder / "bad.sgrid").write_bytes(b"SGVISGRD" + bytes(100))
    return ["read_bad_sgrid.py", folder / "bad.sgrid"]


@functools.cache
def sgpp_and_tasmanian_ranges(folder):
    """Grids written by Tasmanian (t.grid) and SG++ (s.grid, s.alpha) themselves and, read by the
    package, as .sgrid files (t.sgrid, s.sgrid); returns {name: the nodal value range}."""
    from sgtesting.fields import wavy
    from sgtesting.interop import BOXES, to_unit
    from sgtesting.sgpp_grids import pysgpp
    from sgtesting.tasmanian_grids import Tasmanian

    tasmanian = Tasmanian.makeLocalPolynomialGrid(3, 1, 5, 1, "localp")
    tasmanian.setDomainTransform(np.array(BOXES[1]))
    tasmanian.loadNeededPoints(wavy(to_unit(tasmanian.getNeededPoints(), BOXES[1])).reshape(-1, 1))
    tasmanian.write(str(folder / "t.grid"), bUseBinaryFormat=False)
    sgpp = pysgpp.Grid.createLinearGrid(3)
    sgpp.getGenerator().regular(6)
    storage = sgpp.getStorage()
    unit = np.array([[storage.getPoint(i).getStandardCoordinate(d) for d in range(3)] for i in range(sgpp.getSize())])
    alpha = pysgpp.DataVector(wavy(unit))
    pysgpp.createOperationHierarchisation(sgpp).doHierarchisation(alpha)
    (folder / "s.grid").write_text(sgpp.serialize())
    alpha.toFile(str(folder / "s.alpha"))
    ranges = {}
    for name, grid in (
        ("t", sparsegrid.read_tasmanian(folder / "t.grid")),
        ("s", sparsegrid.read_sgpp(folder / "s.grid")),
    ):
        grid.save(str(folder / f"{name}.sgrid"))
        values = grid.nodal_values()
        ranges[name] = (float(values.min()), float(values.max()))
    return ranges


def shots_arguments(how, folder):
    ranges = sgpp_and_tasmanian_ranges(folder)  # once for both checks, which share the folder
    return ["shots.py", how, folder] + [part for name in "ts" for part in (name, *ranges[name])]


def prepare_shots_in_pvpython(folder):
    return shots_arguments("open", folder)


def prepare_shots_in_pvbatch(folder):
    return shots_arguments("sgrid", folder)


def prepare_bad_sgpp_and_tasmanian(folder):
    (folder / "bad.tsg").write_text("TASMANIAN SG 8.3\nWARNING: do not edit this manually\nglobal\n")
    (folder / "bad.sgpp").write_text("linear\n9 3 1\n0\n0 1 0 0 0 1 0 0 0 1 0 0\n3\n1 1 1 1 1 1\n0\n")
    return ["open_bad.py", folder / "bad.tsg", folder / "bad.sgpp"]


def prepare_opened_by_content(folder):
    grid = sparsegrid.scene("orbital", 6)
    sparsegrid.write_sgpp(grid, folder / "g.grid")
    sparsegrid.write_tasmanian(grid, folder / "g.tsg")
    return ["open_bounds.py", folder / "g.grid", folder / "g.tsg"]


# The processes and their checks, in order. A check that renders must come first in its process:
# ParaView keeps state across ResetSession, and after an earlier render in the process
# view.ResetCamera() before a view's first Render() frames the box otherwise (the shots of the
# Tasmanian grid then differ from a fresh process's). state_saved also because its state holds
# what the session holds, and a session made before it could number its proxies on.
PROCESSES = {
    "pvpython": ("pvpython", ["state_saved", "source_reader_writer", "bad_sgrid", "bad_sgpp_and_tasmanian"]),
    "pvpython_producers": ("pvpython", ["every_producer"]),
    "pvpython_shots": ("pvpython", ["shots_in_pvpython"]),
    "pvbatch": ("pvbatch", ["shots_in_pvbatch", "opened_by_content"]),
}
FOLDERS = {"shots_in_pvpython": "shots", "shots_in_pvbatch": "shots"}  # the same files in both programs


@pytest.fixture(scope="module")
def checks(tmp_path_factory):
    """check(name): (the check's folder, its CompletedProcess); the checks of a process run once, when
    the first of them is asked for."""
    done, folders = {}, {}

    def check(name):
        process = next(process for process, (_, names) in PROCESSES.items() if name in names)
        if process not in done:
            program, names = PROCESSES[process]
            scripts = {}
            for each in names:
                folder = FOLDERS.get(each, each)
                if folder not in folders:
                    folders[folder] = tmp_path_factory.mktemp(folder)
                script, *args = globals()[f"prepare_{each}"](folders[folder])
                scripts[each] = [SCRIPTS / script, *args]
            results = run_scripts([program], scripts, tmp_path_factory.mktemp(process), 120 * len(scripts))
            done[process] = {each: (folders[FOLDERS.get(each, each)], results[each]) for each in scripts}
        folder, result = done[process][name]
        assert result.returncode == 0, result.stdout + result.stderr
        return folder, result

    return check


def test_source_reader_writer_and_filters(checks):
    folder, result = checks("source_reader_writer")
    out = folder / "galaxy.sgrid"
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


def test_every_sparse_grid_producer_shows_as_a_sparse_grid_volume(checks):
    """Show() (and the GUI's first Apply) picks the Sparse Grid Volume for the source, the three
    readers and Volume To Sparse Grid, and that default draws the volume."""
    tmp_path, result = checks("every_producer")
    shown = [line.split()[1:] for line in result.stdout.splitlines() if line.startswith("SHOWN")]
    assert shown == [
        [name, "'Sparse", "Grid", "Volume'"] for name in ("source", "sgrid", "sgpp", "tasmanian", "volume")
    ]
    for name, _, _, _ in shown:
        image = read_png(tmp_path / f"{name}.png")[:, :3].astype(int)
        hidden = read_png(tmp_path / f"{name}_hidden.png")[:, :3].astype(int)
        drawn = (np.abs(image - hidden).sum(axis=1) > 30).mean()
        assert drawn > 0.01, f"{name}: the default Show drew {drawn:.1%} of the view"


def test_state_files_restore_the_sparse_grid_volume(checks):
    """Save State (.pvsm) and the Python state (smstate) restore the Sparse Grid Volume with its
    colour preset, opacity, mode and level-of-detail settings: the same image, bit for bit (each
    state loaded in a pvpython of its own)."""
    tmp_path, _ = checks("state_saved")
    saved = read_png(tmp_path / "saved.png")
    for state in ("state.pvsm", "state.py"):
        result = subprocess.run(
            ["pvpython", str(SCRIPTS / "state_loaded.py"), str(tmp_path / state), str(tmp_path / f"{state}.png")],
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


def test_bad_files_give_errors_not_crashes(checks):
    _, result = checks("bad_sgrid")
    assert "unsupported format version 0" in result.stderr
    assert "POINTS 0" in result.stdout


def test_pvbatch_on_two_ranks_writes_one_file(tmp_path):
    out = tmp_path / "orbital.sgrid"
    run_paraview("save_orbital.py", out, program="pvbatch", ranks=2)
    assert (
        sparsegrid.SparseGrid.load(str(out)).surpluses.tobytes() == sparsegrid.scene("orbital", 5).surpluses.tobytes()
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["orbital.sgrid"]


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
            "--no-proxy",  # previews of exact rays: the proxy of this level-6 grid is exact already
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


def test_the_default_look_does_not_depend_on_the_rank_count(tmp_path):
    """Show() with every default: ParaView derives the opacity unit distance from the data
    information, which sums over ranks; every rank's output holds the grid, but only piece 0 its
    extent, so the defaults, the counts and the picture are those of one rank."""
    looks, images = {}, {}
    for ranks in (1, 2, 3):
        out = tmp_path / f"look{ranks}.png"
        result = run_paraview("default_look.py", out, program="pvbatch", ranks=ranks)
        looks[ranks] = next(line for line in result.stdout.splitlines() if line.startswith("LOOK"))
        images[ranks] = read_png(out)
    assert looks[2] == looks[1] and looks[3] == looks[1], looks
    assert looks[1].split()[2:] == [str(65**3), str(64**3)]
    assert np.array_equal(images[2], images[1]) and np.array_equal(images[3], images[1])


def test_client_server_renders_on_both_server_ranks(tmp_path):
    script = SCRIPTS / "passes_and_ranks.py"
    with pvserver(2, MPI_ENV) as (port, server):
        out = tmp_path / "cs"
        result = subprocess.run(
            ["pvpython", str(script), str(port), str(out)],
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


def test_gui_starts_headless_with_the_plugin_and_runs_a_script(tmp_path):
    result = subprocess.run(
        ["paraview", f"--script={SCRIPTS / 'gui_headless.py'}"],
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


# Continuous refinement (scripts/gui_refinement.py): the GUI renders pass after pass by itself until the
# image is complete, and a mouse drag pauses and restarts it.
def run_gui_refinement(tmp_path, env, server=None):
    return run_gui_script(tmp_path, SCRIPTS / "gui_refinement.py", "refinement.json", gui_env(tmp_path, env), server)[1]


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


def test_sgpp_and_tasmanian_files_open_in_pvpython_and_render_as_in_pvbatch(checks):
    """Files written by SG++ and Tasmanian themselves open with OpenDataFile (the readers are
    chosen by content) and render as the same grids read from .sgrid files in pvbatch."""
    tmp_path, result = checks("shots_in_pvpython")
    assert result.stdout.split("READER")[1:] == [" TasmanianReader\n", " SGppReader\n"]
    checks("shots_in_pvbatch")
    for name in "ts":
        ours, reference = read_png(tmp_path / f"{name}_pvpython.png"), read_png(tmp_path / f"{name}_pvbatch.png")
        assert reference.std() > 5
        assert np.array_equal(ours, reference), f"{name}: {int((ours != reference).any(axis=-1).sum())} pixels differ"


def test_bad_sgpp_and_tasmanian_files_give_errors_not_crashes(checks):
    tmp_path, result = checks("bad_sgpp_and_tasmanian")
    assert "a Tasmanian 'global' grid: only local polynomial grids can be read" in result.stderr
    assert f"cannot open '{tmp_path / 'bad.alpha'}'" in result.stderr
    assert "POINTS TasmanianReader 0" in result.stdout and "POINTS SGppReader 0" in result.stdout


def test_pvsgrender_renders_sgpp_and_tasmanian_files_as_the_same_grid(tmp_path, checks):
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
    # pvbatch's OpenDataFile chooses the reader by the file's content, whatever the extension (the
    # same files, written for this check).
    _, result = checks("opened_by_content")
    assert result.stdout.count("(-1.0, 1.0, -1.0, 1.0, -1.0, 1.0)") == 2
    assert "READER SGppReader" in result.stdout and "READER TasmanianReader" in result.stdout
