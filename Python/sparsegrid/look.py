"""The default look of a sparse grid volume, chosen from its data: one source for sgrender.py,
pvsgrender.py and the rendering tests (VTK-free: plain lists of control points).

The value range and the opacity's start come from the grid's nodal values, never from an expanded
grid: values up to the median are taken as the background (transparent), and opacity then rises
linearly to 0.9 at the maximum. A field that is small almost everywhere (the galaxy) so shows its
faint outskirts as well as its cores; one that fills the box (Marschner-Lobb) shows its upper half.
"""
import numpy as np

# Colour maps as (position in [0, 1], (r, g, b)) control points.
COLORMAPS = {
    # ParaView's default diverging map.
    "cool-to-warm": ((0.0, (0.23, 0.30, 0.75)), (0.35, (0.40, 0.60, 0.98)), (0.5, (0.87, 0.87, 0.87)),
                     (0.75, (0.96, 0.60, 0.48)), (1.0, (0.71, 0.02, 0.15))),
    # Dark to bright, for emission on a dark background: faint values glow dimly.
    "inferno": ((0.0, (0.0, 0.0, 0.02)), (0.1, (0.34, 0.06, 0.43)), (0.25, (0.73, 0.21, 0.33)),
                (0.5, (0.98, 0.55, 0.04)), (1.0, (0.99, 1.0, 0.64))),
}
MAX_OPACITY = 0.9


def value_levels(values):
    """(lo, hi, start) of an array of nodal values: the range, and the median where opacity starts."""
    values = np.asarray(values, dtype=float)
    lo, hi = float(values.min()), float(values.max())
    if not hi > lo:
        hi = lo + 1.0
    start = min(max(float(np.median(values)), lo), hi)
    return lo, hi, start if start < hi else lo


def color_points(start, hi, colormap):
    """[(value, r, g, b)]: `colormap` spread over [start, hi]."""
    if colormap not in COLORMAPS:
        raise ValueError(f"unknown colour map '{colormap}'; choose one of {', '.join(COLORMAPS)}")
    return [(start + t * (hi - start), *rgb) for t, rgb in COLORMAPS[colormap]]


def opacity_points(lo, hi, start):
    """[(value, opacity)]: transparent up to `start`, then linear to MAX_OPACITY at `hi`."""
    return [(lo, 0.0), (start, 0.0), (hi, MAX_OPACITY)]


def color_at(value, points):
    """The colour of `value` under `points` (piecewise linear, clamped at the ends)."""
    values = [p[0] for p in points]
    return tuple(float(np.interp(value, values, [p[c] for p in points])) for c in (1, 2, 3))


def iso_surfaces(lo, hi, start, colormap, surfaces=None):
    """[(value, r, g, b, opacity)] coloured by `colormap`; `surfaces` is [(value, opacity)], by
    default a translucent surface at 30 % of the range and an opaque one at 60 %."""
    if surfaces is None:
        surfaces = [(lo + 0.3 * (hi - lo), 0.35), (lo + 0.6 * (hi - lo), 1.0)]
    points = color_points(lo, hi, colormap)
    return [(value, *color_at(value, points), opacity) for value, opacity in surfaces]
