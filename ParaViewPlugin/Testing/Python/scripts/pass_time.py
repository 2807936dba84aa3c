"""The galaxy rendered with each given pass time in a session of its own (test_paraview_pass_time.py):
a still render, the still renders until the image is complete (saved as PREFIX_PASS-TIME.png), an
interactive render, another still render, and ParaView's interactive image reduction with the
volume shown and hidden; prints "FACTS PASS-TIME {json}" for each.

    mpiexec -n RANKS pvbatch pass_time.py PREFIX PASS-TIME [PASS-TIME ...]
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import json
import sys

from paraview.simple import *

import sparsegrid.SparseGridRepresentation  # noqa: F401  (typed access to the mapper)


def measure(pass_time, out):
    src = SparseGridSource(Scene="galaxy", Level=7)
    view = CreateView("RenderView")
    view.ViewSize = [160, 120]
    view.OrientationAxesVisibility = 0
    rep = Show(src, view)
    rep.SparseGridPassTime = pass_time
    ResetCamera(view)
    view.GetActiveCamera().Azimuth(30)
    Render(view)
    mapper = rep.GetClientSideObject().GetActiveRepresentation().GetMapper()
    facts = {"first": [mapper.GetLastPassBudget(), mapper.GetFractionDone()], "renders": 1}
    while mapper.IsRefining():
        Render(view)
        facts["renders"] += 1
    SaveScreenshot(out, view, ImageResolution=[160, 120])
    view.GetActiveCamera().Azimuth(20)
    view.SMProxy.InteractiveRender()
    facts["interactive"] = [mapper.GetLastPassBudget(), mapper.GetFractionDone(), mapper.GetNumberOfPassesDone()]
    Render(view)
    facts["still"] = [mapper.GetLastPassBudget(), mapper.GetFractionDone(), mapper.GetNumberOfPassesDone()]

    def reduction():
        return view.GetClientSideObject().GetInteractiveRenderImageReductionFactor()

    facts["reduction"] = [reduction()]
    Hide(src, view)
    Render(view)
    facts["reduction"].append(reduction())
    return facts


prefix = sys.argv[1]
for k, pass_time in enumerate(sys.argv[2:]):
    if k:
        ResetSession()  # as a process of its own would start
    print("FACTS", pass_time, json.dumps(measure(float(pass_time), f"{prefix}_{pass_time}.png")), flush=True)
