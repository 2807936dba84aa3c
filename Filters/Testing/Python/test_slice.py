"""vtkSparseGridSlice: a plane through a sparse grid image, evaluated straight from the grid."""

# ctest labels: filters
import itertools
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData

import sparsegrid
from sgtesting.vtk_errors import VTKErrors

CUBE = ((-1.0, 1.0),) * 3


def make_slice(image, origin, normal, resolution=64, threads=0):
    s = sparsegrid.vtkSparseGridSlice()
    s.SetInputData(image)
    s.SetOrigin(*origin)
    s.SetNormal(*normal)
    s.SetResolution(resolution)
    s.SetNumberOfThreads(threads)
    return s


def arrays(output, name):
    points = numpy_support.vtk_to_numpy(output.GetPoints().GetData()).astype(np.float64)
    values = numpy_support.vtk_to_numpy(output.GetPointData().GetArray(name))
    return points, values


def cells(output):
    polys = output.GetPolys()
    offsets = numpy_support.vtk_to_numpy(polys.GetOffsetsArray())
    connectivity = numpy_support.vtk_to_numpy(polys.GetConnectivityArray())
    return [connectivity[offsets[c] : offsets[c + 1]] for c in range(len(offsets) - 1)]


def polygon_area(points, normal):
    """Area of a planar polygon (ordered points) projected on the unit normal."""
    total = np.zeros(3)
    for a, b in zip(points, np.roll(points, -1, axis=0)):
        total += np.cross(a, b)
    return abs(total @ normal) / 2


def reference_corners(bounds, origin, normal):
    """The plane's crossings of the box's 12 edges, written for the test: brute force over the
    edges with numpy, deduplicated."""
    n = np.asarray(normal, float)
    w = n @ np.asarray(origin, float)
    corners = np.array(list(itertools.product(*bounds)))
    found = []
    for a, b in itertools.combinations(corners, 2):
        if np.count_nonzero(a != b) != 1:
            continue
        da, db = n @ a - w, n @ b - w
        if da == 0:
            found.append(a)
        if da * db < 0:
            found.append(a + (b - a) * da / (da - db))
    unique = []
    for p in found:
        if not any(np.abs(p - q).max() < 1e-12 for q in unique):
            unique.append(p)
    return np.array(unique)


def test_values_equal_the_grid_evaluated_at_the_slice_points():
    image = sparsegrid.to_image(sparsegrid.scene("galaxy", 7))
    grid = sparsegrid.from_image(image)
    for origin, normal in [
        ((0.1, -0.2, 0.3), (0.0, 0.0, 1.0)),
        ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0)),
        ((0.3, 0.1, -0.4), (0.2, -1.0, 0.7)),
        ((-0.9, 0.9, 0.0), (-1.0, 0.0, 0.0)),
    ]:
        s = make_slice(image, origin, normal, resolution=80)
        s.Update()
        points, values = arrays(s.GetOutput(), "galaxy")
        assert len(points) >= 80 * 2
        n = np.asarray(normal) / np.linalg.norm(normal)
        np.testing.assert_allclose((points - origin) @ n, 0.0, atol=1e-12)  # on the plane
        assert np.all(np.abs(points) <= 1.0)  # in the closed box
        np.testing.assert_allclose(values, grid.evaluate(points), rtol=0, atol=1e-12)
        assert s.GetOutput().GetPointData().GetScalars().GetName() == "galaxy"
        assert np.ptp(values) > 0


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_axis_aligned_slice_at_a_node_plane_equals_the_nodal_values(axis, rng):
    """A level-5 grid with random nodal values; a slice at a node plane with 2^5 + 1 points per
    side is the full grid's lattice on that plane, so it holds every node of the plane exactly, and
    there the interpolant equals the nodal value."""
    level = 5
    points = sparsegrid.SparseGrid(level, CUBE, True).points()
    nodal = rng.standard_normal(len(points))
    grid = sparsegrid.SparseGrid.from_nodal_values(level, nodal, CUBE, True, "f")
    image = sparsegrid.to_image(grid)
    plane = -1.0 + 2.0 * 12 / 2**level
    origin = [0.3, -0.1, 0.2]
    origin[axis] = plane
    normal = [0.0, 0.0, 0.0]
    normal[axis] = 1.0
    s = make_slice(image, origin, normal, resolution=2**level + 1)
    s.Update()
    out = s.GetOutput()
    got, values = arrays(out, "f")
    assert out.GetNumberOfPoints() == 33 * 33 and out.GetNumberOfCells() == 32 * 32
    assert all(len(c) == 4 for c in cells(out))
    assert np.all(got[:, axis] == plane)
    lattice = -1.0 + 2.0 * np.arange(33) / 32
    others = [k for k in range(3) if k != axis]
    assert set(np.unique(got[:, others[0]])) == set(lattice)
    assert set(np.unique(got[:, others[1]])) == set(lattice)
    at = {tuple(p): v for p, v in zip(got, values)}
    on_plane = points[:, axis] == plane
    assert on_plane.sum() > 40
    for p, v in zip(points[on_plane], nodal[on_plane]):
        assert abs(at[tuple(p)] - v) <= 1e-12


@pytest.mark.parametrize(
    "bounds, origin, normal, corners",
    [
        (CUBE, (0, 0, 0), (1, 1, 1), 6),  # the regular hexagon
        (CUBE, (1, 1, 0), (1, 1, 1), 3),  # x + y + z = 2: a triangle
        (((0, 2), (0, 1), (-1, 3)), (0.7, 0.2, 0.5), (1.0, 2.0, 0.5), None),
        (((0, 2), (0, 1), (-1, 3)), (1.0, 0.5, 1.0), (0.0, 1.0, 3.0), 4),
        (CUBE, (0.2, 0, 0), (1, 0.3, 0), 4),
    ],
)
def test_oblique_plane_is_the_plane_clipped_to_the_box(bounds, origin, normal, corners):
    """The mesh's boundary passes through every crossing of the plane with a box edge, its cells
    cover exactly that polygon (areas add up), all points lie on the plane inside the box, and
    boundary points lie on the box's faces."""
    grid = sparsegrid.SparseGrid.from_function(4, lambda p: p.sum(axis=1), bounds, True, "f")
    image = sparsegrid.to_image(grid)
    s = make_slice(image, origin, normal, resolution=40)
    s.Update()
    out = s.GetOutput()
    points, values = arrays(out, "f")
    expected = reference_corners(bounds, origin, normal)
    if corners is not None:
        assert len(expected) == corners
    for corner in expected:
        assert np.abs(points - corner).max(axis=1).min() < 1e-12, f"corner {corner} is not a point"
    n = np.asarray(normal, float) / np.linalg.norm(normal)
    np.testing.assert_allclose((points - origin) @ n, 0.0, atol=1e-12)
    low, high = np.array(bounds, float).T
    assert np.all(points >= low) and np.all(points <= high)
    # The reference polygon's area (corners ordered by angle about their centroid).
    centre = expected.mean(axis=0)
    u = np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.9 else [0, 1.0, 0])
    v = np.cross(n, u)
    order = np.argsort(np.arctan2((expected - centre) @ v, (expected - centre) @ u))
    area = polygon_area(expected[order], n)
    mesh_area = sum(polygon_area(points[c], n) for c in cells(out))
    assert mesh_area == pytest.approx(area, rel=1e-10)
    # Edges used by one cell only are the mesh's boundary: on the box's surface.
    edges = {}
    for c in cells(out):
        for a, b in zip(c, np.roll(c, -1)):
            key = (min(a, b), max(a, b))
            edges[key] = edges.get(key, 0) + 1
    boundary = np.unique([k for key, count in edges.items() if count == 1 for k in key])
    on_face = np.isclose(points[boundary], low, atol=1e-12) | np.isclose(points[boundary], high, atol=1e-12)
    assert on_face.any(axis=1).all()
    # A linear field is exact on the sparse grid: the values are x + y + z.
    np.testing.assert_allclose(values, points.sum(axis=1), atol=1e-12)


def test_resolution_is_the_point_count_along_the_longer_side():
    bounds = ((0, 4), (0, 1), (0, 2))
    image = sparsegrid.to_image(sparsegrid.SparseGrid(3, bounds, True, "f"))
    s = make_slice(image, (1, 0.5, 1), (0, 1, 0), resolution=101)
    s.Update()
    points, _ = arrays(s.GetOutput(), "f")
    assert len(np.unique(points[:, 0])) == 101  # x: 4 long
    assert len(np.unique(points[:, 2])) == 51  # z: 2 long, square cells
    assert s.GetOutput().GetNumberOfCells() == 100 * 50


def test_a_plane_missing_the_box_gives_an_empty_slice():
    image = sparsegrid.to_image(sparsegrid.scene("orbital", 4))
    s = make_slice(image, (0, 0, 1.5), (0, 0, 1))
    errors = VTKErrors(s)
    s.Update()
    assert not errors.messages
    assert s.GetOutput().GetNumberOfPoints() == 0 and s.GetOutput().GetNumberOfCells() == 0


def test_bad_input_fails_the_request_with_an_error():
    image = sparsegrid.to_image(sparsegrid.scene("orbital", 4))
    plain = vtkImageData()
    plain.SetDimensions(4, 4, 4)
    cases = [
        (plain, (0, 0, 0), (0, 0, 1), 64, "not a sparse grid image"),
        (image, (0, 0, 0), (0, 0, 0), 64, "normal must be finite and non-zero"),
        (image, (0, 0, 0), (0, float("nan"), 1), 64, "normal must be finite and non-zero"),
        (image, (float("inf"), 0, 0), (0, 0, 1), 64, "origin must be finite"),
        (image, (0, 0, 0), (0, 0, 1), 1, "resolution must be within 2..4096"),
        (image, (0, 0, 0), (0, 0, 1), 4097, "resolution must be within 2..4096"),
    ]
    for data, origin, normal, resolution, message in cases:
        s = make_slice(data, origin, normal, resolution)
        errors = VTKErrors(s)
        assert s.GetExecutive().Update() == 0, message
        assert message in errors.text(), errors.text()
        assert s.GetOutput().GetNumberOfPoints() == 0
        # The same filter recovers once the request is good.
        s.SetInputData(image)
        s.SetNormal(0, 0, 1)
        s.SetOrigin(0, 0, 0)
        s.SetResolution(16)
        assert s.GetExecutive().Update() == 1
        assert s.GetOutput().GetNumberOfPoints() == 16 * 16
    assert (s.GetMinimumResolution(), s.GetMaximumResolution()) == (2, 4096)


def test_threads_do_not_change_the_slice():
    image = sparsegrid.to_image(sparsegrid.scene("marschner-lobb", 8))
    results = []
    for threads in (1, 2, 3, 8):
        s = make_slice(image, (0.1, 0.2, -0.1), (0.3, -0.5, 0.8), resolution=200, threads=threads)
        s.Update()
        points, values = arrays(s.GetOutput(), "marschner-lobb")
        results.append((points, values, cells(s.GetOutput())))
    for points, values, c in results[1:]:
        assert np.array_equal(points, results[0][0]) and np.array_equal(values, results[0][1])
        assert len(c) == len(results[0][2]) and all(np.array_equal(a, b) for a, b in zip(c, results[0][2]))


def test_pieces_other_than_the_first_are_empty():
    """Every piece of a producer holds the whole grid; the slice is made on piece 0 only, so the
    union of the pieces is one slice whatever the number of pieces."""
    source = sparsegrid.vtkSparseGridSource()
    source.SetSceneName("galaxy")
    source.SetLevel(5)
    s = sparsegrid.vtkSparseGridSlice()
    s.SetInputConnection(source.GetOutputPort())
    s.SetResolution(32)
    counts = []
    for piece in range(3):
        s.UpdatePiece(piece, 3, 0)
        counts.append(s.GetOutput().GetNumberOfPoints())
    assert counts == [32 * 32, 0, 0]
    s.SetNormal(0, 0, 0)  # the other pieces check the request too
    errors = VTKErrors(s)
    s.UpdatePiece(1, 3, 0)
    assert "normal must be finite" in errors.text()


def test_a_level_20_grid_slices_without_expanding_it(tmp_path):
    """The full grid of level 20 would hold (2^20 + 1)^3 = 1.2e18 points. The slice evaluates its
    few thousand points only: the process grows by far less than the coefficients (1.6 GB, mostly
    never touched) would take, let alone the full grid."""
    script = pathlib.Path(__file__).parent / "scripts" / "slice_level20.py"
    result = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = {line.split()[0]: [float(v) for v in line.split()[1:]] for line in result.stdout.splitlines()}
    assert lines["FULL"][1] > 1e18
    assert 64 * 40 < lines["POINTS"][0] < 64 * 64 * 1.2
    error, scale = lines["ERROR"]
    assert scale > 0.1 and error <= 1e-12
    growth, coefficient_bytes = lines["GROWTH"]
    assert growth < 200e6 < coefficient_bytes, f"the slice grew the process by {growth / 1e6:.0f} MB"
