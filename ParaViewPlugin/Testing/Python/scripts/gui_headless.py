"""The GUI's --script on start-up: the galaxy as a Sparse Grid Volume with the representation's
default colour map; writes $SPARSEGRID_GUI_OUT/gui.png and done.txt (the representation's name),
then ends the GUI (test_paraview.py).

    SPARSEGRID_GUI_OUT=FOLDER paraview --script=gui_headless.py
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import os
import traceback

out = os.environ["SPARSEGRID_GUI_OUT"]
try:
    from paraview.simple import *

    src = SparseGridSource(Scene="galaxy", Level=6)
    view = GetActiveViewOrCreate("RenderView")
    rep = Show(src, view)
    rep.SetRepresentationType("Sparse Grid Volume")  # no colour map given: the representation's default
    rep.ScalarOpacityUnitDistance = 0.05
    view.ViewSize = [160, 120]
    view.OrientationAxesVisibility = 0
    ResetCamera(view)
    Render(view)
    SaveScreenshot(os.path.join(out, "gui.png"), view, ImageResolution=[160, 120])
    with open(os.path.join(out, "done.txt"), "w") as f:
        f.write(rep.GetProperty("Representation").GetElement(0))
    code = 0
except Exception:
    traceback.print_exc()
    code = 1
os._exit(code)  # the GUI would otherwise wait for its user
