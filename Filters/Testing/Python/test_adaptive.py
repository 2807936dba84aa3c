"""Adaptive grids as point sets (SparseGrid.from_points): evaluation, gradients and
hierarchization against SG++ and Tasmanian on their own refined grids, against the regular
embedding, and bad input."""

# ctest labels: core
import numpy as np
import pytest
from vtkmodules.util import numpy_support
from vtkmodules.vtkFiltersSources import vtkLineSource

import sparsegrid
import sparsegrid.interop
from sgtesting.interop import BOXES, assert_relative, from_unit, sample_points, to_unit, vanishing_front
from sgtesting.sgpp_grids import interpolate, pysgpp, refined, sgpp_evaluate
from sgtesting.tasmanian_grids import refined as tasmanian_refined


def sgpp_points(grid):
    """Levels and indices (N, 3) of an SG++ grid's points, in its storage order."""
    storage = grid.getStorage()
    size = storage.getSize()
    levels = np.array([[storage.getPoint(i).getLevel(d) for d in range(3)] for i in range(size)])
    indices = np.array([[storage.getPoint(i).getIndex(d) for d in range(3)] for i in range(size)])
    return levels, indices


def point_source(center, depth, boundary):
    """A hierarchically closed set refined `depth` levels deep around `center` (unit cube): the
    tensor products of every 1D ancestor chain of the point, within the level sum depth + 2."""
    chains = []
    for x in center:
        chain = [(0, 0), (0, 1)] if boundary else []
        chain += [(level, min(int(x * 2**level) | 1, 2**level - 1)) for level in range(1, depth + 1)]
        chains.append(chain)
    rows = [
        (a, b, c)
        for a in chains[0]
        for b in chains[1]
        for c in chains[2]
        if max(a[0], 1) + max(b[0], 1) + max(c[0], 1) <= depth + 2
    ]
    levels = np.array([[p[0] for p in row] for row in rows])
    indices = np.array([[p[1] for p in row] for row in rows])
    return levels, indices


def near(center, depth, rng, count=3000):
    """Unit points clustered at every scale around `center`, a third on the finest mesh planes."""
    spread = 2.0 ** -rng.integers(0, depth, count)[:, None]
    unit = np.clip(np.asarray(center) + spread * rng.uniform(-1, 1, (count, 3)), 0, 1)
    third = count // 3
    unit[:third, 0] = np.round(unit[:third, 0] * 2**depth) / 2**depth
    return unit


@pytest.mark.parametrize("boundary", [False, True], ids=["linear", "linearBoundary"])
def test_sgpp_adaptive_grids_evaluate_as_sgpp(boundary, rng):
    grid, alpha = refined(boundary, steps=10)
    levels, indices = sgpp_points(grid)
    ours = sparsegrid.SparseGrid.from_points(levels, indices, np.array(alpha.array()), boundary=boundary)
    assert not ours.is_regular and ours.is_closed and ours.level is None
    assert ours.num_points == grid.getSize() and ours.max_level == levels.max() >= 12
    points = sample_points(BOXES[0], ours.max_level, rng)
    assert_relative(ours.evaluate(points), sgpp_evaluate(grid, alpha, points), 1e-12)
    # SG++ has no gradient for linear grids: the regular embedding's dense path is the reference.
    embedding = ours.to_regular()
    assert embedding.is_regular and embedding.num_points > 10 * ours.num_points
    assert_relative(ours.gradient(points), embedding.gradient(points), 1e-12)


@pytest.mark.parametrize("rule", ["localp-zero", "localp-boundary", "localp"])
def test_tasmanian_adaptive_grids_evaluate_and_differentiate_as_tasmanian(rule, rng):
    grid = tasmanian_refined(rule, rounds=11)
    ours = sparsegrid.from_tasmanian(grid)
    assert not ours.is_regular and ours.max_level >= 12
    points = sample_points(BOXES[0], ours.max_level, rng)
    assert_relative(ours.evaluate(points), grid.evaluateBatch(points)[:, 0], 1e-12)
    # Away from the kinks, where both one-sided gradients agree.
    inside = rng.random((500, 3))
    theirs = np.array([grid.differentiate(p) for p in inside]).reshape(-1, 3)
    assert_relative(ours.gradient(inside), theirs, 1e-12)


@pytest.mark.parametrize("boundary", [False, True], ids=["zero", "boundary"])
def test_a_region_refined_20_levels_deep_evaluates_as_sgpp(boundary, rng):
    center = (0.3141, 0.5926, 0.5358)
    levels, indices = point_source(center, 20, boundary)
    surpluses = rng.uniform(-1, 1, len(levels))
    ours = sparsegrid.SparseGrid.from_points(levels, indices, surpluses, bounds=BOXES[1], boundary=boundary)
    assert ours.is_closed and ours.max_levels == [20, 20, 20]
    # The embedding would be a level-20 grid of about 10^9 points; SG++ evaluates the points.
    grid, alpha = sparsegrid.to_sgpp(ours)
    points = from_unit(near(center, 20, rng), BOXES[1])
    assert_relative(ours.evaluate(points), sgpp_evaluate(grid, alpha, points), 1e-12)


@pytest.mark.parametrize("boundary", [False, True], ids=["linear", "linearBoundary"])
def test_nodal_values_hierarchize_as_sgpp(boundary):
    grid, _ = refined(boundary, steps=8)
    alpha = interpolate(grid, BOXES[0], vanishing_front)
    levels, indices = sgpp_points(grid)
    nodes = np.ldexp(indices.astype(float), -levels)
    ours = sparsegrid.SparseGrid.from_points(levels, indices, vanishing_front(nodes), boundary=boundary)
    ours.hierarchize()
    theirs = sparsegrid.from_sgpp(grid, alpha)  # the same points in the same order
    assert_relative(ours.surpluses, theirs.surpluses, 1e-12)
    ours.dehierarchize()
    assert_relative(ours.surpluses, vanishing_front(to_unit(theirs.points(), BOXES[0])), 1e-14)


@pytest.mark.parametrize("boundary", [False, True], ids=["zero", "boundary"])
def test_grids_with_orphans_interpolate_their_nodes(boundary, rng):
    # Points without their hierarchical parents: the interpolant is still the unique sum of the
    # hats given that takes the nodal values (the hat matrix is unit triangular by level sum).
    levels, indices = point_source((0.71, 0.23, 0.4), 10, boundary)
    keep = rng.random(len(levels)) > 0.3
    nodes = np.ldexp(indices[keep].astype(float), -levels[keep])
    values = vanishing_front(nodes) + nodes[:, 0]
    ours = sparsegrid.SparseGrid.from_points(levels[keep], indices[keep], values, boundary=boundary)
    assert not ours.is_closed
    ours.hierarchize()
    assert_relative(ours.evaluate(ours.points()), vanishing_front(ours.points()) + ours.points()[:, 0], 1e-12)
    assert_relative(ours.evaluate(ours.points()), ours.nodal_values(), 1e-14)


def test_points_round_trip_and_a_whole_regular_grid_is_regular(rng):
    regular = sparsegrid.scene("marschner-lobb", 6)
    order = rng.permutation(regular.num_points)
    again = sparsegrid.SparseGrid.from_points(
        regular.levels[order], regular.indices[order], regular.surpluses[order], bounds=regular.bounds, boundary=True
    )
    assert again.is_regular and again.level == 6 and again.is_closed
    assert np.array_equal(again.surpluses, regular.surpluses)
    assert np.array_equal(again.levels, regular.levels) and np.array_equal(again.indices, regular.indices)
    assert np.array_equal(
        np.ldexp(regular.indices.astype(float), -regular.levels), to_unit(regular.points(), regular.bounds)
    )

    subset = rng.random(regular.num_points) < 0.5
    adaptive = sparsegrid.SparseGrid.from_points(
        regular.levels[subset], regular.indices[subset], regular.surpluses[subset], bounds=regular.bounds, boundary=True
    )
    assert not adaptive.is_regular and adaptive.num_points == subset.sum()
    assert adaptive.max_level == 6 and "adaptive" in repr(adaptive)
    copy = sparsegrid.SparseGrid.from_points(
        adaptive.levels, adaptive.indices, adaptive.surpluses, bounds=adaptive.bounds, boundary=True
    )
    assert np.array_equal(copy.surpluses, adaptive.surpluses) and np.array_equal(copy.levels, adaptive.levels)
    points = sample_points(regular.bounds, 6, rng)
    kept = regular.surpluses * subset
    masked = sparsegrid.SparseGrid.from_surpluses(6, kept, bounds=regular.bounds, boundary=True)
    assert_relative(adaptive.evaluate(points), masked.evaluate(points), 1e-13)


@pytest.mark.parametrize(
    ("levels", "indices", "surpluses", "message"),
    [
        (
            [[31, 1, 1]],
            [[1, 1, 1]],
            [1.0],
            r"point 0 \(level 31 1 1, index 1 1 1\): along x level 31 is outside \[1, 30\]",
        ),
        ([[1, 1, 2**40]], [[1, 1, 1]], [1.0], r"point 0: level 1099511627776 along z is outside"),
        ([[1, 2, 1]], [[1, 4, 1]], [1.0], r"along y index 4 is not a hat of level 2"),
        ([[1, 2, 1]], [[1, 5, 1]], [1.0], r"along y index 5 is not a hat of level 2"),
        ([[0, 1, 1]], [[0, 1, 1]], [1.0], r"level 0 is the boundary, which this grid has not"),
        (
            [[2, 1, 1], [2, 1, 1]],
            [[3, 1, 1], [3, 1, 1]],
            [1.0, 2.0],
            r"point 1 \(level 2 1 1, index 3 1 1\) repeats point 0",
        ),
        ([[1, 1, 1]], [[1, 1, 1]], [np.inf], r"the surplus of point 0 \(level 1 1 1, index 1 1 1\) is infinite"),
        ([[1, 1, 1]], [[1, 1, 1]], [1.0, 2.0], r"must have the same N"),
        ([[1.0, 1, 1]], [[1, 1, 1]], [1.0], r"levels must be an \(N, 3\) array of integers"),
        ([[1, 1]], [[1, 1]], [1.0], r"levels must be an \(N, 3\) array of integers"),
        (np.zeros((0, 3), int), np.zeros((0, 3), int), [], r"at least one point"),
    ],
)
def test_bad_points_are_named(levels, indices, surpluses, message):
    with pytest.raises(ValueError, match=message):
        sparsegrid.SparseGrid.from_points(np.array(levels), np.array(indices), np.array(surpluses, float))


def test_files_images_readers_and_probes_keep_the_points(rng, tmp_path):
    grid, alpha = refined(True, steps=8)
    ours = sparsegrid.from_sgpp(grid, alpha)
    ours.save(str(tmp_path / "adaptive.sgrid"))
    assert (tmp_path / "adaptive.sgrid").read_bytes()[8] == 2  # format version 2
    back = sparsegrid.SparseGrid.load(str(tmp_path / "adaptive.sgrid"))
    assert not back.is_regular and np.array_equal(back.levels, ours.levels)
    assert np.array_equal(back.indices, ours.indices) and np.array_equal(back.surpluses, ours.surpluses)

    image = sparsegrid.to_image(ours)
    assert sparsegrid.vtkSparseGridImage.IsAdaptive(image)
    assert sparsegrid.vtkSparseGridImage.GetLevel(image) == ours.max_level
    again = sparsegrid.from_image(image)
    assert np.array_equal(again.indices, ours.indices) and np.shares_memory(again.surpluses, ours.surpluses)

    points = sample_points(BOXES[0], ours.max_level, rng, count=2000)
    theirs = sgpp_evaluate(grid, alpha, points)
    sgpp_files = (tmp_path / "grid.sgpp", tmp_path / "grid.alpha")
    sgpp_files[0].write_text(grid.serialize())
    alpha.toFile(str(sgpp_files[1]))
    for path in (tmp_path / "adaptive.sgrid", sgpp_files[0]):
        reader = sparsegrid.interop.reader_for(path)
        reader.Update()
        read = sparsegrid.from_image(reader.GetOutput())
        assert not read.is_regular and read.num_points == grid.getSize()  # no embedding
        assert_relative(read.evaluate(points), theirs, 1e-12)
    # The writer and the probe on the reader's image.
    writer = sparsegrid.vtkSparseGridWriter()
    writer.SetInputConnection(reader.GetOutputPort())
    writer.SetFileName(str(tmp_path / "written.sgrid"))
    assert writer.Write() == 1
    written = sparsegrid.SparseGrid.load(str(tmp_path / "written.sgrid"))
    assert np.array_equal(written.surpluses, ours.surpluses)
    line = vtkLineSource()
    line.SetPoint1(0.0, 0.2, 0.3)
    line.SetPoint2(1.0, 0.7, 0.6)  # across the refined front at x = 0.37
    line.SetResolution(1999)
    probe = sparsegrid.vtkSparseGridProbe()
    probe.SetInputConnection(line.GetOutputPort())
    probe.SetSourceConnection(reader.GetOutputPort())
    probe.Update()
    out = probe.GetOutput()
    probed = numpy_support.vtk_to_numpy(out.GetPointData().GetArray("value"))
    at = numpy_support.vtk_to_numpy(out.GetPoints().GetData()).astype(float)
    assert np.array_equal(probed, ours.evaluate(at))
    assert_relative(probed, sgpp_evaluate(grid, alpha, at), 1e-12)


def sgpp_keys(grid, alpha):
    """{(levels, indices): surplus} of an SG++ grid."""
    levels, indices = sgpp_points(grid)
    return {tuple(lv) + tuple(ix): a for lv, ix, a in zip(levels, indices, np.array(alpha.array()))}


def our_keys(grid):
    return {tuple(lv) + tuple(ix): a for lv, ix, a in zip(grid.levels, grid.indices, grid.surpluses)}


@pytest.mark.parametrize("boundary", [False, True], ids=["linear", "linearBoundary"])
def test_refinement_adds_what_sgpp_adds_and_calls_f_on_new_nodes_only(boundary):
    grid = pysgpp.Grid.createLinearBoundaryGrid(3) if boundary else pysgpp.Grid.createLinearGrid(3)
    grid.getGenerator().regular(2)
    alpha = interpolate(grid, BOXES[0], vanishing_front)
    ours = sparsegrid.from_sgpp(grid, alpha)
    threshold = 1e-3
    for _ in range(5):
        above = int((np.abs(ours.surpluses) > threshold).sum())
        # SG++ refines its `above` largest refinable points: all those above the threshold.
        grid.getGenerator().refine(pysgpp.SurplusRefinementFunctor(alpha, above, threshold))
        alpha = interpolate(grid, BOXES[0], vanishing_front)
        seen = []

        def f(points):
            seen.append(points.copy())
            return vanishing_front(points)

        before = {tuple(p) for p in ours.points()}
        ours = ours.refine(f, threshold, max_points=10**7)
        assert len(seen) == 1 and not before & {tuple(p) for p in seen[0]}  # new nodes only
        assert len(seen[0]) + len(before) == ours.num_points
        theirs = sgpp_keys(grid, alpha)
        mine = our_keys(ours)
        assert mine.keys() == theirs.keys()
        assert_relative([mine[k] for k in theirs], list(theirs.values()), 1e-12)
    assert ours.is_closed and ours.max_level >= 7


def test_refinement_stays_within_max_points_and_the_threshold():
    start = sparsegrid.SparseGrid.from_function(3, vanishing_front, boundary=True)
    ceiling = start.num_points + 40
    capped = start.refine(vanishing_front, 1e-3, max_points=ceiling)
    assert start.num_points < capped.num_points <= ceiling and capped.is_closed
    untouched = start.refine(vanishing_front, 1e9, max_points=10**6)
    assert untouched.num_points == start.num_points and np.shares_memory(untouched.surpluses, start.surpluses)
    with pytest.raises(ValueError, match="threshold must be >= 0"):
        start.refine(vanishing_front, -1.0, max_points=10**6)
    with pytest.raises(ValueError, match="sparse grid values must be finite"):
        start.refine(lambda p: np.full(len(p), np.nan), 1e-3, max_points=10**6)


def test_the_point_source_scene_needs_an_adaptive_grid(rng):
    grid = sparsegrid.adaptive_scene("point-source", 3, threshold=1e-2, max_points=200000)
    assert not grid.is_regular and grid.is_closed and grid.num_points < 100000  # stopped by the threshold
    embedding_level = int(np.maximum(grid.levels, 1).sum(axis=1).max()) - 2
    # The smallest regular grid that holds it has 10^4 times its points, or more.
    assert sparsegrid.point_count(min(embedding_level, sparsegrid.MAX_LEVEL), True) > 10**4 * grid.num_points
    centre = np.array([0.5, -0.5, 0.0])
    near_centre = centre + 0.003 * rng.uniform(-1, 1, (3000, 3))
    exact = np.exp(-0.5 * ((near_centre - centre) ** 2).sum(axis=1) / 0.001**2)
    regular = sparsegrid.scene("point-source", 10)  # more points, and blind to the source
    assert np.abs(grid.evaluate(near_centre) - exact).max() < 0.05
    assert np.abs(regular.evaluate(near_centre) - exact).max() > 0.5
    assert regular.num_points > grid.num_points
