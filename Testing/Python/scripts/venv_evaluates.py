"""Tasmanian and SG++ evaluate in this interpreter (test_venv.py runs it with each venv's python).

VENV/bin/python venv_evaluates.py
"""

import numpy as np
import Tasmanian
import pysgpp

grid = Tasmanian.makeLocalPolynomialGrid(3, 1, 4, 1, "localp")
x = grid.getNeededPoints()
grid.loadNeededPoints((x[:, :1] ** 2 + x[:, 1:2]).copy())
value = grid.evaluate(np.array([0.5, 0.25, 0.0]))[0]
assert abs(value - 0.5) < 1e-12, value  # additive, and each 1D interpolant is exact here
sg = pysgpp.Grid.createLinearGrid(3)
sg.getGenerator().regular(3)
assert sg.getSize() == 31, sg.getSize()
