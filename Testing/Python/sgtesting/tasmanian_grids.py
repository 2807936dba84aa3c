"""Grids that Tasmanian itself makes and refines: the reference of the Tasmanian tests.
`Tasmanian` is imported from here, which says how to install it when it is missing."""

import numpy as np

from sgtesting.interop import BOXES, to_unit, vanishing_front

try:
    import Tasmanian
except ImportError as error:  # a missing reference must fail, not skip: ./sgvis setup installs it
    raise ImportError(
        "Tasmanian 8.3 is needed for this test; run ./sgvis setup (it installs it into build/venv)"
    ) from error

CANONICAL = ((-1.0, 1.0),) * 3


def make(rule, depth, bounds, f, order=1, outputs=1):
    """A Tasmanian grid of f (f of unit-cube coordinates); `bounds` CANONICAL: no domain transform."""
    grid = Tasmanian.makeLocalPolynomialGrid(3, outputs, depth, order, rule)
    if bounds != CANONICAL:
        grid.setDomainTransform(np.array(bounds))
    values = f(to_unit(grid.getNeededPoints(), bounds))
    grid.loadNeededPoints(np.repeat(values[:, None], outputs, axis=1))
    return grid


def tasmanian_grid(level, f):
    """Tasmanian's local polynomial grid of our level `level` without boundary (localp-zero, depth
    level - 1) on the unit cube, loaded with f."""
    grid = Tasmanian.makeLocalPolynomialGrid(3, 1, level - 1, 1, "localp-zero")
    grid.setDomainTransform(np.array([[0.0, 1.0]] * 3))
    grid.loadNeededPoints(f(grid.getNeededPoints()).reshape(-1, 1))
    return grid


def refined(rule, rounds):
    """A grid Tasmanian refines itself around a sharp front (classic surplus refinement)."""
    grid = make(rule, 3, BOXES[0], vanishing_front)
    for _ in range(rounds):
        grid.setSurplusRefinement(1e-2, 0, "classic")
        if grid.getNumNeeded() == 0:
            break
        grid.loadNeededPoints(vanishing_front(grid.getNeededPoints()).reshape(-1, 1))
    return grid
