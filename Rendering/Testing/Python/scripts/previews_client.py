"""The client of a pvserver rendering the Marschner-Lobb scene progressively to the given percentages
and then whole: writes PREFIX_preview_P.png for each and PREFIX_final.png, prints "RANKS k"
(test_previews.py).

    pvpython previews_client.py PORT PREFIX WIDTH HEIGHT P1,P2,...
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import math
import sys
from paraview.simple import *

Connect("localhost", int(sys.argv[1]))
out, width, height = sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
percents = [float(p) for p in sys.argv[5].split(",")]
ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
src = SparseGridSource(Scene="marschner-lobb", Level=6)
view = CreateView("RenderView")
view.ViewSize = [width, height]
view.OrientationAxesVisibility = 0
view.UseColorPaletteForBackground = 0
view.Background = [0.08, 0.08, 0.1]
outline = Show(src, view)
outline.SetRepresentationType("Outline")
outline.AmbientColor = outline.DiffuseColor = [0.9, 0.9, 0.9]
rep = Show(PassArrays(Input=src), view)
rep.SetRepresentationType("Sparse Grid Volume")
rep.LookupTable = GetColorTransferFunction("sparsegrid")
rep.ScalarOpacityFunction = GetOpacityTransferFunction("sparsegrid")
rep.ScalarOpacityUnitDistance = 0.05
view.ResetCamera()
view.GetActiveCamera().Azimuth(30)
view.GetActiveCamera().Elevation(20)
view.ResetCamera()
done = 0
for percent in percents + [100.0]:
    slots = math.ceil(percent / 100 * width * height / ranks)
    rep.SparseGridRaysLimit = slots
    rep.SparseGridRaysPerPass = slots - done
    done = slots
    Render(view)
    name = f"{out}_final.png" if percent == 100.0 else f"{out}_preview_{percent:g}.png"
    SaveScreenshot(name, view, ImageResolution=[width, height])
print("RANKS", ranks)
