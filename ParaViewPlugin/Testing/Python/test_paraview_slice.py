"""Sparse Grid Slice in ParaView: the filter on the source and a reader, coloured by the value,
the same picture and data information on 1 and 2 pvbatch ranks."""

# ctest labels: paraview mpi
import ast
import pathlib
import subprocess

import numpy as np

import sparsegrid
from sgtesting.images import read_png
from sgtesting.processes import MPI_ENV

SCRIPTS = pathlib.Path(__file__).parent / "scripts"
BOUNDS = ((0.0, 2.0), (0.0, 1.0), (0.0, 1.0))
KEYS = ("DEFAULTS", "INFO", "OBLIQUE", "SOURCE")


def wave(p):
    return np.sin(4 * p[:, 0]) * np.cos(5 * p[:, 1]) + p[:, 2]


def run(tmp_path, ranks):
    grid = sparsegrid.SparseGrid.from_function(7, wave, bounds=BOUNDS, boundary=True, name="wave")
    grid.save(str(tmp_path / "wave.sgrid"))
    png = tmp_path / f"slice_{ranks}.png"
    command = [
        "mpiexec",
        "-n",
        str(ranks),
        "pvbatch",
        str(SCRIPTS / "slice.py"),
        str(tmp_path / "wave.sgrid"),
        str(png),
    ]
    result = subprocess.run(command, capture_output=True, text=True, timeout=180, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = {}
    at = []
    for line in result.stdout.splitlines():
        if line.startswith("AT "):
            at.append([float(v) for v in line.split()[1:]])
        elif line.split() and line.split()[0].isupper():
            lines[line.split()[0]] = line.split(maxsplit=1)[1]
    return lines, np.array(at), read_png(png)


def test_sparse_grid_slice_in_pvbatch_on_one_and_two_ranks(tmp_path, baselines):
    one, at, image = run(tmp_path, 1)
    # The Origin defaults to the box's centre (the plane widget's bounds domain).
    assert ast.literal_eval(one["DEFAULTS"].rsplit(" ", 1)[0].replace("] [", "], [")) == (
        [1.0, 0.5, 0.5],
        [0.0, 0.0, 1.0],
    )
    assert one["DEFAULTS"].endswith(" 512")
    assert one["CATEGORY"] == "Sparse Grid"
    assert one["REPRESENTATION"] == "'Surface' wave"
    # The oblique slice equals the file's grid evaluated at its points; the data information
    # counts its points once and has its value range.
    points, cells, value_range = one["INFO"].split(maxsplit=2)
    count, error, low, high = (float(v) for v in one["OBLIQUE"].split())
    assert int(points) == count > 200 * 50 and int(cells) > 199 * 49
    assert error <= 1e-12
    assert ast.literal_eval(value_range) == [low, high] and high - low > 1.0
    # The slice of the source, fetched from the server, equals the core's evaluation of the scene.
    assert one["SOURCE"] == f"{33 * 33} {32 * 32}"
    scene = sparsegrid.scene("marschner-lobb", 6)
    assert np.all(at[:, 1] == 0.1)
    np.testing.assert_allclose(at[:, 3], scene.evaluate(at[:, :3]), rtol=0, atol=1e-12)

    # Two ranks: every rank holds the grid, piece 0 slices; the same data information and picture.
    two, at_two, image_two = run(tmp_path, 2)
    assert [two[k] for k in KEYS] == [one[k] for k in KEYS]
    assert np.array_equal(at_two, at)
    differ = int((image_two != image).any(axis=-1).sum())
    assert differ == 0, f"2 ranks: {differ} pixels differ from 1 rank"
    assert image[:, :3].std() > 20  # a coloured slice, not a flat background
    baselines.assert_png_matches(tmp_path / "slice_1.png", "wave")


def test_the_gui_shows_the_plane_widget_of_the_slice(tmp_path):
    """In the GUI the slice's properties carry ParaView's interactive plane widget: it is drawn
    (red handles) while the slice is the active source and goes away with Hide3DWidgets."""
    config = tmp_path / "config" / "ParaView"
    config.mkdir(parents=True)
    (config / "ParaView5.11.0.ini").write_text("[General]\nGeneralSettings.ShowWelcomeDialog=false\n")
    env = dict(MPI_ENV, XDG_CONFIG_HOME=str(tmp_path / "config"), SPARSEGRID_GUI_OUT=str(tmp_path))
    result = subprocess.run(
        ["paraview", f"--script={SCRIPTS / 'slice_gui.py'}"], capture_output=True, text=True, timeout=120, env=env
    )
    assert result.returncode == 0, result.stdout + result.stderr
    assert (tmp_path / "done.txt").read_text() == "done"
    shown = read_png(tmp_path / "widget.png").astype(int)
    hidden = read_png(tmp_path / "nowidget.png").astype(int)
    assert hidden[:, :3].std() > 5  # the coloured slice
    widget = (shown != hidden).any(axis=-1)
    assert widget.mean() > 0.02, f"the widget changed {widget.mean():.1%} of the view"
    pixels = shown[widget]
    red = (pixels[:, 0] > 150) & (pixels[:, 1] < 80) & (pixels[:, 2] < 80)
    assert red.mean() > 0.2
