"""The Sparse Grid Volume's Slice mode in ParaView: each pixel of the view shows the grid's value
where its ray meets the plane, at any zoom (the plane is sampled at the view's resolution, not a
fixed one); the same picture in pvbatch and from two pvserver ranks; the plane widget in the GUI."""

# ctest labels: paraview mpi
import json
import pathlib
import subprocess

import pytest

import numpy as np

import sparsegrid
from sgtesting.images import read_png
from sgtesting.paraview_gui import play_and_record, plugin_errors
from sgtesting.processes import MPI_ENV, pvserver

SCRIPTS = pathlib.Path(__file__).parent / "scripts"
BOUNDS = ((0.0, 2.0), (0.0, 1.0), (0.0, 1.0))
W, H = 160, 120
Z = 0.37  # the plane z = Z, seen from above with a parallel camera
VIEWS = {"whole": ((1.0, 0.5), 0.6), "zoomed": ((1.31, 0.62), 0.6 / 16)}  # centre, parallel scale


def wave(p):
    return np.sin(7 * p[:, 0]) * np.cos(9 * p[:, 1]) + 2 * p[:, 2] * p[:, 0]


def expected_grey(grid, centre, scale, lo, hi):
    """Each pixel's grey level: the grid at its centre on the plane, through the ramp; NaN off the
    box (and on a one-pixel rim round it, where the box's edge falls)."""
    px, py = np.meshgrid(np.arange(W) + 0.5, np.arange(H) + 0.5)
    x = centre[0] + (2 * px / W - 1) * scale * W / H
    y = centre[1] + (2 * py / H - 1) * scale
    pixel = 2 * scale / H
    inside = (x > BOUNDS[0][0] + pixel) & (x < BOUNDS[0][1] - pixel) & (y > BOUNDS[1][0] + pixel)
    inside &= y < BOUNDS[1][1] - pixel
    points = np.stack([x.ravel(), y.ravel(), np.full(x.size, Z)], axis=1)
    grey = np.clip((grid.evaluate(points) - lo) / (hi - lo), 0, 1).reshape(H, W) * 255
    grey[~inside] = np.nan
    return grey  # bottom row first, as read_png


def run(tmp_path, target, program, grid):
    out = tmp_path / program
    out.mkdir()
    path = tmp_path / "wave.sgrid"
    grid.save(str(path))
    values = grid.nodal_values()
    lo, hi = float(values.min()), float(values.max())
    command = [program, str(SCRIPTS / "slice_mode.py"), target, str(path), str(out), json.dumps(VIEWS)]
    command += [str(v) for v in (W, H, Z, lo, hi)]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr[-4000:]
    line = next(line for line in result.stdout.splitlines() if line.startswith("RESULT "))
    images = {name: read_png(out / f"{name}.png") for name in [*VIEWS, "loaded"]}
    return json.loads(line[len("RESULT ") :]), images, (lo, hi)


def check(result, images, grid, lo, hi):
    assert result == {"mode": "Slice", "plane": "Plane", "colored": ["FIELD", "wave"]}
    assert np.array_equal(images["loaded"], images["zoomed"])  # the state restores mode and plane
    for name, (centre, scale) in VIEWS.items():
        image = images[name].reshape(H, W, -1).astype(float)
        expected = expected_grey(grid, centre, scale, lo, hi)
        inside = ~np.isnan(expected)
        assert inside.mean() > 0.5, name
        assert np.all(image[inside, 0] == image[inside, 1]) and np.all(image[inside, 1] == image[inside, 2])
        error = np.abs(image[inside, 0] - expected[inside])
        # Within 2 of 255 levels (the colour table's sampling and 8 bits), at every zoom.
        assert np.mean(error <= 2.0) > 0.995, (name, np.mean(error <= 2.0), error.max())
        assert image[inside, 0].std() > 2, name  # structure, not a flat colour


PVBATCH_IMAGES = {}


def test_slice_mode_in_pvbatch_on_one_and_two_ranks(tmp_path):
    grid = sparsegrid.SparseGrid.from_function(8, wave, bounds=BOUNDS, boundary=True, name="wave")
    result, images, (lo, hi) = run(tmp_path, "builtin", "pvbatch", grid)
    check(result, images, grid, lo, hi)
    PVBATCH_IMAGES.update(images)
    two = tmp_path / "two"
    two.mkdir()
    command = ["mpiexec", "-n", "2", "pvbatch", str(SCRIPTS / "slice_mode.py"), "builtin"]
    command += [str(tmp_path / "wave.sgrid"), str(two), json.dumps(VIEWS)] + [str(v) for v in (W, H, Z, lo, hi)]
    ranks = subprocess.run(command, capture_output=True, text=True, timeout=300, env=MPI_ENV)
    assert ranks.returncode == 0, ranks.stdout + ranks.stderr[-4000:]
    for name in VIEWS:
        assert np.array_equal(read_png(two / f"{name}.png"), images[name]), name


def test_slice_mode_from_two_pvserver_ranks(tmp_path):
    grid = sparsegrid.SparseGrid.from_function(8, wave, bounds=BOUNDS, boundary=True, name="wave")
    with pvserver(2, MPI_ENV) as (port, server):
        try:
            result, images, (lo, hi) = run(tmp_path, str(port), "pvpython", grid)
        except AssertionError as error:
            raise AssertionError(f"{error}\nserver:\n{server.text[-4000:]}") from None
    check(result, images, grid, lo, hi)
    for name, reference in PVBATCH_IMAGES.items():
        assert np.array_equal(images[name], reference), name


@pytest.mark.parametrize("mode", ["builtin", "cs"])
def test_the_gui_chooses_slice_mode_with_its_plane_widget(mode, tmp_path):
    """Display section: Slice in the mode's combo box shows the plane of Slice Type (through the
    box's centre) with its plane widget; hiding the widget leaves the slice."""
    grid = sparsegrid.SparseGrid.from_function(6, wave, bounds=BOUNDS, boundary=True, name="wave")
    grid.save(str(tmp_path / "wave.sgrid"))
    out = tmp_path / "out"
    out.mkdir()
    if mode == "builtin":
        records = play_and_record("slice_mode.xml", tmp_path, out, MPI_ENV)
    else:
        with pvserver(2, MPI_ENV) as (port, server):
            try:
                records = play_and_record("slice_mode.xml", tmp_path, out, MPI_ENV, f"cs://localhost:{port}")
                assert not plugin_errors(server.text), "the server reported errors"
            except AssertionError as error:
                raise AssertionError(f"{error}\nserver:\n{server.text[-4000:]}") from None
    assert sorted(records) == ["no_widget", "volume", "widget"]
    assert records["volume"][0]["shown"]["wave.sgrid"]["SparseGridRenderMode"] == "Emission-Absorption"
    shown = records["widget"][0]["shown"]["wave.sgrid"]
    assert shown["representation"] == "Sparse Grid Volume" and shown["SparseGridRenderMode"] == "Slice"
    assert shown["slice"] == {"origin": [1.0, 0.5, 0.5], "normal": [1.0, 0.0, 0.0]}  # the box's centre
    volume, widget, plain = (records[name][1].astype(int) for name in ("volume", "widget", "no_widget"))
    assert plain[:, :3].std() > 10  # the coloured slice
    # The slice stands across the box at x = 1: where it is drawn, the volume's picture changed.
    assert (plain != volume).any(axis=-1).mean() > 0.05
    drawn = (widget != plain).any(axis=-1)
    assert drawn.mean() > 0.01, f"the plane widget changed {drawn.mean():.1%} of the view"
