"""The Sparse Grid Volume's Slice mode through a grey ramp over [LO, HI], seen from above with a parallel
camera for each of VIEWS (test_paraview_slice_mode.py): writes OUT/NAME.png for each, the state
OUT/state.pvsm and, after loading that state into an emptied session, OUT/loaded.png; prints
"RESULT {json}".

    pvbatch slice_mode.py builtin GRID.sgrid OUT VIEWS_JSON W H Z LO HI
    pvpython slice_mode.py PORT GRID.sgrid OUT VIEWS_JSON W H Z LO HI      (the client of a pvserver)
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import json
import os
import sys
from paraview.simple import *

target, path, out = sys.argv[1:4]
if target != "builtin":
    Connect("localhost", int(target))
views = json.loads(sys.argv[4])
W, H, Z, lo, hi = (float(v) for v in sys.argv[5:10])
reader = OpenDataFile(path)
view = CreateView("RenderView")
view.ViewSize = [int(W), int(H)]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.1, 0.1, 0.12]
rep = Show(reader, view)
rep.SparseGridRenderMode = "Slice"
rep.SparseGridSliceFunction.Origin = [0.5, 0.5, Z]
rep.SparseGridSliceFunction.Normal = [0.0, 0.0, 1.0]
# A grey ramp in RGB over [lo, hi]: the expected colour of a value is known in closed form.
lut = GetColorTransferFunction("wave")
lut.ColorSpace = "RGB"
lut.AutomaticRescaleRangeMode = "Never"
lut.RGBPoints = [lo, 0.0, 0.0, 0.0, hi, 1.0, 1.0, 1.0]
result = {
    "mode": rep.GetProperty("SparseGridRenderMode").GetData(),
    "plane": rep.SparseGridSliceFunction.GetXMLName(),
    "colored": list(rep.ColorArrayName),
}
Render(view)  # the first Render resets the camera: before the views are set
view.CameraParallelProjection = 1
for name, ((cx, cy), scale) in views.items():
    view.CameraPosition = [cx, cy, 5.0]
    view.CameraFocalPoint = [cx, cy, Z]
    view.CameraViewUp = [0.0, 1.0, 0.0]
    view.CameraParallelScale = scale
    Render(view)
    SaveScreenshot(os.path.join(out, name + ".png"), view, ImageResolution=[int(W), int(H)])
SaveState(os.path.join(out, "state.pvsm"))
print("RESULT", json.dumps(result))
# The saved state, loaded into an emptied session, shows the last view again.
ResetSession()
LoadState(os.path.join(out, "state.pvsm"))
SaveScreenshot(os.path.join(out, "loaded.png"), GetRenderViews()[0], ImageResolution=[int(W), int(H)])
