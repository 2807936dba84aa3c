"""Colour by the grid's value (test_paraview_colorby.py): Color By, the colour map and opacity,
presets, a custom range, the scalar bar and a log scale drive the Sparse Grid Volume. Writes the
pictures OUT/NAME.png and prints one line "RESULT {json}".

    pvbatch colorby.py builtin OUT CT_HEAD.vti
    pvpython colorby.py PORT OUT CT_HEAD.vti      (the client of a pvserver on PORT)
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import json
import os
import sys
from paraview.simple import *

target, out = sys.argv[1], sys.argv[2]
if target != "builtin":
    Connect("localhost", int(target))
result = {"ranks": servermanager.ActiveConnection.GetNumberOfDataPartitions()}
W, H = 160, 120


def listed(rep):
    domain = rep.GetProperty("ColorArrayName").SMProperty.FindDomain("vtkSMArrayListDomain")
    return [[domain.GetString(k), domain.GetFieldAssociation(k)] for k in range(domain.GetNumberOfStrings())]


def field_range(source, name):
    info = source.GetDataInformation().DataInformation.GetArrayInformation(name, 2)  # FIELD
    return list(info.GetComponentRange(0)) if info else None


def make_view():
    view = CreateView("RenderView")
    view.ViewSize = [W, H]
    view.OrientationAxesVisibility = 0
    view.UseColorPaletteForBackground = 0
    view.Background = [0.1, 0.1, 0.12]
    return view


def show(source, view):
    rep = Show(source, view)
    rep.SparseGridRaysPerPass = rep.SparseGridRaysLimit = W * H  # the whole image in one pass
    view.ResetCamera()
    return rep


def shot(view, name):
    Render(view)
    SaveScreenshot(os.path.join(out, name + ".png"), view, ImageResolution=[W, H])


# The value is listed by the source, a reader and the converter, with its nodal range.
src = SparseGridSource(Scene="galaxy", Level=6)
view = make_view()
rep = show(src, view)
result["representation"] = rep.GetProperty("Representation").GetElement(0)
result["source_list"] = listed(rep)
result["source_range"] = field_range(src, "galaxy")
SaveData(os.path.join(out, "galaxy.sgrid"), proxy=src)
reader = OpenDataFile(os.path.join(out, "galaxy.sgrid"))
reader.UpdatePipeline()
result["reader_range"] = field_range(reader, "galaxy")
head = XMLImageDataReader(FileName=[sys.argv[3]])
grid = VolumeToSparseGrid(Input=head, Level=5, Scalars=["POINTS", "scalars"])
grid.UpdatePipeline()
result["volume_range"] = field_range(grid, "scalars")
result["volume_list"] = listed(Show(grid, make_view()))

# Colour by it: the colour map and opacity take its range and drive the volume.
shot(view, "default")
ColorBy(rep, ("FIELD", "galaxy"))
rep.RescaleTransferFunctionToDataRange(False, True)
lut = GetColorTransferFunction("galaxy")
pwf = GetOpacityTransferFunction("galaxy")
result["colored"] = [rep.ColorArrayName[0], rep.ColorArrayName[1]]
result["lut_range"] = [lut.RGBPoints[0], lut.RGBPoints[-4]]
result["pwf_range"] = [pwf.Points[0], pwf.Points[-4]]
result["same_lut"] = rep.LookupTable.GetGlobalIDAsString() == lut.GetGlobalIDAsString()
shot(view, "colored")
colors, opacities = list(lut.RGBPoints), list(pwf.Points)
lut.ApplyPreset("Viridis (matplotlib)", True)
shot(view, "preset")
lut.RGBPoints = colors
shot(view, "colored_again")
lo, hi = result["lut_range"]
pwf.Points = [lo, 0.0, 0.5, 0.0, lo + 0.3 * (hi - lo), 0.9, 0.5, 0.0, hi, 0.1, 0.5, 0.0]
shot(view, "opacity")
pwf.Points = opacities
shot(view, "opacity_again")
lut.RescaleTransferFunction(lo, lo + 0.25 * (hi - lo))  # a custom range
shot(view, "custom_range")
rep.RescaleTransferFunctionToDataRange(False, True)
result["rescaled"] = [lut.RGBPoints[0], lut.RGBPoints[-4]]

# The scalar bar: its title is the value name, and it shows.
rep.SetScalarBarVisibility(view, True)
bar = GetScalarBar(lut, view)
result["bar_title"] = str(bar.Title)
result["bar_visible"] = int(bar.Visibility)
shot(view, "bar")
lut.EnableOpacityMapping = 1  # "Show opacity in the colour map": the bar shows the opacity
shot(view, "bar_opacity")
lut.EnableOpacityMapping = 0
rep.SetScalarBarVisibility(view, False)
shot(view, "no_bar")

# Log scale on a positive grid.
hdr = SparseGridSource(Scene="hdr", Level=6)
hview = make_view()
hrep = show(hdr, hview)
name = listed(hrep)[-1][0]
ColorBy(hrep, ("FIELD", name))
hrep.RescaleTransferFunctionToDataRange(False, True)
hlut = GetColorTransferFunction(name)
result["hdr"] = [name, hlut.RGBPoints[0], hlut.RGBPoints[-4]]
shot(hview, "linear")
hlut.UseLogScale = 1
shot(hview, "log")
result["log_range"] = [hlut.RGBPoints[0], hlut.RGBPoints[-4]]
print("RESULT", json.dumps(result))
