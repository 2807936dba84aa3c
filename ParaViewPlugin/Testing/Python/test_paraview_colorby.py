"""Colour by the grid's value: Color By, the colour map editor and the scalar bar drive the
Sparse Grid Volume (pvbatch, and a pvpython client of two pvserver ranks)."""

# ctest labels: paraview mpi
import json
import subprocess

import numpy as np

import sparsegrid
from sgtesting.images import read_png
from sgtesting.paths import shared_data
from sgtesting.processes import MPI_ENV, pvserver

# argv: target (builtin or PORT), output folder. Prints one JSON line "RESULT {...}" and writes
# PNGs into the folder.
COLORBY_SCRIPT = """
import json, os, sys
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
"""

NAMES = [
    "default",
    "colored",
    "preset",
    "colored_again",
    "opacity",
    "opacity_again",
    "custom_range",
    "bar",
    "bar_opacity",
    "no_bar",
    "linear",
    "log",
]


def run_colorby(tmp_path, target, program):
    out = tmp_path / program
    out.mkdir()
    script = tmp_path / "colorby.py"
    script.write_text(COLORBY_SCRIPT)
    command = [program, str(script), target, str(out), str(shared_data("ct_head_64x64x93.vti"))]
    result = subprocess.run(command, capture_output=True, text=True, timeout=600, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr[-4000:]
    line = next(line for line in result.stdout.splitlines() if line.startswith("RESULT "))
    return json.loads(line[len("RESULT ") :]), {name: read_png(out / f"{name}.png") for name in NAMES}


def nodal_range(grid):
    values = grid.nodal_values()
    return [float(values.min()), float(values.max())]


def check_colorby(result, images):
    galaxy = nodal_range(sparsegrid.scene("galaxy", 6))
    assert result["representation"] == "Sparse Grid Volume"
    # The value is listed as field data, beside the grid's own arrays (no point array).
    internal = [["SparseGridCoefficients", 2], ["SparseGridHeader", 2], ["SparseGridValueName", 2]]
    assert result["source_list"] == internal + [["galaxy", 2]]
    assert result["source_range"] == galaxy and result["reader_range"] == galaxy
    assert result["volume_list"] == internal + [["scalars", 2]]
    assert result["volume_range"][0] < result["volume_range"][1]
    # Color By and "Rescale to data range" give the nodal range.
    assert result["colored"] == ["FIELD", "galaxy"] and result["same_lut"]
    assert result["lut_range"] == galaxy and result["pwf_range"] == galaxy and result["rescaled"] == galaxy
    differ = {name: not np.array_equal(images[name], images["colored"]) for name in NAMES}
    # Every edit re-renders: a preset, the opacity, a custom range and the bar change the image;
    # restoring the colours and the opacity gives the image back bit for bit.
    assert differ["preset"] and differ["opacity"] and differ["custom_range"] and differ["bar"]
    assert not differ["colored_again"] and not differ["opacity_again"] and not differ["no_bar"]
    assert not np.array_equal(images["bar"], images["bar_opacity"])
    assert result["bar_title"] == "galaxy" and result["bar_visible"] == 1
    # Log scale renders, and differs from linear.
    hdr = nodal_range(sparsegrid.scene("hdr", 6))
    assert result["hdr"] == ["hdr", *hdr] and hdr[0] > 0
    assert result["log_range"] == hdr
    assert not np.array_equal(images["log"], images["linear"])
    for name in NAMES:
        assert images[name].std() > 5, name  # a volume, not a flat background


PVBATCH_IMAGES = {}  # the pvbatch test's, for the client-server test to compare with


def test_colour_by_the_value_in_pvbatch(tmp_path):
    result, images = run_colorby(tmp_path, "builtin", "pvbatch")
    assert result["ranks"] == 1
    check_colorby(result, images)
    PVBATCH_IMAGES.update(images)


def test_colour_by_the_value_in_client_server_mode(tmp_path):
    with pvserver(2, MPI_ENV) as (port, server):
        try:
            result, images = run_colorby(tmp_path, str(port), "pvpython")
        except AssertionError as error:
            raise AssertionError(f"{error}\nserver:\n{server.text[-4000:]}") from None
    assert result["ranks"] == 2
    check_colorby(result, images)
    # The two server ranks draw what pvbatch draws.
    for name, reference in PVBATCH_IMAGES.items():
        assert np.array_equal(images[name], reference), name


LARGE_SCRIPT = """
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
print("RESULT", json.dumps({"points": info.GetNumberOfPoints(), "range": [lut.RGBPoints[0], lut.RGBPoints[-4]],
    "representation": rep.GetProperty("Representation").GetElement(0),
    "rss_mb": memory_mb("VmRSS"), "peak_mb": memory_mb("VmHWM")}))
"""


def test_a_level_20_grid_colours_without_expanding(tmp_path):
    """Data information, Color By, the range and a render of a level-20 grid (its full grid would
    have 2^60 points) take memory of the order of its coefficients, never of the full grid."""
    script = tmp_path / "large.py"
    script.write_text(LARGE_SCRIPT)
    result = subprocess.run(["pvbatch", str(script)], capture_output=True, text=True, timeout=1200, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr[-4000:]
    line = next(line for line in result.stdout.splitlines() if line.startswith("RESULT "))
    outcome = json.loads(line[len("RESULT ") :])
    assert outcome["representation"] == "Sparse Grid Volume"
    assert outcome["points"] == (2**20 + 1) ** 3  # the full grid's count, shown, not allocated
    assert outcome["range"][0] < outcome["range"][1]
    # The coefficients, at most two nodal copies at a time (the range, the default look) and
    # ParaView itself; the full grid would need 2^63 bytes even as one byte a point.
    coefficients_mb = sparsegrid.point_count(20, False) * 8 / 2**20
    assert outcome["rss_mb"] < 2 * coefficients_mb + 1024, outcome
    assert outcome["peak_mb"] < 3 * coefficients_mb + 1024, outcome
