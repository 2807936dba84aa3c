"""Loads a state that state_saved.py wrote (.pvsm or .py) in a fresh pvpython: prints LOADED with the
Sparse Grid Volume's settings and writes its picture (test_paraview.py).

    pvpython state_loaded.py STATE PNG
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys

from paraview.simple import *

path = sys.argv[1]
if path.endswith(".pvsm"):
    LoadState(path)
else:
    exec(open(path).read())
view = GetActiveViewOrCreate("RenderView")
rep = GetDisplayProperties(FindSource("SparseGridSource1"), view)
print("LOADED", rep.Representation, rep.SparseGridRenderMode, rep.SparseGridEpsilon, rep.SparseGridLevelOfDetail)
Render(view)
SaveScreenshot(sys.argv[2], view)
