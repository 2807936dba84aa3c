"""A small orthographic emission-absorption ray caster over a sparse grid, in numpy.

It stands in for the real renderer in the pixel-order benchmarks: its images are the "final
images" previews are compared with, and its per-pixel costs are the ray cost maps that load
balance is measured on. A ray costs 1 for its setup, 1 per sample it shades (non-zero opacity)
before early termination, and EMPTY_COST per sample in empty space (what empty-space skipping
leaves of a sample), so rays through the object cost far more than rays beside it.
"""

import numpy as np

EMPTY_COST = 0.05


def transfer(values, lo, hi, opacity_scale):
    """Colour (warm ramp) and per-sample opacity for values, linear in [lo, hi]."""
    t = np.clip((values - lo) / (hi - lo), 0.0, 1.0)
    colour = np.stack([t**0.5, t**1.5, 0.2 + 0.6 * (1 - t) * t], axis=-1)
    return colour, opacity_scale * t**1.5


def render(grid, width, height, samples=128, lo=0.0, hi=1.0, opacity_scale=0.08, termination=0.99):
    """Rays along +z through the grid's box, one per pixel. Returns (rgb image, cost map)."""
    (x0, x1), (y0, y1), (z0, z1) = grid.bounds
    xs = x0 + (np.arange(width) + 0.5) / width * (x1 - x0)
    ys = y0 + (np.arange(height) + 0.5) / height * (y1 - y0)
    gx, gy = np.meshgrid(xs, ys)
    rays = np.stack([gx.ravel(), gy.ravel()], axis=1)
    colour = np.zeros((len(rays), 3))
    alpha = np.zeros(len(rays))
    cost = np.ones(len(rays))  # ray setup
    active = np.arange(len(rays))
    for k in range(samples):
        if len(active) == 0:
            break
        z = z0 + (k + 0.5) / samples * (z1 - z0)
        points = np.column_stack([rays[active], np.full(len(active), z)])
        c, a = transfer(grid.evaluate(points), lo, hi, opacity_scale)
        weight = (1 - alpha[active]) * a
        colour[active] += weight[:, None] * c
        alpha[active] += weight
        cost[active] += np.where(a > 0, 1.0, EMPTY_COST)
        active = active[alpha[active] < termination]
    return colour.reshape(height, width, 3), cost.reshape(height, width)
