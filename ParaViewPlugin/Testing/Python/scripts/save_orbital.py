"""SaveData of the level-5 orbital scene from the Sparse Grid Source (test_paraview.py runs it on two
pvbatch ranks: one file).

    mpiexec -n 2 pvbatch save_orbital.py OUT.sgrid
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys

from paraview.simple import *

src = SparseGridSource(Scene="orbital", Level=5)
SaveData(sys.argv[1], proxy=src)
