"""Data information, Color By, the range and a render of a level-20 grid; prints "RESULT {json}" with
the counts and the process's memory now and at its peak (test_paraview_colorby.py).

    pvbatch colorby_level20.py
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import json
from paraview.simple import *


def memory_mb(key):  # VmRSS: now, VmHWM: the peak
    with open("/proc/self/status") as f:
        return int(next(line for line in f if line.startswith(key + ":")).split()[1]) / 1024


src = SparseGridSource(Scene="step-sphere", Level=20, Boundary=0)
src.UpdatePipeline()
view = CreateView("RenderView")
view.ViewSize = [32, 24]
rep = Show(src, view)
rep.SparseGridRaysPerPass = rep.SparseGridRaysLimit = 64
ColorBy(rep, ("FIELD", "step-sphere"))
rep.RescaleTransferFunctionToDataRange(False, True)
rep.SetScalarBarVisibility(view, True)
lut = GetColorTransferFunction("step-sphere")
Render(view)
info = src.GetDataInformation()
print(
    "RESULT",
    json.dumps(
        {
            "points": info.GetNumberOfPoints(),
            "range": [lut.RGBPoints[0], lut.RGBPoints[-4]],
            "representation": rep.GetProperty("Representation").GetElement(0),
            "rss_mb": memory_mb("VmRSS"),
            "peak_mb": memory_mb("VmHWM"),
        }
    ),
)
