"""Evaluation equals Tasmanian 8.3's local polynomial grid of order 1 without boundary
(localp-zero, depth n - 1 for our level n) on smooth and oscillating test functions: an
independent library."""

# ctest labels: core
import numpy as np
import pytest

import sparsegrid
from sgtesting.fields import ridge, smooth_bump
from sgtesting.tasmanian_grids import Tasmanian, tasmanian_grid


@pytest.mark.parametrize("level", range(2, 11))
@pytest.mark.parametrize("f", [smooth_bump, ridge], ids=["bump", "ridge"])
def test_evaluation_equals_tasmanian(level, f, rng):
    ours = sparsegrid.SparseGrid.from_function(level, f)
    theirs = tasmanian_grid(level, f)
    assert theirs.getNumPoints() == ours.num_points
    x = rng.random((20000, 3))
    np.testing.assert_allclose(ours.evaluate(x), theirs.evaluateBatch(x)[:, 0], rtol=0, atol=1e-12)


def test_tasmanian_version():
    assert Tasmanian.__version__.startswith("8.3")
