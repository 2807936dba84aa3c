"""Conversions between sparsegrid.SparseGrid and sparse grid images (vtkImageData)."""

from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData

from ._core import SparseGrid, _require_regular
from .SparseGridFilters import vtkSparseGridImage


def to_image(grid, image=None):
    """The sparse grid image of `grid`, sharing its surpluses (no copy)."""
    _require_regular(grid, "the sparse grid image")
    image = image if image is not None else vtkImageData()
    coefficients = numpy_support.numpy_to_vtk(grid.surpluses, deep=False)
    bounds = [v for pair in grid.bounds for v in pair]
    if not vtkSparseGridImage.Create(image, grid.level, grid.boundary, bounds, grid.name, coefficients):
        raise ValueError("cannot make a sparse grid image of this grid")
    return image


def from_image(image):
    """The SparseGrid that a sparse grid image carries, sharing its coefficients (no copy)."""
    coefficients = vtkSparseGridImage.GetCoefficients(image)
    if coefficients is None:
        raise ValueError(f"a {type(image).__name__} that carries no sparse grid")
    bounds = [0.0] * 6
    vtkSparseGridImage.GetBounds(image, bounds)
    return SparseGrid.from_surpluses(
        vtkSparseGridImage.GetLevel(image),
        numpy_support.vtk_to_numpy(coefficients),
        bounds=((bounds[0], bounds[1]), (bounds[2], bounds[3]), (bounds[4], bounds[5])),
        boundary=vtkSparseGridImage.GetBoundary(image) == 1,
        name=vtkSparseGridImage.GetValueName(image),
    )
