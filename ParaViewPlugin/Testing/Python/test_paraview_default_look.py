"""The first Show() of a sparse grid image: coloured by its value, with a colour map over the nodal
range and an opacity fitted to a sample of the values (pvbatch and two pvserver ranks)."""

# ctest labels: paraview mpi
import json
import pathlib
import subprocess

import numpy as np

import sparsegrid
from sgtesting.images import read_png
from sgtesting.paths import shared_data
from sgtesting.processes import MPI_ENV, pvserver

SCRIPTS = pathlib.Path(__file__).parent / "scripts"

PLASTIC = 1.324717957244746025960908854


def sample(grid, count=4096):
    """The sample the server takes, written again: the R3 sequence over the box, evaluated."""
    steps = np.array([PLASTIC**-1, PLASTIC**-2, PLASTIC**-3])
    unit = np.mod(0.5 + np.arange(count)[:, None] * steps, 1.0)
    lo, hi = np.array(grid.bounds).reshape(3, 2).T
    return np.sort(grid.evaluate(lo + unit * (hi - lo)))


def otsu_start(quantiles, min_object=0.2):
    """Otsu's threshold over 256 bins of the piecewise-uniform distribution of the quantiles;
    the median unless at least min_object of the mass lies above it."""
    q = np.asarray(quantiles)
    edges = np.linspace(q[0], q[-1], 257)
    below = np.interp(edges, q, np.linspace(0.0, 1.0, len(q)))  # the piecewise-linear CDF
    below[0], below[-1] = 0.0, 1.0  # all of a point mass at the minimum lies in the first bin
    mass, centre = np.diff(below), 0.5 * (edges[1:] + edges[:-1])
    weight, moment = np.cumsum(mass)[:-1], np.cumsum(mass * centre)[:-1]
    inside = (weight > 0) & (weight < 1)
    total = (mass * centre).sum()
    variance = np.full(weight.shape, -1.0)
    variance[inside] = (total * weight - moment)[inside] ** 2 / (weight * (1 - weight))[inside]
    best = int(np.argmax(variance))
    threshold, above = edges[best + 1], 1.0 - weight[best]
    return threshold if above >= min_object else q[(len(q) - 1) // 2]


def opacity_at(points, values):
    xs, ys = points[0::4], points[1::4]
    return np.interp(values, xs, ys)


def optical_depth(look, values):
    bounds = np.array(look["bounds"]).reshape(3, 2)
    ray = (bounds[:, 1] - bounds[:, 0]).mean()
    return ray / look["unit_distance"] * -np.log1p(-opacity_at(look["opacity"], values)).mean()


def check_look(look, grid, value):
    nodal = grid.nodal_values()
    lo, hi = float(nodal.min()), float(nodal.max())
    assert look["representation"] == "Sparse Grid Volume"
    assert look["color_by"] == ["FIELD", value]
    # The colour map spans the nodal range; so does the opacity, which ParaView rescales with it.
    # (The saved grid is rank 0's; with two ranks, Volume To Sparse Grid's other rank rounds its
    # nodal minimum differently, by 1e-14.)
    points, tolerance = look["opacity"], 1e-12 * max(abs(lo), abs(hi))
    assert np.allclose([look["rgb"][0], look["rgb"][-4], points[0], points[-4]], [lo, hi, lo, hi], atol=tolerance)
    # The quantiles are those of the sample, and the opacity starts where the rule says.
    values = sample(grid)
    expected = np.quantile(values, np.linspace(0, 1, 33))
    assert np.allclose(look["quantiles"], expected, rtol=1e-12, atol=1e-12 * np.abs(values).max())
    start = max(otsu_start(np.clip(look["quantiles"], lo, hi)), lo)
    transparent = [points[4 * k] for k in range(len(points) // 4) if points[4 * k + 1] == 0.0]
    assert np.isclose(max(transparent), start, rtol=1e-9), (transparent, start)
    # Translucent: a ray through the sampled values has optical depth 1 on average. The fit sees
    # 33 quantiles of the sample, spreading each 1/32 of it evenly between two quantiles; this
    # uses the sample itself, so the two differ by that summary, most in a heavy tail (a tenth).
    assert 0.0 < points[-3] < 0.9
    assert abs(optical_depth(look, values) - 1.0) < 0.1, optical_depth(look, values)
    return start, values


def run_look(tmp_path, target, program):
    out = tmp_path / program
    out.mkdir()
    command = [program, str(SCRIPTS / "first_show.py"), target, str(out), str(shared_data("ct_head_64x64x93.vti"))]
    result = subprocess.run(command, capture_output=True, text=True, timeout=600, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr[-4000:]
    line = next(line for line in result.stdout.splitlines() if line.startswith("RESULT "))
    looks = json.loads(line[len("RESULT ") :])
    galaxy_start, _ = check_look(looks["galaxy"], sparsegrid.SparseGrid.load(str(out / "galaxy.sgrid")), "galaxy")
    head_start, head = check_look(looks["head"], sparsegrid.SparseGrid.load(str(out / "head.sgrid")), "scalars")
    # The galaxy's cores are a sparse feature: the median keeps its outskirts; the head is an
    # object in air: Otsu's threshold leaves the air transparent.
    assert galaxy_start == looks["galaxy"]["quantiles"][16]
    assert head_start > looks["head"]["quantiles"][16] and (head > head_start).mean() > 0.2
    # The user's opacity is kept: ParaView only rescales it to the new grid's range (Grow and
    # update on Apply), it is not fitted again.
    again, mine = np.array(looks["galaxy_again"]["opacity"]), np.array(looks["mine"])
    assert np.array_equal(again[1::4], mine[1::4])
    scale = (again[-4] - again[0]) / (mine[-4] - mine[0])
    assert np.allclose(again[0::4], again[0] + scale * (mine[0::4] - mine[0]), rtol=1e-12, atol=1e-15)
    images = {name: read_png(out / f"{name}.png") for name in ("galaxy", "head")}
    for name, image in images.items():
        assert image.std() > 5, name  # the volume shows
    return looks, images


PVBATCH = {}  # the pvbatch test's result, for the client-server test to compare with


def test_the_first_show_colours_by_the_value_in_pvbatch(tmp_path):
    looks, images = run_look(tmp_path, "builtin", "pvbatch")
    assert looks["ranks"] == 1
    PVBATCH.update(looks=looks, images=images)


def test_the_first_show_looks_the_same_on_two_server_ranks(tmp_path):
    with pvserver(2, MPI_ENV) as (port, server):
        try:
            looks, images = run_look(tmp_path, str(port), "pvpython")
        except AssertionError as error:
            raise AssertionError(f"{error}\nserver:\n{server.text[-4000:]}") from None
    assert looks["ranks"] == 2
    for name in ("galaxy", "head"):
        mine, theirs = looks[name], PVBATCH["looks"][name]
        assert [mine["representation"], mine["color_by"]] == [theirs["representation"], theirs["color_by"]]
        for key in ("rgb", "opacity", "unit_distance", "bounds", "quantiles"):
            # Volume To Sparse Grid hierarchizes the pieces of the ranks: rounding (1e-14) differs.
            assert np.allclose(mine[key], theirs[key], rtol=1e-12, atol=1e-12), (name, key)
    # The head's box is not the unit cube around the origin: its ranks' renderers must clip
    # alike (the mapper reports the grid's box on every rank, not its piece's empty extent).
    for name in ("galaxy", "head"):
        assert np.array_equal(images[name], PVBATCH["images"][name]), name
