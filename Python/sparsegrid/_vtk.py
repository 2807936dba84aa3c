"""Conversions between sparsegrid.SparseGrid and sparse grid images (vtkImageData)."""

from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkTypeInt64Array, vtkTypeUInt32Array
from vtkmodules.vtkCommonDataModel import vtkImageData

from ._core import SparseGrid
from .SparseGridFilters import vtkSparseGridImage


def _vtk_array(array_type, values):
    """A new VTK array of `array_type` holding a copy of the rows of `values`."""
    result = array_type()
    result.SetNumberOfComponents(values.shape[1])
    result.SetNumberOfTuples(values.shape[0])
    if values.size:
        numpy_support.vtk_to_numpy(result).reshape(values.shape)[:] = values
    return result


def to_image(grid, image=None):
    """The sparse grid image of `grid`, regular or adaptive, sharing its surpluses (no copy)."""
    image = image if image is not None else vtkImageData()
    coefficients = numpy_support.numpy_to_vtk(grid.surpluses, deep=False)
    bounds = [v for pair in grid.bounds for v in pair]
    if grid.is_regular:
        made = vtkSparseGridImage.Create(image, grid.level, grid.boundary, bounds, grid.name, coefficients)
    else:
        subspaces = _vtk_array(vtkTypeInt64Array, grid._records())
        hats = _vtk_array(vtkTypeUInt32Array, grid._hats())
        made = vtkSparseGridImage.CreateAdaptive(image, subspaces, hats, grid.boundary, bounds, grid.name, coefficients)
    if not made:
        raise ValueError("cannot make a sparse grid image of this grid")
    return image


def from_image(image):
    """The SparseGrid that a sparse grid image carries, sharing its coefficients (no copy)."""
    coefficients = vtkSparseGridImage.GetCoefficients(image)
    if coefficients is None:
        raise ValueError(f"a {type(image).__name__} that carries no sparse grid")
    bounds = [0.0] * 6
    vtkSparseGridImage.GetBounds(image, bounds)
    pairs = ((bounds[0], bounds[1]), (bounds[2], bounds[3]), (bounds[4], bounds[5]))
    boundary = vtkSparseGridImage.GetBoundary(image) == 1
    name = vtkSparseGridImage.GetValueName(image)
    surpluses = numpy_support.vtk_to_numpy(coefficients)
    if vtkSparseGridImage.IsAdaptive(image):
        records = numpy_support.vtk_to_numpy(vtkSparseGridImage.GetSubspaces(image)).reshape(-1, 4)
        hats = numpy_support.vtk_to_numpy(vtkSparseGridImage.GetHats(image)).reshape(-1, 3)
        return SparseGrid._from_records(records, hats, surpluses, pairs, boundary, name)
    level = vtkSparseGridImage.GetLevel(image)
    return SparseGrid.from_surpluses(level, surpluses, bounds=pairs, boundary=boundary, name=name)
