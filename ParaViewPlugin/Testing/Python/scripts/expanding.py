"""A level-20 grid shown, then each given stock representation chosen in turn (test_paraview_expanding.py):
prints SHOWN, then "SET name" before each, then RSS (the peak, bytes); writes OUT/Outline.png and
OUT/NAME.png for each.

    pvpython expanding.py OUT REPRESENTATION [REPRESENTATION ...]
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import resource
import sys
from paraview.simple import *

out = sys.argv[1]
src = SparseGridSource(Scene="marschner-lobb", Level=20, Boundary=0)
view = CreateView("RenderView")
view.ViewSize = [120, 90]
view.OrientationAxesVisibility = 0
rep = Show(src, view)
print("SHOWN", rep.GetXMLName(), rep.Representation, "|".join(rep.Representation.Available), flush=True)
rep.Representation = "Outline"  # a level-20 Sparse Grid Volume takes long to render
view.ResetCamera()
Render(view)
SaveScreenshot(out + "/Outline.png", view)
for name in sys.argv[2:]:
    print("SET", name, flush=True)
    rep.Representation = name
    Render(view)
    SaveScreenshot(out + "/" + name.replace(" ", "_") + ".png", view)
print("RSS", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024, flush=True)
