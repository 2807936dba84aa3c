"""The first Show() of the galaxy, of the CT head through Volume To Sparse Grid and of a second galaxy
after the user set the opacity (test_paraview_default_look.py): saves each grid as OUT/NAME.sgrid
and its picture as OUT/NAME.png and prints "RESULT {json}" (the looks Show() gave).

    pvbatch first_show.py builtin OUT CT_HEAD.vti
    pvpython first_show.py PORT OUT CT_HEAD.vti      (the client of a pvserver on PORT)
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import json
import os
import sys
from paraview.simple import *

target, out, head_file = sys.argv[1:4]
if target != "builtin":
    Connect("localhost", int(target))
result = {"ranks": servermanager.ActiveConnection.GetNumberOfDataPartitions()}


def first_show(name, source):
    view = CreateView("RenderView")
    view.ViewSize = [160, 120]
    view.OrientationAxesVisibility = 0
    source.UpdatePipeline()
    SaveData(os.path.join(out, name + ".sgrid"), proxy=source)
    rep = Show(source, view)
    rep.SparseGridRaysPerPass = rep.SparseGridRaysLimit = 160 * 120  # one pass
    view.ResetCamera()
    Render(view)
    SaveScreenshot(os.path.join(out, name + ".png"), view, ImageResolution=[160, 120])
    value = rep.ColorArrayName[1]
    quantiles = source.GetDataInformation().DataInformation.GetArrayInformation("SparseGridValueQuantiles", 2)
    result[name] = {
        "representation": rep.GetProperty("Representation").GetElement(0),
        "color_by": [rep.ColorArrayName[0], value],
        "rgb": list(GetColorTransferFunction(value).RGBPoints),
        "opacity": list(GetOpacityTransferFunction(value).Points),
        "unit_distance": rep.ScalarOpacityUnitDistance,
        "bounds": list(source.GetDataInformation().GetBounds()),
        "quantiles": [quantiles.GetComponentRange(k)[0] for k in range(quantiles.GetNumberOfComponents())],
    }
    return rep


first_show("galaxy", SparseGridSource(Scene="galaxy", Level=6))
head = XMLImageDataReader(FileName=[head_file])
head.UpdatePipeline()
first_show("head", VolumeToSparseGrid(Input=head, Level=6))

# A map the user set is kept: a second galaxy reuses the value's functions as they are.
mine = [0.0, 0.0, 0.5, 0.0, 0.5, 0.3, 0.5, 0.0, 0.9, 0.6, 0.5, 0.0]
GetOpacityTransferFunction("galaxy").Points = mine
first_show("galaxy_again", SparseGridSource(Scene="galaxy", Level=5, Seed=2))
result["mine"] = mine
print("RESULT", json.dumps(result))
