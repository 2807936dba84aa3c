"""Helpers of the SG++ and Tasmanian interoperability tests (sgtesting.sgpp_grids and
sgtesting.tasmanian_grids make the libraries' own grids)."""

import numpy as np

import sparsegrid
from sgtesting.vtk_errors import VTKErrors

BOXES = (((0.0, 1.0),) * 3, ((-1.5, 2.0), (0.25, 0.75), (3.0, 7.0)))


def vanishing_front(p):
    """A sharp front across x (width 3e-4 of the box) that vanishes on the unit cube's boundary:
    surplus refinement goes deep along x only."""
    return (1.0 + np.tanh((p[:, 0] - 0.37) / 3e-4)) * 64 * p[:, 0] * (1 - p[:, 0]) * p[:, 1] * (1 - p[:, 1]) * p[
        :, 2
    ] * (1 - p[:, 2]) + 0.1


def embedding_level(levels):
    """The regular level that holds points of these (N, 3) levels (level 0 counts as 1)."""
    return max(int(np.maximum(levels, 1).sum(axis=1).max()) - 2, 1)


def to_unit(points, bounds):
    lo, hi = np.array(bounds).T
    return (points - lo) / (hi - lo)


def from_unit(points, bounds):
    lo, hi = np.array(bounds).T
    return lo + points * (hi - lo)


def sample_points(bounds, level, rng, count=10000):
    """`count` points in the box, a third of them on the planes x_d = m 2^-level of the grid's
    finest mesh (where the interpolant's derivative jumps)."""
    unit = rng.random((count, 3))
    third = count // 3
    axis = rng.integers(0, 3, third)
    unit[np.arange(third), axis] = rng.integers(0, 2**level + 1, third) / 2.0**level
    return from_unit(unit, bounds)


def assert_relative(ours, theirs, tolerance):
    scale = max(np.abs(theirs).max(), 1e-300)
    error = np.abs(np.asarray(ours) - np.asarray(theirs)).max() / scale
    assert error <= tolerance, f"relative error {error:.3g} exceeds {tolerance:g}"


def converted_volume(level=5):
    """A small uniform volume (a smooth field on an anisotropic box away from the origin) converted
    by vtkImageDataToSparseGrid: the VTK algorithm whose output the writers export."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData

    volume = vtkImageData()
    volume.SetDimensions(9, 7, 5)
    volume.SetOrigin(-2.0, 1.0, 0.5)
    volume.SetSpacing(0.25, 0.5, 0.125)
    x = np.array([volume.GetPoint(k) for k in range(volume.GetNumberOfPoints())])
    volume.GetPointData().SetScalars(numpy_support.numpy_to_vtk(np.sin(x[:, 0]) + x[:, 1] * x[:, 2], deep=True))
    convert = sparsegrid.vtkImageDataToSparseGrid()
    convert.SetInputData(volume)
    convert.SetLevel(level)
    convert.Update()
    return convert


def assert_vtk_reader_fails_as(reader, path, message):
    """`reader` (a VTK reader class) on `path` reports `message` and fails its update, never
    crashes, and leaves no sparse grid behind."""
    algorithm = reader()
    algorithm.SetFileName(str(path))
    errors = VTKErrors(algorithm)
    assert algorithm.GetExecutive().Update() == 0
    assert message in errors.text()
    assert not sparsegrid.vtkSparseGridImage.IsSparseGridImage(algorithm.GetOutput())


def camera_matrix(bounds, width, height):
    """A perspective view-projection matrix looking at the box from an oblique direction."""
    from vtkmodules.vtkRenderingCore import vtkCamera

    lo, hi = np.array(bounds).T
    center, size = (lo + hi) / 2, float(np.linalg.norm(hi - lo))
    camera = vtkCamera()
    camera.SetFocalPoint(*center)
    camera.SetPosition(*(center + size * np.array([1.1, 0.7, 1.3])))
    camera.SetViewUp(0, 0, 1)
    camera.SetClippingRange(0.1 * size, 5 * size)
    matrix = camera.GetCompositeProjectionTransformMatrix(width / height, -1, 1)
    return np.array([[matrix.GetElement(i, j) for j in range(4)] for i in range(4)])


def render(grid, width=96, height=72):
    """The grid's emission-absorption image (RGBA8) over a fixed transfer function."""
    values = grid.nodal_values()
    table = np.array([[0.1, 0.2, 0.9, 0.0], [0.9, 0.8, 0.2, 0.6], [1.0, 0.3, 0.1, 0.9]])
    box = min(hi - lo for lo, hi in grid.bounds)
    image = sparsegrid.render(
        grid,
        camera_matrix(grid.bounds, width, height),
        width,
        height,
        tf_range=(float(values.min()), float(values.max())),
        tf_table=table,
        unit_distance=box / 8,
        step=box / 300,
    )[0]
    return image


def assert_renders_as_its_embedding(grid):
    """The grid renders as the regular grid built from its own nodal values: the embedding's zero
    surpluses are an ordinary grid to every renderer path."""
    rebuilt = sparsegrid.SparseGrid.from_nodal_values(
        grid.level, grid.nodal_values(), bounds=grid.bounds, boundary=grid.boundary
    )
    ours, reference = render(grid), render(rebuilt)
    assert reference[..., 3].astype(bool).mean() > 0.2  # the volume fills a good part of the view
    differ = np.abs(ours.astype(int) - reference.astype(int)).max(axis=-1)
    assert differ.max() <= 1 and (differ > 0).mean() < 0.001, (
        f"{int((differ > 0).sum())} pixels differ, by up to {differ.max()}"
    )
