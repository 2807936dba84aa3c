"""Tasmanian grids in and out: files TasmanianSparseGrid.write writes (ASCII and binary) and live
objects, regular and adaptive, compared with Tasmanian's own evaluation."""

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
    sample_points,
)
from sgtesting.tasmanian_grids import CANONICAL, Tasmanian, make, refined

# Tasmanian depth of our level n, per rule; localp-zero has our hats without boundary,
# localp-boundary our hats with boundary, localp the same space in another basis.
DEPTH = {"localp-zero": lambda n: n - 1, "localp-boundary": lambda n: n, "localp": lambda n: n}


def write(grid, path, binary):
    grid.write(str(path), bUseBinaryFormat=binary)
    return path


@pytest.mark.parametrize("rule", DEPTH)
@pytest.mark.parametrize("level", range(1, 11))
def test_regular_grids_read_equal_tasmanian(level, rule, rng, tmp_path):
    bounds = (CANONICAL, BOXES[1])[level % 2]
    grid = make(rule, DEPTH[rule](level), bounds, wavy)
    ours = sparsegrid.read_tasmanian(write(grid, tmp_path / "grid.tsg", binary=level % 3 == 0))
    assert ours.boundary == (rule != "localp-zero")
    assert (ours.num_points == grid.getNumPoints()) == (rule != "localp")  # localp: another basis
    # Tasmanian's boundary levels count the boundary as level 0, ours as 1: its grids hold fewer
    # hats than our regular grid of the same finest level, so they stay point sets.
    assert ours.is_regular == (rule == "localp-zero")
    assert ours.to_regular().level == level
    assert ours.bounds == [list(b) for b in bounds]
    points = sample_points(bounds, level, rng)
    assert_relative(ours.evaluate(points), grid.evaluateBatch(points)[:, 0], 1e-12)


def dyadic_levels(unit_points):
    """The level of each coordinate of points i / 2^l on the unit cube (0 for the faces)."""
    k = np.rint(unit_points * 2.0**30).astype(np.int64)
    lowest = np.where(k == 0, 1 << 30, k & -k)
    return 30 - np.log2(lowest).astype(int)


@pytest.mark.parametrize("rule", DEPTH)
def test_adaptive_grids_read_equal_tasmanian(rule, rng, tmp_path):
    grid = refined(rule, rounds=11)
    assert dyadic_levels(grid.getPoints()).max(axis=0)[0] >= 12  # refined 12 levels deep along x
    ours = sparsegrid.read_tasmanian(write(grid, tmp_path / "grid.tsg", binary=rule == "localp"))
    assert not ours.is_regular
    assert (ours.num_points == grid.getNumPoints()) == (rule != "localp")  # localp: another basis
    assert ours.max_level >= 12
    points = sample_points(BOXES[0], ours.max_level, rng)
    assert_relative(ours.evaluate(points), grid.evaluateBatch(points)[:, 0], 1e-12)
    embedding = ours.to_regular()
    assert embedding.level >= 12
    assert_relative(embedding.evaluate(points), grid.evaluateBatch(points)[:, 0], 1e-12)
    assert_renders_as_its_embedding(embedding)


@pytest.mark.parametrize("binary", [False, True], ids=["ascii", "binary"])
@pytest.mark.parametrize("boundary", [False, True], ids=["zero", "boundary"])
def test_written_grids_round_trip_through_tasmanian(boundary, binary, rng, tmp_path):
    ours = sparsegrid.SparseGrid.from_function(6, wavy, bounds=BOXES[1], boundary=boundary)
    sparsegrid.write_tasmanian(ours, tmp_path / "ours.tsg", binary=binary)
    theirs = Tasmanian.TasmanianSparseGrid()
    theirs.read(str(tmp_path / "ours.tsg"))
    assert theirs.getRule() == ("localp-boundary" if boundary else "localp-zero")
    assert theirs.getNumPoints() == ours.num_points
    points = sample_points(BOXES[1], 6, rng, count=3000)
    assert_relative(theirs.evaluateBatch(points)[:, 0], ours.evaluate(points), 1e-14)
    # Tasmanian's values are the nodal values we wrote, its surpluses ours.
    assert_relative(np.sort(theirs.getLoadedValues()[:, 0]), np.sort(ours.nodal_values()), 1e-14)
    back = sparsegrid.read_tasmanian(write(theirs, tmp_path / "back.tsg", binary=not binary))
    assert back.level == 6 and back.bounds == ours.bounds
    assert_relative(back.surpluses, ours.surpluses, 1e-14)


def test_live_objects_convert_both_ways(rng):
    grid = refined("localp", rounds=5)
    ours = sparsegrid.from_tasmanian(grid)
    assert not ours.is_regular
    points = sample_points(BOXES[0], ours.max_level, rng, count=3000)
    assert_relative(ours.evaluate(points), grid.evaluateBatch(points)[:, 0], 1e-12)
    theirs = sparsegrid.to_tasmanian(ours)
    assert theirs.getNumPoints() == ours.num_points
    assert_relative(theirs.evaluateBatch(points)[:, 0], ours.evaluate(points), 1e-12)
    assert_relative(sparsegrid.from_tasmanian(theirs).surpluses, ours.surpluses, 1e-14)


def test_converted_volumes_export_to_tasmanian(rng, tmp_path):
    convert = converted_volume()
    writer = sparsegrid.vtkTasmanianWriter()
    writer.SetInputConnection(convert.GetOutputPort())
    writer.SetFileName(str(tmp_path / "volume.tsg"))
    writer.BinaryOn()
    writer.Write()
    ours = sparsegrid.from_image(convert.GetOutput())
    theirs = Tasmanian.TasmanianSparseGrid()
    theirs.read(str(tmp_path / "volume.tsg"))
    points = sample_points(ours.bounds, 5, rng, count=2000)
    assert_relative(theirs.evaluateBatch(points)[:, 0], ours.evaluate(points), 1e-14)


def spoil_ascii(old, new):
    def spoil(path):
        text = path.read_text()
        assert old in text
        path.write_text(text.replace(old, new, 1))

    return spoil


def truncate(path):
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])


def spoil_first_surplus(path):
    lines = path.read_text().split("\n")
    surpluses = lines.index("localp-zero") + 2  # after the points
    lines[surpluses] = "1 nan " + lines[surpluses].split(" ", 2)[2]
    path.write_text("\n".join(lines))


BAD = {
    # name: (the grid Tasmanian writes, how it is spoiled, what the error says)
    "truncated ascii": (dict(), truncate, "truncated"),
    "truncated binary": (dict(binary=True), truncate, "truncated"),
    "global grid": (dict(kind="global"), None, "a Tasmanian 'global' grid: only local polynomial grids"),
    "order 2": (dict(order=2), None, "local polynomials of order 2 are not supported"),
    "order 0": (dict(order=0), None, r"order 0 \(piecewise constant\)"),
    "two outputs": (dict(outputs=2), None, "2 outputs: only grids with one output"),
    "semi-localp": (dict(rule="semi-localp", order=2), None, "order 2 are not supported"),
    "dimension": (dict(dimensions=2), None, "2 dimensions: only 3-dimensional"),
    "conformal map": (dict(conformal=True), None, "asin conformal map"),
    "no values": (dict(values=False), None, "no values are loaded"),
    "NaN surplus": (dict(), spoil_first_surplus, r"the surplus of point 0 \(0, 0, 0\) is NaN"),
    "point count": (dict(), spoil_ascii("1 3 7 ", "1 3 8 "), "truncated|must be an integer"),
    "duplicate": (
        dict(),
        spoil_ascii("1 3 7 0 0 0 0 0 1", "1 3 7 0 0 1 0 0 1"),
        "points 0 and 1 repeat or are not in Tasmanian's sorted order",
    ),
    "index range": (dict(), spoil_ascii("1 3 7 0 0 0", "1 3 7 0 0 -1"), "outside"),
}


def tasmanian_file(
    path, kind="local", rule="localp-zero", order=1, outputs=1, dimensions=3, conformal=False, values=True, binary=False
):
    if kind == "global":
        grid = Tasmanian.makeGlobalGrid(3, 1, 2, "level", "clenshaw-curtis")
    else:
        grid = Tasmanian.makeLocalPolynomialGrid(dimensions, outputs, 1, order, rule)
    if conformal:
        grid.setConformalTransformASIN(np.array([2, 2, 2]))
    if values:
        grid.loadNeededPoints(np.ones((grid.getNumNeeded(), outputs)))
    return write(grid, path, binary)


@pytest.mark.parametrize("name", BAD)
def test_bad_files_raise_errors_naming_the_problem(name, tmp_path):
    made, spoil, message = BAD[name]
    path = tasmanian_file(tmp_path / "grid.tsg", **made)
    if spoil:
        spoil(path)
    with pytest.raises(sparsegrid.FormatError, match=f"'{path}'") as raised:
        sparsegrid.read_tasmanian(path)
    raised.match(message)
    # The same message in VTK, with a failed update.
    assert_vtk_reader_fails_as(sparsegrid.vtkTasmanianReader, path, raised.value.args[0])


def test_missing_file_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="Tasmanian grid file not found"):
        sparsegrid.read_tasmanian(tmp_path / "none.tsg")


def test_an_embedding_that_does_not_fit_is_refused_but_the_points_load(tmp_path, monkeypatch):
    grid = refined("localp-zero", rounds=11)
    path = write(grid, tmp_path / "deep.tsg", binary=True)
    ours = sparsegrid.read_tasmanian(path)  # the points themselves: no embedding
    level = ours.to_regular().level
    count = sparsegrid.point_count(level)
    monkeypatch.setenv("SPARSEGRID_MEMORY_LIMIT", str(4 * count))  # half of what the coefficients need
    message = (
        rf"the regular grid that holds its {grid.getNumPoints()} points \(level {level}, {count} "
        rf"coefficients\) needs [\d.]+ MB \({8 * count} bytes\) but only"
    )
    with pytest.raises(MemoryError, match=message):
        ours.to_regular()
    # The VTK reader needs no embedding: the points themselves fit.
    reader = sparsegrid.vtkTasmanianReader()
    reader.SetFileName(str(path))
    reader.Update()
    assert sparsegrid.vtkSparseGridImage.IsAdaptive(reader.GetOutput())
    assert sparsegrid.vtkSparseGridImage.GetNumberOfCoefficients(reader.GetOutput()) == ours.num_points
