"""Progressive previews without artefacts where geometry (the outline) meets the volume.

The outline stops the rays that meet it inside the volume, and rays outside the box's silhouette
miss the volume. A preview pixel is interpolated only between rendered rays that ended as its own
ray would (sparsegrid.ray_ends), blended over its own frame, or shows the frame while there is none.
Copying a stopped ray over the background showed black dashes along the box's hidden edges.

The displayed previews of the VTK mapper are checked pixel for pixel against that rule, rebuilt in
numpy from the final rays, the bare frame and the camera; sgrender.py, pvbatch and client-server
then show the same previews on 1, 2 and 3 ranks (sgrender's equal the checked ones)."""

# ctest labels: rendering paraview mpi
import math
import pathlib
import subprocess

import numpy as np

from sgtesting.images import read_png
from sgtesting.paths import PVSGRENDER, PYTHON, SGRENDER
from sgtesting.processes import MPI_ENV, pvserver
from sgtesting.rendering import interpolated_preview, last_image, scene_ray_ends, scene_source
from sparsegrid.rendering import Scene

SIZE = (160, 120)
PERCENTS = (3.125, 6.25)
COMMON = [
    "--scene",
    "marschner-lobb",
    "--level",
    "6",
    "--size",
    *map(str, SIZE),
    "--mode",
    "dvr",
    "--threads",
    "1",
    "--previews",
    ",".join(map(str, PERCENTS)),
    "--no-proxy",  # the previews of exact rays, whose rule is checked here
]


def read_rgb(path):
    """A PNG as (H, W, 3) ints, bottom row first (as the pixel order and the mapper count rows)."""
    return read_png(path).reshape(SIZE[1], SIZE[0], -1)[:, :, :3].astype(int)


def rendered_rays(percent, ranks):
    """Rays done at a preview: every rank renders the same number of slots (as the scripts plan)."""
    pixels = SIZE[0] * SIZE[1]
    return min(pixels, ranks * math.ceil(percent / 100 * pixels / ranks))


def expected_preview(rays, frame, rendered, ends=None):
    """Each pixel: its preview, interpolated between the rendered rays (those that end as its own
    with `ends`), blended over the pixel's own frame; the frame where nothing stands in yet."""
    colours, valid = interpolated_preview(rays, rendered, ends)
    colours = colours.reshape(-1, 4) * valid.reshape(-1, 1)
    flat_frame = frame.reshape(-1, 3).astype(float)
    blended = colours[:, :3] * 255.0 + (1.0 - colours[:, 3:4]) * flat_frame
    return blended.reshape(frame.shape)


def checked_vtk_previews():
    """The VTK mapper's displayed previews of the test scene, each checked pixel for pixel against
    the rule; (H, W, 3) arrays, bottom row first."""
    source = scene_source("marschner-lobb", 6)
    width, height = SIZE
    scene = Scene(source.GetOutputPort(), source.GetOutput(), SIZE, "dvr")
    scene.mapper.SetNumberOfThreads(1)
    ends = scene_ray_ends(scene, source.GetOutput(), width, height).ravel()
    scene.volume.VisibilityOff()
    scene.window.Render()
    frame = scene.screenshot()[::-1].astype(int)  # the bare frame: background and outline
    scene.volume.VisibilityOn()
    # The case is there: rays that cross, rays stopped by the outline, rays that miss.
    assert min(np.count_nonzero(ends == e) for e in (0, 1, 2)) > 100

    previews, done = {}, 0
    for percent in PERCENTS + (100.0,):
        k = rendered_rays(percent, 1)
        scene.mapper.SetRaysPerPass(k - done)
        scene.window.Render()
        done = k
        previews[percent] = scene.screenshot()[::-1].astype(int)
    rays = last_image(scene.mapper, width, height)  # every pixel's own ray, straight RGBA8
    for percent in PERCENTS:
        k = rendered_rays(percent, 1)
        error = np.abs(previews[percent] - expected_preview(rays, frame, k, ends)).max(axis=2)
        bad = np.argwhere(error > 2)
        assert len(bad) == 0, f"{percent} %: {len(bad)} pixels off the rule, first (y, x) {bad[:8].tolist()}"
        # The rule matters here: interpolating between all rays alike would differ at many pixels.
        plain = expected_preview(rays, frame, k)
        assert (np.abs(previews[percent] - plain).max(axis=2) > 20).sum() > 20
    return [previews[p] for p in PERCENTS]


def test_vtk_previews_show_only_rays_that_end_as_their_own():
    checked_vtk_previews()


def run(command):
    result = subprocess.run(command, capture_output=True, text=True, timeout=300, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr[-3000:]
    return result


def images(prefix):
    return [read_rgb(f"{prefix}_preview_{p:g}.png") for p in PERCENTS] + [read_rgb(f"{prefix}_final.png")]


def assert_rank_independent(render, tmp_path):
    """render(ranks, prefix) for 1, 2 and 3 ranks: every preview and the final image bit-identical."""
    results = {}
    for ranks in (1, 2, 3):
        prefix = str(tmp_path / f"r{ranks}")
        render(ranks, prefix)
        results[ranks] = images(prefix)
    for ranks in (2, 3):
        for name, a, b in zip([f"{p} %" for p in PERCENTS] + ["final"], results[1], results[ranks]):
            differ = int((a != b).any(axis=-1).sum())
            assert differ == 0, f"{ranks} ranks: {differ} pixels of the {name} image differ from 1 rank"
    return results[1]


def test_sgrender_previews_are_the_checked_ones_on_any_rank_count(tmp_path):
    def render(ranks, prefix):
        run(["mpiexec", "-n", str(ranks), PYTHON, SGRENDER, *COMMON, "--out", prefix])

    one_rank = assert_rank_independent(render, tmp_path)
    # The same scene rendered in-process, its previews checked pixel for pixel.
    checked = checked_vtk_previews()
    for k in range(len(PERCENTS)):
        assert np.array_equal(one_rank[k], checked[k]), PERCENTS[k]


def test_pvbatch_previews_do_not_depend_on_the_rank_count(tmp_path):
    def render(ranks, prefix):
        run(["mpiexec", "-n", str(ranks), "pvbatch", PVSGRENDER, *COMMON, "--out", prefix])

    assert_rank_independent(render, tmp_path)


def test_client_server_previews_do_not_depend_on_the_rank_count(tmp_path):
    client = pathlib.Path(__file__).parent / "scripts" / "previews_client.py"

    def render(ranks, prefix):
        with pvserver(ranks, MPI_ENV) as (port, server):
            result = subprocess.run(
                ["pvpython", str(client), str(port), prefix, *map(str, SIZE), ",".join(map(str, PERCENTS))],
                capture_output=True,
                text=True,
                timeout=240,
                env=MPI_ENV,
            )
        assert result.returncode == 0, result.stdout + result.stderr[-3000:] + "\nserver:\n" + server.text[-3000:]
        assert f"RANKS {ranks}" in result.stdout

    first = assert_rank_independent(render, tmp_path)
    assert first[-1].std() > 5  # the volume and outline are there
