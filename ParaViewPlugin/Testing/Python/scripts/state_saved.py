"""A Sparse Grid Volume with a colour preset, an opacity, a mode and level-of-detail settings: writes
its picture FOLDER/saved.png, then its state as FOLDER/state.pvsm (Save State) and FOLDER/state.py
(the Python state), which state_loaded.py loads (test_paraview.py).

    pvpython state_saved.py FOLDER
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import os
import sys

from paraview import smstate
from paraview.simple import *

out = sys.argv[1]
src = SparseGridSource(Scene="marschner-lobb", Level=6)
view = CreateView("RenderView")
view.ViewSize = [120, 90]
view.OrientationAxesVisibility = 0
rep = Show(src, view)
lut = GetColorTransferFunction("marschner-lobb")
lut.ApplyPreset("Inferno (matplotlib)", True)
opacity = GetOpacityTransferFunction("marschner-lobb")
opacity.Points = [0.0, 0.0, 0.5, 0.0, 0.6, 0.0, 0.5, 0.0, 1.0, 0.8, 0.5, 0.0]
rep.LookupTable = lut
rep.ScalarOpacityFunction = opacity
rep.SparseGridRenderMode = "Maximum Intensity"
rep.SparseGridEpsilon = 0.01
rep.SparseGridLevelOfDetail = "Global"
view.CameraPosition = [3.0, 2.0, 4.0]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0.0, 1.0, 0.0]
Render(view)
SaveScreenshot(os.path.join(out, "saved.png"), view)
SaveState(os.path.join(out, "state.pvsm"))
open(os.path.join(out, "state.py"), "w").write(smstate.get_state())
