"""SG++ grids in and out: files SG++ writes (Grid.serialize, DataVector.toFile) and live objects,
regular and adaptive, compared with SG++'s own evaluation."""

# ctest labels: core io
import numpy as np
import pytest

import sparsegrid
from sgtesting.fields import wavy
from sgtesting.interop import (
    BOXES,
    assert_relative,
    assert_renders_as_its_embedding,
    assert_vtk_reader_fails_as,
    converted_volume,
    embedding_level,
    sample_points,
)
from sgtesting.sgpp_grids import interpolate, new_grid, pysgpp, refined, sgpp_evaluate


def write(grid, alpha, folder, name="grid"):
    """The files as SG++ writes them."""
    grid_path, surplus_path = folder / f"{name}.sgpp", folder / f"{name}.alpha"
    grid_path.write_text(grid.serialize())
    alpha.toFile(str(surplus_path))
    return grid_path, surplus_path


@pytest.mark.parametrize("boundary", [False, True], ids=["linear", "linearBoundary"])
@pytest.mark.parametrize("level", range(1, 11))
def test_regular_grids_read_equal_sgpp(level, boundary, rng, tmp_path):
    bounds = BOXES[level % 2]
    grid = new_grid(boundary, bounds)
    grid.getGenerator().regular(level)
    alpha = interpolate(grid, bounds, wavy)
    ours = sparsegrid.read_sgpp(*write(grid, alpha, tmp_path))
    assert (ours.level, ours.boundary, ours.bounds) == (level, boundary, [list(b) for b in bounds])
    assert ours.num_points == grid.getSize()  # a regular grid is its own embedding
    points = sample_points(bounds, level, rng)
    assert_relative(ours.evaluate(points), sgpp_evaluate(grid, alpha, points), 1e-12)


@pytest.mark.parametrize("boundary", [False, True], ids=["linear", "linearBoundary"])
def test_adaptive_grids_read_equal_sgpp(boundary, rng, tmp_path):
    grid, alpha = refined(boundary, steps=10)
    storage = grid.getStorage()
    levels = np.array([[storage.getPoint(i).getLevel(d) for d in range(3)] for i in range(storage.getSize())])
    assert levels.max(axis=0)[0] >= 12 and levels.max(axis=0)[1:].max() <= 4  # deep along x only
    ours = sparsegrid.read_sgpp(*write(grid, alpha, tmp_path))
    assert not ours.is_regular and ours.num_points == grid.getSize()  # the points, not an embedding
    assert ours.max_levels == list(levels.max(axis=0))
    points = sample_points(BOXES[0], ours.max_level, rng)
    assert_relative(ours.evaluate(points), sgpp_evaluate(grid, alpha, points), 1e-12)
    embedding = ours.to_regular()
    assert embedding.level == embedding_level(levels)
    assert_relative(embedding.evaluate(points), sgpp_evaluate(grid, alpha, points), 1e-12)
    assert_renders_as_its_embedding(embedding)


@pytest.mark.parametrize("boundary", [False, True], ids=["linear", "linearBoundary"])
def test_written_grids_round_trip_through_sgpp(boundary, rng, tmp_path):
    ours = sparsegrid.SparseGrid.from_function(6, wavy, bounds=BOXES[1], boundary=boundary)
    sparsegrid.write_sgpp(ours, tmp_path / "ours.sgpp")  # surpluses beside it, in ours.alpha
    grid = pysgpp.Grid.unserialize((tmp_path / "ours.sgpp").read_text())
    alpha = pysgpp.DataVector.fromFile(str(tmp_path / "ours.alpha"))
    points = sample_points(BOXES[1], 6, rng, count=3000)
    assert_relative(sgpp_evaluate(grid, alpha, points), ours.evaluate(points), 1e-14)
    back = sparsegrid.read_sgpp(*write(grid, alpha, tmp_path, "back"))
    assert back.level == 6 and back.bounds == ours.bounds
    assert_relative(back.surpluses, ours.surpluses, 1e-14)


def test_live_objects_convert_both_ways(rng):
    grid, alpha = refined(True, steps=5)
    ours = sparsegrid.from_sgpp(grid, alpha)
    assert not ours.is_regular
    points = sample_points(BOXES[0], ours.max_level, rng, count=3000)
    assert_relative(ours.evaluate(points), sgpp_evaluate(grid, alpha, points), 1e-12)
    theirs, surpluses = sparsegrid.to_sgpp(ours)
    assert theirs.getType() == pysgpp.GridType_LinearBoundary and theirs.getSize() == ours.num_points
    assert_relative(sgpp_evaluate(theirs, surpluses, points), ours.evaluate(points), 1e-12)
    assert_relative(sparsegrid.from_sgpp(theirs, surpluses).surpluses, ours.surpluses, 1e-14)


def test_converted_volumes_export_to_sgpp(rng, tmp_path):
    convert = converted_volume()
    ours = sparsegrid.from_image(convert.GetOutput())
    sparsegrid.write_sgpp(ours, tmp_path / "volume.sgpp")
    grid = pysgpp.Grid.unserialize((tmp_path / "volume.sgpp").read_text())
    alpha = pysgpp.DataVector.fromFile(str(tmp_path / "volume.alpha"))
    points = sample_points(ours.bounds, 5, rng, count=2000)
    assert_relative(sgpp_evaluate(grid, alpha, points), ours.evaluate(points), 1e-14)


def good_files(tmp_path):
    grid = new_grid(False, BOXES[1])
    grid.getGenerator().regular(2)
    return write(grid, interpolate(grid, BOXES[1], wavy), tmp_path)


BAD = {
    # name: (how the grid text / surplus text is spoiled, what the error says)
    "truncated": (lambda g, s: (g[: len(g) // 2], s), "truncated"),
    "wrong count": (
        lambda g, s: (g.replace("9 3 7", "9 3 9", 1), s),
        r"truncated: the file ended before the dimension \(point 7\)",
    ),
    "type": (lambda g, s: (g.replace("linear", "modlinear", 1), s), r"SG\+\+ grid type 'modlinear' is not supported"),
    "dimension": (lambda g, s: (g.replace("9 3 7", "9 2 7", 1), s), "dimension 2: only 3-dimensional"),
    "stretched": (lambda g, s: (g.replace("9 3 7\n0", "9 3 7\n2", 1), s), "discrete stretching"),
    "index range": (
        lambda g, s: (g.replace("\n1 1 1 1 2 1", "\n1 1 1 1 2 5", 1), s),
        r"point 5 \(level 1 1 2, index 1 1 5\): along z index 5 is not a hat of level 2",
    ),
    "duplicate": (
        lambda g, s: (g.replace("\n1 1 1 1 2 1", "\n1 1 1 1 1 1", 1), s),
        r"point 5 \(level 1 1 1, index 1 1 1\) repeats point 0",
    ),
    "NaN surplus": (lambda g, s: (g, s.replace(s[1 : s.index(",")], "nan", 1)), "the surplus of point 0 .* is NaN"),
    "inf surplus": (lambda g, s: (g, s.replace(s[1 : s.index(",")], "-inf", 1)), "is infinite"),
    "surplus count": (lambda g, s: (g, s[: s.rindex(",")] + "]"), "7 points but there are 6 surpluses"),
    "surplus text": (lambda g, s: (g, s.replace(",", ", x,", 1)), r"a surplus must be a number, got 'x' \(surplus 1\)"),
}


@pytest.mark.parametrize("name", BAD)
def test_bad_files_raise_errors_naming_the_problem(name, tmp_path):
    grid_path, surplus_path = good_files(tmp_path)
    spoil, message = BAD[name]
    grid_text, surplus_text = spoil(grid_path.read_text(), surplus_path.read_text())
    grid_path.write_text(grid_text)
    surplus_path.write_text(surplus_text)
    with pytest.raises(sparsegrid.FormatError, match=f"'{grid_path}'|'{surplus_path}'") as raised:
        sparsegrid.read_sgpp(grid_path)
    raised.match(message)
    # The same message in VTK, with a failed update.
    assert_vtk_reader_fails_as(sparsegrid.vtkSGppReader, grid_path, raised.value.args[0])


def test_missing_surplus_file_is_named(tmp_path):
    grid_path, surplus_path = good_files(tmp_path)
    surplus_path.unlink()
    with pytest.raises(FileNotFoundError, match=f"SG\\+\\+ surplus file not found: '{surplus_path}'"):
        sparsegrid.read_sgpp(grid_path)
    assert_vtk_reader_fails_as(sparsegrid.vtkSGppReader, grid_path, f"cannot open '{surplus_path}'")
