"""Colour by the grid's value: Color By, the colour map editor and the scalar bar drive the
Sparse Grid Volume (pvbatch, and a pvpython client of two pvserver ranks)."""

# ctest labels: paraview mpi
import json
import pathlib
import subprocess

import numpy as np

import sparsegrid
from sgtesting.images import read_png
from sgtesting.paths import shared_data
from sgtesting.processes import MPI_ENV, pvserver

SCRIPTS = pathlib.Path(__file__).parent / "scripts"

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
    command = [program, str(SCRIPTS / "colorby.py"), target, str(out), str(shared_data("ct_head_64x64x93.vti"))]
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


def test_a_level_20_grid_colours_without_expanding(tmp_path):
    """Data information, Color By, the range and a render of a level-20 grid (its full grid would
    have 2^60 points) take memory of the order of its coefficients, never of the full grid."""
    result = subprocess.run(
        ["pvbatch", str(SCRIPTS / "colorby_level20.py")], capture_output=True, text=True, timeout=1200, env=MPI_ENV
    )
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
