"""Progressive previews without artefacts where geometry (the outline) meets preview blocks, in
sgrender.py, pvbatch and client-server, on 1, 2 and 3 ranks.

The outline stops the rays that meet it. A preview pixel whose own ray would not meet the outline
may only show a rendered ray that did not meet it either, taken from one of its dyadic block
corners: its colour is then exactly that corner's colour in the final image. A ray that the outline
stopped, shown over the background, is a dark hole that matches no such colour. Which pixels are
on the outline is read from the preview after the first ray per rank: there every open pixel shows
a corner's final colour and every outline pixel the bare outline."""
# ctest labels: rendering paraview mpi
import math
import os
import subprocess

import numpy as np
import pytest

import sparsegrid
from conftest import MPI_ENV

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "Python", "scripts")
SIZE = (160, 120)
FRAME = 1e-4  # percent: a preview after one ray per rank, which shows the bare outline
PERCENTS = (FRAME, 3.125, 6.25)
COMMON = ["--scene", "marschner-lobb", "--level", "6", "--size", *map(str, SIZE), "--mode", "dvr",
          "--threads", "1", "--previews", ",".join(map(str, PERCENTS))]


def read_rgb(path):
    from test_rendering import read_png
    return read_png(path).reshape(SIZE[1], SIZE[0], -1)[:, :, :3].astype(int)  # bottom row first, as the pixel order


def rendered_rays(percent, ranks):
    """Rays done at a preview: every rank renders the same number of slots (as the scripts plan)."""
    pixels = SIZE[0] * SIZE[1]
    return min(pixels, ranks * math.ceil(percent / 100 * pixels / ranks))


def explained_by_corners(preview, final, rendered, tolerance=2):
    """Per pixel: whether the preview shows the final colour of a rendered corner of its blocks."""
    height, width = final.shape[:2]
    flat = np.arange(width * height)
    is_rendered = (sparsegrid.preview_sources(width, height, rendered) == flat).reshape(height, width)
    y, x = np.mgrid[0:height, 0:width]
    explained = np.zeros((height, width), dtype=bool)
    for shift in range(max(width, height).bit_length() + 1):
        cy, cx = (y >> shift) << shift, (x >> shift) << shift
        same = np.all(np.abs(preview - final[cy, cx]) <= tolerance, axis=2)
        explained |= is_rendered[cy, cx] & same
    return explained


def check_previews(prefix, ranks):
    final = read_rgb(f"{prefix}_final.png")
    frame = read_rgb(f"{prefix}_preview_{FRAME:g}.png")
    open_pixels = explained_by_corners(frame, final, rendered_rays(FRAME, ranks))
    # The scene must meet the case: a drawn outline (bright over the dark background) and a volume
    # that covers much of the image.
    outline = ~open_pixels & (frame.min(axis=2) > 60)
    assert outline.sum() > 200, outline.sum()
    assert (np.abs(final - frame).max(axis=2) > 30).sum() > final.shape[0] * final.shape[1] // 8
    for percent in PERCENTS[1:]:
        preview = read_rgb(f"{prefix}_preview_{percent:g}.png")
        bad = np.argwhere(open_pixels & ~explained_by_corners(preview, final, rendered_rays(percent, ranks)))
        assert len(bad) == 0, (f"{ranks} rank(s), {percent} % preview: {len(bad)} pixels show a ray "
                               f"that ended otherwise than theirs, first (y, x) {bad[:8].tolist()}")


def run(command):
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr[-3000:]
    return result


@pytest.mark.parametrize("ranks", [1, 2, 3])
def test_sgrender_previews(tmp_path, ranks):
    prefix = str(tmp_path / "ml")
    run(["mpiexec", "-n", str(ranks), "/usr/bin/python3", os.path.join(SCRIPTS, "sgrender.py"),
         *COMMON, "--out", prefix])
    check_previews(prefix, ranks)


@pytest.mark.parametrize("ranks", [1, 2, 3])
def test_pvbatch_previews(tmp_path, ranks):
    prefix = str(tmp_path / "ml")
    run(["mpiexec", "-n", str(ranks), "pvbatch", os.path.join(SCRIPTS, "pvsgrender.py"), *COMMON,
         "--out", prefix])
    check_previews(prefix, ranks)


CLIENT = """
import math, sys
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
"""


@pytest.mark.parametrize("ranks", [1, 2, 3])
def test_client_server_previews(tmp_path, ranks):
    from test_paraview import pvserver
    client = tmp_path / "client.py"
    client.write_text(CLIENT)
    prefix = str(tmp_path / "ml")
    with pvserver(ranks, MPI_ENV) as (port, server):
        result = subprocess.run(["pvpython", str(client), str(port), prefix, *map(str, SIZE),
                                 ",".join(map(str, PERCENTS))], capture_output=True, text=True, timeout=240,
                                env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr[-3000:] + "\nserver:\n" + server.text[-3000:]
    assert f"RANKS {ranks}" in result.stdout
    check_previews(prefix, ranks)
