"""Adaptive grids in ParaView: an .sgrid file of a point set and the Sparse Grid Source's adaptive
point-source scene open as Sparse Grid Volumes whose Slice mode shows the grids' values exactly
(the source zoomed on its Gaussian of width 0.001); the same pictures in pvbatch on one and two
ranks and from two pvserver ranks."""

# ctest labels: paraview mpi
import json
import pathlib
import subprocess

import numpy as np

import sparsegrid
from sgtesting.images import read_png
from sgtesting.processes import MPI_ENV, pvserver
from sgtesting.sgpp_grids import refined

SCRIPTS = pathlib.Path(__file__).parent / "scripts"
W, H = 160, 120
Z = 0.43  # the plane z = Z, seen from above with a parallel camera


def grid():
    sgpp, alpha = refined(True, steps=8)
    return sparsegrid.from_sgpp(sgpp, alpha)


def run(folder, command, target, ours):
    """Runs the script with `command` (pvbatch, mpiexec ... pvbatch, pvpython) against `target`."""
    out = folder / "out"
    out.mkdir(parents=True)
    path = folder / "adaptive.sgrid"
    ours.save(str(path))
    values = ours.nodal_values()
    lo, hi = float(values.min()), float(values.max())
    args = [*command, str(SCRIPTS / "adaptive.py"), target, str(path), str(out), str(lo), str(hi)]
    result = subprocess.run(args, capture_output=True, text=True, timeout=300, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr[-4000:]
    line = next(line for line in result.stdout.splitlines() if line.startswith("RESULT "))
    images = {name: read_png(out / f"{name}.png").reshape(H, W, -1) for name in ("slice", "source")}
    return json.loads(line[len("RESULT ") :]), images, (lo, hi)


IMAGES = {}


def expected_grey(grid, centre, scale, z, lo, hi, box):
    """Each pixel's grey level: the grid at its centre on the plane z, through the ramp [lo, hi];
    NaN off the box (and on a one-pixel rim round it). Bottom row first, as read_png."""
    px, py = np.meshgrid(np.arange(W) + 0.5, np.arange(H) + 0.5)
    x = centre[0] + (2 * px / W - 1) * scale * W / H
    y = centre[1] + (2 * py / H - 1) * scale
    rim = 2 * scale / H
    inside = (x > box[0] + rim) & (x < box[1] - rim) & (y > box[0] + rim) & (y < box[1] - rim)
    points = np.stack([x.ravel(), y.ravel(), np.full(x.size, z)], axis=1)
    grey = np.clip((grid.evaluate(points) - lo) / (hi - lo), 0, 1).reshape(H, W) * 255
    grey[~inside] = np.nan
    return grey


def check(result, images, ours, lo, hi):
    assert result == {"representation": "Sparse Grid Volume", "source_representation": "Sparse Grid Volume"}
    source = sparsegrid.adaptive_scene("point-source", 3, threshold=0.01, max_points=30000)
    assert not source.is_regular
    views = {
        "slice": expected_grey(ours, (0.5, 0.5), 0.55, Z, lo, hi, (0.0, 1.0)),
        "source": expected_grey(source, (0.5, -0.5), 0.004, 0.0, 0.0, 1.0, (-1.0, 1.0)),
    }
    for name, expected in views.items():
        inside = ~np.isnan(expected)
        grey = images[name][inside, 0].astype(float)
        assert inside.mean() > 0.5, name
        # Within 2 of 255 levels (the colour table's sampling and 8 bits).
        assert np.mean(np.abs(grey - expected[inside]) <= 2.0) > 0.995, name
        assert grey.std() > 10, name  # the front, the Gaussian


def test_adaptive_grids_in_pvbatch_on_one_and_two_ranks(tmp_path):
    ours = grid()
    assert not ours.is_regular
    result, images, (lo, hi) = run(tmp_path / "one", ["pvbatch"], "builtin", ours)
    check(result, images, ours, lo, hi)
    IMAGES.update(images)
    _, two, _ = run(tmp_path / "two", ["mpiexec", "-n", "2", "pvbatch"], "builtin", ours)
    for name in images:
        assert np.array_equal(two[name], images[name]), name


def test_adaptive_grids_from_two_pvserver_ranks(tmp_path):
    ours = grid()
    with pvserver(2, MPI_ENV) as (port, server):
        try:
            result, images, (lo, hi) = run(tmp_path, ["pvpython"], str(port), ours)
        except AssertionError as error:
            raise AssertionError(f"{error}\nserver:\n{server.text[-4000:]}") from None
    check(result, images, ours, lo, hi)
    for name, reference in IMAGES.items():
        assert np.array_equal(images[name], reference), name
