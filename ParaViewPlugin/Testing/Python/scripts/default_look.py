"""Show() of the galaxy with every default: prints "LOOK unit-distance points cells" and writes the
picture (test_paraview.py runs it on 1, 2 and 3 pvbatch ranks).

    mpiexec -n RANKS pvbatch default_look.py OUT.png
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys

from paraview.simple import *

src = SparseGridSource(Scene="galaxy", Level=6)
view = CreateView("RenderView")
view.ViewSize = [120, 90]
view.OrientationAxesVisibility = 0
rep = Show(src, view)
info = src.GetDataInformation()
print("LOOK", rep.ScalarOpacityUnitDistance, info.GetNumberOfPoints(), info.GetNumberOfCells())
SaveScreenshot(sys.argv[1], view, ImageResolution=[120, 90])
