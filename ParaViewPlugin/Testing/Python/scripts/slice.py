"""Sparse Grid Slice in ParaView (test_paraview_slice.py): its defaults and menu, an oblique slice of a
grid file coloured by the value (the picture PNG), its data information, its points and values as
the server made them against the file's grid, and an axis-aligned slice of the source, printed as
DEFAULTS, CATEGORY, INFO, REPRESENTATION, OBLIQUE, SOURCE and AT lines.

    mpiexec -n RANKS pvbatch slice.py WAVE.sgrid PNG
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys

import numpy as np
from paraview import servermanager
from paraview.simple import *
from vtkmodules.util import numpy_support

import sparsegrid

reader = OpenDataFile(sys.argv[1])
reader.UpdatePipeline()  # as after Apply in the GUI: the bounds are known
sl = SparseGridSlice(Input=reader)
print("DEFAULTS", list(sl.Origin), list(sl.Normal), sl.Resolution)
hints = sl.SMProxy.GetHints()
print("CATEGORY", hints.FindNestedElementByName("ShowInMenu").GetAttribute("category"))
sl.Origin = [1.0, 0.5, 0.4]
sl.Normal = [0.2, -0.3, 1.0]
sl.Resolution = 200
view = CreateView("RenderView")
view.ViewSize = [240, 160]
view.OrientationAxesVisibility = 0
outline = Show(reader, view)
outline.SetRepresentationType("Outline")
ColorBy(outline, None)  # a plain box (Show() coloured the grid by its value)
rep = Show(sl, view)
ColorBy(rep, ("POINTS", "wave"))
rep.RescaleTransferFunctionToDataRange(False, True)  # the slice's range, not the grid's
view.CameraPosition = [3.2, -2.4, 2.6]
view.CameraFocalPoint = [1.0, 0.5, 0.5]
view.CameraViewUp = [0.0, 0.0, 1.0]
view.CameraParallelScale = 1.0
view.CameraParallelProjection = 1
Render(view)
SaveScreenshot(sys.argv[2], view, ImageResolution=[240, 160])
info = sl.GetDataInformation()
array = info.GetPointDataInformation().GetArrayInformation("wave")
print("INFO", info.GetNumberOfPoints(), info.GetNumberOfCells(), list(array.GetComponentRange(0)))
print("REPRESENTATION", rep.Representation, rep.ColorArrayName[1])
# The slice as the server made it, against the file's grid evaluated by the Python API.
oblique = servermanager.Fetch(sl)
xyz = numpy_support.vtk_to_numpy(oblique.GetPoints().GetData()).astype(np.float64)
got = numpy_support.vtk_to_numpy(oblique.GetPointData().GetArray("wave"))
expected = sparsegrid.SparseGrid.load(sys.argv[1]).evaluate(xyz)
print("OBLIQUE", len(xyz), np.abs(got - expected).max(), got.min(), got.max())

source = SparseGridSource(Scene="marschner-lobb", Level=6)
axis = SparseGridSlice(Input=source, Origin=[0.0, 0.1, 0.0], Normal=[0.0, 1.0, 0.0], Resolution=33)
fetched = servermanager.Fetch(axis)
points = fetched.GetPoints()
values = fetched.GetPointData().GetArray("marschner-lobb")
print("SOURCE", fetched.GetNumberOfPoints(), fetched.GetNumberOfCells())
for k in range(fetched.GetNumberOfPoints()):
    print("AT", *points.GetPoint(k), repr(values.GetValue(k)))
