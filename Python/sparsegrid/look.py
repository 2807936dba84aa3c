"""The default look of a sparse grid volume, chosen from its data (VTK-free: plain lists of control
points). The rules and the colour maps live in the C++ core (sgLook.h), which the ParaView
representation uses too, so that every entry point shows a grid the same way.

The value range and the opacity's start come from the grid's nodal values, never from an expanded
grid: values up to the median are taken as the background (transparent), and opacity then rises
linearly to MAX_OPACITY at the maximum. A field that is small almost everywhere (the galaxy) so
shows its faint outskirts as well as its cores; one that fills the box (Marschner-Lobb) shows its
upper half.
"""

import numpy as np

from . import _core

# Colour maps as (position in [0, 1], (r, g, b)) control points.
COLORMAPS = _core.look_colormaps()
MAX_OPACITY = _core.LOOK_MAX_OPACITY


def value_levels(values):
    """(lo, hi, start) of an array of nodal values: the range, and the median where opacity starts."""
    return _core.look_levels_of_values(np.asarray(values, dtype=float).ravel())


def grid_levels(grid):
    """value_levels of a sparsegrid.SparseGrid's nodal values."""
    return _core.look_levels_of_grid(grid)


def color_points(start, hi, colormap):
    """[(value, r, g, b)]: `colormap` spread over [start, hi]."""
    return [tuple(point) for point in _core.look_color_points(start, hi, colormap)]


def opacity_points(lo, hi, start):
    """[(value, opacity)]: transparent up to `start`, then linear to MAX_OPACITY at `hi`."""
    return [tuple(point) for point in _core.look_opacity_points(lo, hi, start)]


def color_at(value, points):
    """The colour of `value` under `points` (piecewise linear, clamped at the ends)."""
    return tuple(_core.look_color_at(value, points))


def iso_surfaces(lo, hi, start, colormap, surfaces=None):
    """[(value, r, g, b, opacity)] coloured by `colormap`; `surfaces` is [(value, opacity)], by
    default a translucent surface at 30 % of the range and an opaque one at 60 %."""
    return _core.look_iso_surfaces(lo, hi, start, colormap, list(surfaces or []))
