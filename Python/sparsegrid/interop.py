"""SG++ and Tasmanian grids in and out: their files, and live ``pysgpp`` / ``Tasmanian`` objects.

Reading and writing files needs neither library; the in-memory conversions import the library
only when they are called. A regular grid from either library becomes a regular SparseGrid; a
spatially adaptive one becomes an adaptive SparseGrid of exactly its points (``is_regular`` is
False), in memory proportional to them. The VTK readers, whose sparse grid images hold regular
grids, embed an adaptive grid into the smallest regular grid that holds all its points (zero
surpluses elsewhere: the same interpolant), and fail before allocating when that does not fit.
Unsupported grids (other SG++ types or Tasmanian rules, orders, several outputs,
stretching, conformal maps) and malformed files raise ``sparsegrid.FormatError`` (a ValueError)
naming the problem.
"""

import errno
import os
import tempfile

import numpy as np

from . import _core
from .SparseGridIO import vtkSGppReader, vtkSparseGridReader, vtkTasmanianReader


def read_sgpp(grid_path, surplus_path=None, name="value"):
    """An SG++ grid file (``Grid.serialize()``) and its surpluses (``DataVector.toFile``, or one
    number per line); without `surplus_path`, the grid file's name with the extension ``.alpha``."""
    surplus_path = _surplus_path(grid_path, surplus_path)
    _require_file(grid_path, "SG++ grid file")
    _require_file(surplus_path, "SG++ surplus file")
    return _core.read_sgpp(os.fspath(grid_path), surplus_path, name)


def write_sgpp(grid, grid_path, surplus_path=None):
    """Writes `grid` as SG++ writes a ``linear`` (or ``linearBoundary``) grid and its surpluses;
    ``pysgpp.Grid.unserialize`` and ``pysgpp.DataVector.fromFile`` read them back exactly."""
    _core.write_sgpp(grid, os.fspath(grid_path), _surplus_path(grid_path, surplus_path))


def read_tasmanian(path, name="value"):
    """A file of ``TasmanianSparseGrid.write`` (ASCII or binary): a 3D local polynomial grid of
    order 1, one output, rule localp, localp-zero or localp-boundary."""
    _require_file(path, "Tasmanian grid file")
    return _core.read_tasmanian(os.fspath(path), name)


def write_tasmanian(grid, path, binary=False):
    """Writes `grid` as a Tasmanian local polynomial grid file (rule localp-boundary for grids
    with boundary, which needs Tasmanian 8.3, else localp-zero); ``TasmanianSparseGrid.read``
    reads it."""
    _core.write_tasmanian(grid, os.fspath(path), binary)


def from_sgpp(grid, alpha, name="value"):
    """The sparse grid of a live ``pysgpp.Grid`` and its surplus ``DataVector`` (or array)."""
    surpluses = np.asarray(alpha.array() if hasattr(alpha, "array") else alpha, dtype=float)
    return _core.from_sgpp_text(grid.serialize(), surpluses, name)


def to_sgpp(grid):
    """``(pysgpp.Grid, pysgpp.DataVector)`` holding `grid`'s points and surpluses."""
    import pysgpp

    return (
        pysgpp.Grid.unserialize(_core.sgpp_grid_text(grid)),
        pysgpp.DataVector(np.ascontiguousarray(grid.surpluses)),
    )


def from_tasmanian(tasmanian_grid, name="value"):
    """The sparse grid of a live ``Tasmanian.TasmanianSparseGrid``."""
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "grid.tsg")
        tasmanian_grid.write(path, bUseBinaryFormat=True)
        return read_tasmanian(path, name)


def to_tasmanian(grid):
    """A ``Tasmanian.TasmanianSparseGrid`` with `grid`'s interpolant."""
    import Tasmanian

    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "grid.tsg")
        write_tasmanian(grid, path, binary=True)
        result = Tasmanian.TasmanianSparseGrid()
        result.read(path)
        return result


def reader_for(path, surplus_path=None):
    """A VTK reader for a .sgrid, SG++ or Tasmanian file, chosen by the file's first bytes."""
    path = os.fspath(path)
    _require_file(path, "grid file")
    if vtkSparseGridReader.CanReadFile(path):
        reader = vtkSparseGridReader()
    elif vtkTasmanianReader.CanReadFile(path):
        reader = vtkTasmanianReader()
    elif vtkSGppReader.CanReadFile(path):
        reader = vtkSGppReader()
        reader.SetSurplusFileName(_surplus_path(path, surplus_path))
    else:
        raise _core.FormatError(f"'{path}' is neither a .sgrid, an SG++ nor a Tasmanian grid file")
    reader.SetFileName(path)
    return reader


def _require_file(path, what):
    if not os.path.isfile(path):
        raise FileNotFoundError(errno.ENOENT, f"{what} not found", os.fspath(path))


def _surplus_path(grid_path, surplus_path):
    return os.fspath(surplus_path) if surplus_path else _core.sgpp_surplus_path(os.fspath(grid_path))
