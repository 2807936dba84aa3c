"""Grids that SG++ itself makes, interpolates, refines and evaluates: the reference of the SG++
tests. `pysgpp` is imported from here, which says how to install it when it is missing."""

import numpy as np

from sgtesting.interop import BOXES, from_unit, to_unit, vanishing_front

try:
    import pysgpp
except ImportError as error:  # a missing reference must fail, not skip: ./sgvis setup installs it
    raise ImportError(
        "SG++ 3.3.1 (pysgpp) is needed for this test; run ./sgvis setup (it installs it into build/venv)"
    ) from error


def new_grid(boundary, bounds):
    grid = pysgpp.Grid.createLinearBoundaryGrid(3) if boundary else pysgpp.Grid.createLinearGrid(3)
    box = grid.getBoundingBox()
    for d, (lo, hi) in enumerate(bounds):
        box.setBoundary(d, pysgpp.BoundingBox1D(lo, hi))
    return grid


def nodes(grid, bounds):
    storage = grid.getStorage()
    unit = np.array(
        [[storage.getPoint(i).getStandardCoordinate(d) for d in range(3)] for i in range(storage.getSize())]
    )
    return from_unit(unit, bounds)


def interpolate(grid, bounds, f):
    """SG++'s surpluses of the interpolant of f (f of unit-cube coordinates) at the grid's nodes."""
    alpha = pysgpp.DataVector(f(to_unit(nodes(grid, bounds), bounds)))
    pysgpp.createOperationHierarchisation(grid).doHierarchisation(alpha)
    return alpha


def sgpp_interpolant(level, f):
    """SG++'s regular(level) linear grid without boundary on the unit cube (our level `level`) and
    its surpluses of f."""
    grid = pysgpp.Grid.createLinearGrid(3)
    grid.getGenerator().regular(level)
    return grid, interpolate(grid, BOXES[0], f)


def sgpp_evaluate(grid, alpha, points):
    # Point by point: SG++'s batched evaluation fails on grids of level < 3.
    evaluation = pysgpp.createOperationEval(grid)
    return np.array([evaluation.eval(alpha, pysgpp.DataVector(p)) for p in points])


def refined(boundary, steps):
    """A grid SG++ refines itself around a sharp front: `steps` rounds of surplus refinement."""
    grid = new_grid(boundary, BOXES[0])
    grid.getGenerator().regular(2)
    alpha = interpolate(grid, BOXES[0], vanishing_front)
    for _ in range(steps):
        grid.getGenerator().refine(pysgpp.SurplusRefinementFunctor(alpha, 6))
        alpha = interpolate(grid, BOXES[0], vanishing_front)
    return grid, alpha
