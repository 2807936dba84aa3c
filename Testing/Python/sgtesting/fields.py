"""Test functions on the unit cube: (N, 3) points to (N,) values."""

import numpy as np


def smooth_bump(p):
    """prod 4 x (1 - x) * exp(x1 x2 + x3): smooth and zero on the unit cube's boundary, so grids
    without boundary interpolate it; the accuracy tests and bench_core.py measure on it."""
    return np.prod(4.0 * p * (1.0 - p), axis=1) * np.exp(p[:, 0] * p[:, 1] + p[:, 2])


def wavy(p):
    """A field that does not vanish on the boundary."""
    return 1.0 + np.sin(3.0 * p[:, 0]) * np.cos(2.0 * p[:, 1]) + 0.5 * p[:, 2] ** 2


def ridge(p):
    """Anisotropic, oscillating, zero on the boundary."""
    return np.sin(np.pi * p[:, 0]) * np.sin(2 * np.pi * p[:, 1]) ** 2 * p[:, 2] * (1 - p[:, 2]) * 4
