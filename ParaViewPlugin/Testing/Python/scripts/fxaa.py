"""Two Sparse Grid Volumes in a view with FXAA on, hidden one after the other in ORDER (ab or ba), then
one shown again: prints the view's FXAA (BOTH, HID name before-render after-render, SHOWN-AGAIN)
(test_paraview_fxaa.py).

    pvbatch fxaa.py ORDER
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys

from paraview.simple import *

view = CreateView("RenderView")
view.ViewSize = [80, 60]
view.UseFXAA = 1
volumes = {}
for name, scene in (("a", "galaxy"), ("b", "marschner-lobb")):
    volumes[name] = SparseGridSource(Scene=scene, Level=5)
    Show(volumes[name], view).SetRepresentationType("Sparse Grid Volume")


def fxaa():
    return int(view.GetClientSideObject().GetUseFXAA())


Render(view)
print("BOTH", fxaa())
for name in sys.argv[1]:
    Hide(volumes[name], view)
    hidden = fxaa()
    Render(view)
    print("HID", name, hidden, fxaa())
Show(volumes["a"], view)
Render(view)
print("SHOWN-AGAIN", fxaa())
