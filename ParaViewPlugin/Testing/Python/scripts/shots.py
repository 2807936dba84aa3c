"""Pictures of grids read from files, each shown as a Sparse Grid Volume over its value range in a
view of its own (test_paraview.py compares pvpython's with pvbatch's).

    pvpython shots.py open FOLDER NAME LO HI [NAME LO HI ...]
    pvbatch shots.py sgrid FOLDER NAME LO HI [NAME LO HI ...]

open: OpenDataFile(FOLDER/NAME.grid) picks the reader by the content (prints "READER xml-name") and
writes FOLDER/NAME_pvpython.png; sgrid: SparseGridReader(FOLDER/NAME.sgrid) writes
FOLDER/NAME_pvbatch.png.
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import os
import sys

from paraview.simple import *


def shot(source, path, value_range):
    view = CreateView("RenderView")
    view.ViewSize = [160, 120]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.1, 0.1, 0.12]
    rep = Show(source, view)
    rep.SetRepresentationType("Sparse Grid Volume")
    rep.LookupTable = GetColorTransferFunction("sparsegrid")
    rep.LookupTable.RescaleTransferFunction(*value_range)
    rep.ScalarOpacityFunction = GetOpacityTransferFunction("sparsegrid")
    rep.ScalarOpacityFunction.RescaleTransferFunction(*value_range)
    rep.ScalarOpacityUnitDistance = 0.5
    rep.SparseGridRaysPerPass = rep.SparseGridRaysLimit = 160 * 120  # the whole image in one pass
    view.ResetCamera()
    Render(view)
    SaveScreenshot(path, view, ImageResolution=[160, 120])


how, folder, grids = sys.argv[1], sys.argv[2], sys.argv[3:]
for k in range(0, len(grids), 3):
    name, value_range = grids[k], (float(grids[k + 1]), float(grids[k + 2]))
    if how == "open":
        reader = OpenDataFile(os.path.join(folder, name + ".grid"))
        print("READER", reader.GetXMLName())
        shot(reader, os.path.join(folder, name + "_pvpython.png"), value_range)
    else:
        shot(
            SparseGridReader(FileName=os.path.join(folder, name + ".sgrid")),
            os.path.join(folder, name + "_pvbatch.png"),
            value_range,
        )
