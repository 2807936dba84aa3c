"""Evaluation and hierarchization equal SG++ 3.3's regular linear grid without boundary on smooth
and oscillating test functions: a second independent library, with the same level convention
(SG++ regular(n) is our level n, README "Level convention")."""

# ctest labels: core
import numpy as np
import pytest

import sparsegrid
from sgtesting.fields import ridge, smooth_bump
from sgtesting.sgpp_grids import sgpp_evaluate, sgpp_interpolant


@pytest.mark.parametrize("level", range(1, 9))
@pytest.mark.parametrize("f", [smooth_bump, ridge], ids=["bump", "ridge"])
def test_evaluation_equals_sgpp(level, f, rng):
    ours = sparsegrid.SparseGrid.from_function(level, f)
    grid, alpha = sgpp_interpolant(level, f)
    assert grid.getSize() == ours.num_points
    x = rng.random((1000, 3))
    np.testing.assert_allclose(ours.evaluate(x), sgpp_evaluate(grid, alpha, x), rtol=0, atol=1e-12)


def test_surpluses_equal_sgpp_hierarchization(rng):
    # The same coefficients, node by node: SG++'s nodes matched to ours by coordinates.
    level = 5
    ours = sparsegrid.SparseGrid.from_function(level, smooth_bump)
    grid, alpha = sgpp_interpolant(level, smooth_bump)
    storage = grid.getStorage()
    theirs = {
        tuple(round(storage.getPoint(i).getStandardCoordinate(d) * 2**level) for d in range(3)): alpha[i]
        for i in range(storage.getSize())
    }
    mine = {tuple(int(round(c * 2**level)) for c in p): a for p, a in zip(ours.points(), ours.surpluses)}
    assert mine.keys() == theirs.keys()
    assert max(abs(mine[k] - theirs[k]) for k in mine) <= 1e-14
