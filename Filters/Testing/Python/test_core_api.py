"""The sparsegrid Python API over the numeric core."""

# ctest labels: core
import threading
import time

import numpy as np
import pytest

import sparsegrid
from sgtesting.fields import smooth_bump, wavy

BOUNDS = ((-1.0, 2.0), (0.0, 0.5), (10.0, 11.0))


def to_unit(p):
    lo = np.array([b[0] for b in BOUNDS])
    hi = np.array([b[1] for b in BOUNDS])
    return (p - lo) / (hi - lo)


def test_point_counts_follow_closed_form():
    for n in range(1, 15):
        assert sparsegrid.point_count(n) == 2 ** (n - 1) * (n * n - n + 2) - 1
    with pytest.raises(ValueError, match="outside"):
        sparsegrid.point_count(31)


def test_from_function_interpolates_at_the_nodes():
    g = sparsegrid.SparseGrid.from_function(8, lambda p: wavy(to_unit(p)), bounds=BOUNDS, boundary=True, name="wavy")
    assert (g.level, g.boundary, g.name) == (8, True, "wavy")
    assert g.bounds == [list(b) for b in BOUNDS]
    pts = g.points()
    assert pts.shape == (g.num_points, 3)
    assert pts.min(axis=0).tolist() == [b[0] for b in BOUNDS]
    assert pts.max(axis=0).tolist() == [b[1] for b in BOUNDS]
    expected = wavy(to_unit(pts))
    np.testing.assert_allclose(g.evaluate(pts), expected, rtol=1e-13, atol=0)
    np.testing.assert_allclose(g.nodal_values(), expected, rtol=1e-13, atol=0)


def test_from_nodal_values_matches_from_function():
    a = sparsegrid.SparseGrid.from_function(7, smooth_bump)
    b = sparsegrid.SparseGrid.from_nodal_values(7, smooth_bump(a.points()))
    assert np.array_equal(a.surpluses, b.surpluses)
    with pytest.raises(ValueError, match="nodal values were given"):
        sparsegrid.SparseGrid.from_nodal_values(7, np.zeros(5))


def test_function_is_called_in_chunks():
    sizes = []

    def f(p):
        sizes.append(len(p))
        return smooth_bump(p)

    g = sparsegrid.SparseGrid.from_function(9, f, chunk=10000)
    assert sum(sizes) == g.num_points
    assert max(sizes) == 10000


def test_surpluses_are_a_view_without_copy():
    g = sparsegrid.SparseGrid(5)
    s = g.surpluses
    assert s.dtype == np.float64 and s.shape == (g.num_points,)
    s[0] = 3.0  # the level-1 hat: value 3 at the centre
    assert g.evaluate(np.array([[0.5, 0.5, 0.5]]))[0] == 3.0
    del g
    assert s[0] == 3.0  # the view keeps the coefficients alive


def test_eps_bound_holds(rng):
    g = sparsegrid.SparseGrid.from_function(10, smooth_bump)
    x = rng.random((20000, 3))
    exact = g.evaluate(x)
    for eps in (1e-7, 1e-5, 1e-3, 1e-1):
        bound, kept = g.truncation(eps)
        assert bound <= eps
        err = np.abs(g.evaluate(x, eps=eps) - exact).max()
        assert err <= bound + 1e-13, (eps, err, bound, kept)
    assert g.truncation(1e-1)[1] < len(g.subspace_levels())


def test_gradient_matches_finite_differences(rng):
    g = sparsegrid.SparseGrid.from_function(6, lambda p: wavy(to_unit(p)), bounds=BOUNDS, boundary=True)
    x = np.array([b[0] for b in BOUNDS]) + rng.random((50, 3)) * 0.9 * np.array([b[1] - b[0] for b in BOUNDS])
    grad = g.gradient(x)
    h = 1e-7
    for d in range(3):
        step = np.zeros(3)
        step[d] = h
        fd = (g.evaluate(x + step) - g.evaluate(x)) / h
        np.testing.assert_allclose(grad[:, d], fd, rtol=1e-4, atol=1e-4)


def test_thread_count_does_not_change_results(rng):
    g = sparsegrid.SparseGrid.from_function(9, smooth_bump)
    x = rng.random((50001, 3))
    assert np.array_equal(g.evaluate(x, threads=1), g.evaluate(x, threads=2))
    assert np.array_equal(g.evaluate(x, threads=1), g.evaluate(x, threads=5))


def test_special_points():
    g = sparsegrid.SparseGrid.from_function(6, smooth_bump)
    pts = np.array(
        [[0.0, 0.5, 0.5], [1.0, 1.0, 1.0], [1.5, 0.5, 0.5], [np.nan, 0.5, 0.5], [0.5, np.inf, 0.5], [0.5, 0.5, 0.5]]
    )
    v = g.evaluate(pts)
    assert v[0] == 0.0 and v[1] == 0.0 and v[2] == 0.0
    assert np.isnan(v[3]) and np.isnan(v[4])
    assert v[5] == pytest.approx(smooth_bump(pts[5:6])[0], rel=1e-15)


def test_save_load_round_trip(tmp_path):
    g = sparsegrid.SparseGrid.from_function(
        7, lambda p: wavy(to_unit(p)), bounds=BOUNDS, boundary=True, name="temperature"
    )
    path = tmp_path / "t.sgrid"
    g.save(str(path))
    back = sparsegrid.SparseGrid.load(str(path))
    assert (back.level, back.boundary, back.name, back.bounds) == (7, True, "temperature", g.bounds)
    assert back.surpluses.tobytes() == g.surpluses.tobytes()
    assert [p.name for p in tmp_path.iterdir()] == ["t.sgrid"]


def test_errors_carry_the_core_message(tmp_path):
    with pytest.raises(ValueError, match="outside"):
        sparsegrid.SparseGrid(0)
    with pytest.raises(MemoryError, match="needs .* bytes"):
        sparsegrid.SparseGrid(27)
    with pytest.raises(ValueError, match="bounds along y"):
        sparsegrid.SparseGrid(3, bounds=((0, 1), (2, 2), (0, 1)))
    g = sparsegrid.SparseGrid(4)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        g.evaluate(np.zeros((4, 2)))
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        g.evaluate(np.zeros(3))
    with pytest.raises(ValueError, match="eps"):
        g.evaluate(np.zeros((1, 3)), eps=-1.0)
    with pytest.raises(ValueError, match="must be finite"):
        sparsegrid.SparseGrid.from_function(4, lambda p: np.where(p[:, 0] > 0.6, np.nan, 1.0))
    with pytest.raises(ValueError, match="N values"):
        sparsegrid.SparseGrid.from_function(4, lambda p: np.zeros((len(p), 2)))
    with pytest.raises(ZeroDivisionError):
        sparsegrid.SparseGrid.from_function(4, lambda p: 1 / 0)
    bad = tmp_path / "bad.sgrid"
    bad.write_bytes(b"not a sparse grid at all, just some text" * 4)
    with pytest.raises(sparsegrid.FormatError, match="wrong magic"):
        sparsegrid.SparseGrid.load(str(bad))
    with pytest.raises(RuntimeError, match="cannot open"):
        sparsegrid.SparseGrid.load(str(tmp_path / "missing.sgrid"))


def test_gil_is_released_during_evaluation(rng):
    g = sparsegrid.SparseGrid.from_function(12, smooth_bump)
    x = rng.random((1_500_000, 3))
    ticks, seen = [0], {}

    def evaluate():
        seen["before"] = ticks[0]
        g.evaluate(x, threads=1)
        seen["after"] = ticks[0]

    worker = threading.Thread(target=evaluate)
    worker.start()
    while worker.is_alive():
        ticks[0] += 1
        time.sleep(0.001)
    # A held GIL would stop this thread for the whole call: it could tick only at the switches
    # around it. Released, it ticks throughout (about 1000 times here).
    assert seen["after"] - seen["before"] > 10, seen
