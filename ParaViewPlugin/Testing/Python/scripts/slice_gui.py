"""The GUI's --script of test_paraview_slice.py: a Sparse Grid Slice as the active source, with and
without its plane widget: writes $SPARSEGRID_GUI_OUT/widget.png, nowidget.png and done.txt, then
ends the GUI.

    SPARSEGRID_GUI_OUT=FOLDER paraview --script=slice_gui.py
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import os
from paraview.simple import *

out = os.environ["SPARSEGRID_GUI_OUT"]
src = SparseGridSource(Scene="marschner-lobb", Level=7)
sl = SparseGridSlice(Input=src, Resolution=128)
SetActiveSource(sl)  # the properties panel shows the slice, with its plane widget
rep = Show(sl)
ColorBy(rep, ("POINTS", "marschner-lobb"))
view = GetActiveView()
view.ViewSize = [320, 240]
view.OrientationAxesVisibility = 0
view.CameraPosition = [3, -4, 3]
view.CameraFocalPoint = [0, 0, 0]
view.CameraViewUp = [0, 0, 1]
Render()
SaveScreenshot(os.path.join(out, "widget.png"), view, ImageResolution=[320, 240])
Hide3DWidgets(proxy=sl)
Render()
SaveScreenshot(os.path.join(out, "nowidget.png"), view, ImageResolution=[320, 240])
with open(os.path.join(out, "done.txt"), "w") as f:
    f.write("done")
os._exit(0)
