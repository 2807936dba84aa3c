"""An adaptive grid file and the Sparse Grid Source's adaptive point-source scene, each shown in
Slice mode through a grey ramp and seen from above (test_paraview_adaptive.py): writes
OUT/slice.png and OUT/source.png and prints "RESULT {json}" (the representations).

    pvbatch adaptive.py builtin GRID.sgrid OUT LO HI
    pvpython adaptive.py PORT GRID.sgrid OUT LO HI      (the client of a pvserver on PORT)
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import json
import os
import sys
from paraview.simple import *

target, path, out = sys.argv[1:4]
lo, hi = float(sys.argv[4]), float(sys.argv[5])
if target != "builtin":
    Connect("localhost", int(target))
view = CreateView("RenderView")
view.ViewSize = [160, 120]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.1, 0.1, 0.12]
reader = OpenDataFile(path)
rep = Show(reader, view)
rep.SparseGridRenderMode = "Slice"
rep.SparseGridSliceFunction.Origin = [0.5, 0.5, 0.43]
rep.SparseGridSliceFunction.Normal = [0.0, 0.0, 1.0]
lut = GetColorTransferFunction("value")
lut.ColorSpace = "RGB"
lut.AutomaticRescaleRangeMode = "Never"
lut.RGBPoints = [lo, 0.0, 0.0, 0.0, hi, 1.0, 1.0, 1.0]
result = {"representation": rep.GetProperty("Representation").GetData()}
Render(view)
view.CameraParallelProjection = 1
view.CameraPosition = [0.5, 0.5, 5.0]
view.CameraFocalPoint = [0.5, 0.5, 0.43]
view.CameraViewUp = [0.0, 1.0, 0.0]
view.CameraParallelScale = 0.55
Render(view)
SaveScreenshot(os.path.join(out, "slice.png"), view, ImageResolution=[160, 120])
Hide(reader, view)
source = SparseGridSource(
    Scene="point-source", Level=3, Adaptive=1, RefinementThreshold=0.01, MaximumNumberOfPoints=30000
)
shown = Show(source, view)
shown.SparseGridRenderMode = "Slice"
shown.SparseGridSliceFunction.Origin = [0.5, -0.5, 0.0]
shown.SparseGridSliceFunction.Normal = [0.0, 0.0, 1.0]
ramp = GetColorTransferFunction("point-source")
ramp.ColorSpace = "RGB"
ramp.AutomaticRescaleRangeMode = "Never"
ramp.RGBPoints = [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]
view.CameraPosition = [0.5, -0.5, 5.0]
view.CameraFocalPoint = [0.5, -0.5, 0.0]
view.CameraParallelScale = 0.004
Render(view)
SaveScreenshot(os.path.join(out, "source.png"), view, ImageResolution=[160, 120])
result["source_representation"] = shown.GetProperty("Representation").GetData()
print("RESULT", json.dumps(result))
