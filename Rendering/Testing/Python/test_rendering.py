"""vtkSparseGridRayCastMapper: regression images, accuracy against independent references,
progressive passes, rank and thread independence."""

# ctest labels: rendering mpi
import math
import subprocess
import sys

import numpy as np
import pytest

import sparsegrid
from sgtesting.images import read_png
from sgtesting.paths import SGRENDER, shared_data
from sgtesting.processes import MPI_ENV
from sgtesting.rendering import (
    camera_matrix,
    interpolated_preview,
    last_image,
    premultiplied,
    rays_through_box,
    scene_ray_ends,
    scene_source,
)
from sgtesting.vtk_errors import VTKErrors
from sparsegrid.rendering import Scene


def ct_head_source(level):
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader

    reader = vtkXMLImageDataReader()
    reader.SetFileName(shared_data("ct_head_64x64x93.vti"))
    convert = sparsegrid.vtkImageDataToSparseGrid()
    convert.SetInputConnection(reader.GetOutputPort())
    convert.SetLevel(level)
    convert.Update()
    return convert


@pytest.mark.parametrize(
    "scene_name,level,mode",
    [("galaxy", 7, "dvr"), ("marschner-lobb", 7, "xray"), ("orbital", 7, "mip"), ("marschner-lobb", 7, "iso")],
)
def test_render_modes_match_baselines(scene_name, level, mode, baselines):
    source = scene_source(scene_name, level)
    scene = Scene(source.GetOutputPort(), source.GetOutput(), (160, 120), mode)
    scene.window.Render()
    assert scene.mapper.GetFractionDone() == 1.0
    baselines.assert_window_matches(scene.window, f"{scene_name}_{mode}")


def test_ct_head_matches_baseline(baselines):
    source = ct_head_source(8)
    scene = Scene(source.GetOutputPort(), source.GetOutput(), (150, 150), "dvr")
    scene.renderer.GetActiveCamera().Elevation(-80)
    scene.renderer.GetActiveCamera().OrthogonalizeViewUp()
    scene.renderer.ResetCameraClippingRange()
    scene.window.Render()
    baselines.assert_window_matches(scene.window, "ct_head")


def test_preview_after_6_25_percent_matches_baseline(baselines):
    source = scene_source("galaxy", 7)
    preview = Scene(source.GetOutputPort(), source.GetOutput(), (160, 120), "dvr")
    preview.mapper.SetRaysPerPass(math.ceil(0.0625 * 160 * 120))
    preview.window.Render()
    assert preview.mapper.GetFractionDone() == pytest.approx(0.0625, abs=1e-4)
    baselines.assert_window_matches(preview.window, "preview_6_25")


def test_odd_window_size_matches_baseline(baselines):
    source = scene_source("galaxy", 7)
    odd = Scene(source.GetOutputPort(), source.GetOutput(), (301, 199), "mip")
    odd.window.Render()
    baselines.assert_window_matches(odd.window, "301x199")


def test_camera_inside_the_volume_without_outline_matches_baseline(baselines):
    source = scene_source("galaxy", 7)
    inside = Scene(source.GetOutputPort(), source.GetOutput(), (160, 120), "dvr", outline=False)
    camera = inside.renderer.GetActiveCamera()
    camera.SetPosition(0.1, -0.2, 0.05)
    camera.SetFocalPoint(0.0, 1.0, 0.0)
    camera.SetViewUp(0, 0, 1)
    camera.SetViewAngle(70)
    camera.SetClippingRange(0.01, 10)
    inside.window.Render()
    baselines.assert_window_matches(inside.window, "camera_inside")


@pytest.mark.parametrize("evaluation", ["direct", "incremental"])
@pytest.mark.parametrize("parallel", [False, True])
def test_xray_equals_an_independent_quadrature(parallel, evaluation):
    from scipy.integrate import quad

    grid = sparsegrid.scene("marschner-lobb", 6)
    width, height = 40, 30
    matrix = camera_matrix(width, height, parallel)
    pixels = np.array([p for p in range(0, width * height, 37)])
    scale = 0.5
    # The direct path is exact only when its step resolves the finest planes.
    step = 2.0 / 2**grid.level if evaluation == "direct" else 0.0
    rgba, _, stats = sparsegrid.render(
        grid, matrix, width, height, mode="xray", xray_scale=scale, pixels=pixels, evaluation=evaluation, step=step
    )
    assert stats["evaluation"] == evaluation
    bounds = [v for pair in grid.bounds for v in pair]
    checked = 0
    for p, (entry, direction, length) in zip(pixels, rays_through_box(matrix, width, height, pixels, bounds)):
        intensity = float(rgba.reshape(-1, 4)[p, 0])
        if length <= 0:
            assert intensity == 0.0
            continue

        def f(s):
            return grid.evaluate((entry + s * direction).reshape(1, 3))[0]

        # The interpolant has kinks on the planes x_k = lo + m (hi - lo) 2^-level: tell quad.
        kinks = []
        for axis in range(3):
            lo, hi = grid.bounds[axis]
            if direction[axis] != 0:
                for m in range(2**grid.level + 1):
                    s = (lo + m * (hi - lo) / 2**grid.level - entry[axis]) / direction[axis]
                    if 0 < s < length:
                        kinks.append(s)
        reference, _ = quad(f, 0.0, length, epsabs=0, epsrel=1e-12, limit=5000, points=sorted(kinks))
        if reference <= 0:  # negative overshoot of the interpolant: no X-ray absorption
            assert intensity == 0.0
            continue
        measured = -math.log1p(-intensity) / scale
        assert measured == pytest.approx(reference, rel=1e-6), (p, measured, reference)
        checked += 1
    assert checked > 10


def brute_force_dvr(grid, matrix, width, height, step, lo, hi, table, unit_distance):
    """Emission-absorption written plainly: every ray sampled at the midpoints of steps of `step`
    from its box entry, transfer function by linear interpolation of colours and of the entries'
    opacities corrected to the step, no early termination."""
    bounds = [v for pair in grid.bounds for v in pair]
    image = np.zeros((height * width, 4))
    xs = np.linspace(lo, hi, len(table))
    for p, (entry, direction, length) in enumerate(
        rays_through_box(matrix, width, height, range(width * height), bounds)
    ):
        n = int(math.ceil(length / step))
        if n == 0:
            continue
        s = np.minimum(length, (np.arange(n) + 0.5) * step)
        values = grid.evaluate(entry + s[:, None] * direction)
        rgb = np.stack([np.interp(values, xs, table[:, c]) for c in range(3)], axis=1)
        corrected = 1 - (1 - np.clip(table[:, 3], 0, 1)) ** (step / unit_distance)
        a = np.interp(values, xs, corrected)
        transmittance = np.concatenate([[1.0], np.cumprod(1 - a)[:-1]])
        image[p, :3] = np.sum((transmittance * a)[:, None] * rgb, axis=0)
        image[p, 3] = 1 - np.prod(1 - a)
    return image.reshape(height, width, 4)


def test_emission_absorption_equals_a_brute_force_reference():
    grid = sparsegrid.scene("galaxy", 6)
    width, height = 48, 36
    matrix = camera_matrix(width, height)
    table = np.array([[0, 0, 0, 0], [0.2, 0.4, 1.0, 0.05], [1.0, 0.8, 0.3, 0.6], [1, 1, 1, 0.9]])
    step = 0.02
    rgba, _, _ = sparsegrid.render(
        grid, matrix, width, height, mode="dvr", step=step, tf_range=(0.0, 1.0), tf_table=table, unit_distance=0.1
    )
    reference = brute_force_dvr(grid, matrix, width, height, step, 0.0, 1.0, table, 0.1)
    close = np.all(np.abs(rgba - reference) <= 1 / 255, axis=2)
    assert close.mean() >= 0.99, close.mean()
    assert reference[..., 3].max() > 0.3  # the image is not empty


def test_progressive_passes_previews_and_restart():
    source = scene_source("orbital", 6)
    width, height = 96, 64
    scene = Scene(source.GetOutputPort(), source.GetOutput(), (width, height), "dvr")
    mapper = scene.mapper
    total = width * height
    fractions, refining, shown = [], [], {}
    checkpoints = [math.ceil(p / 100 * total) for p in (0.625, 3.125, 6.25)]
    done = 0
    for target in checkpoints + [total]:
        mapper.SetRaysPerPass(target - done)
        scene.window.Render()
        done = target
        fractions.append(mapper.GetFractionDone())
        refining.append(mapper.IsRefining())
        shown[target] = last_image(mapper, width, height)
    assert fractions == sorted(fractions) and fractions[-1] == 1.0
    assert refining == [True, True, True, False]
    assert mapper.GetNumberOfPassesDone() == 4
    final = shown[total]
    # Previews take only rays that ended as their own pixel's would: the outline stops some, and
    # those outside the box's silhouette miss the volume.
    ends = scene_ray_ends(scene, source.GetOutput(), width, height)
    assert {0, 1, 2} <= set(np.unique(ends))
    for k in checkpoints:
        expected, valid = interpolated_preview(final, k, ends)
        got = premultiplied(shown[k])
        assert np.abs(got - expected)[valid].max() <= 2 / 255, k
        assert not got[~valid].any(), k
    # The rule matters: interpolating between all rays alike would show other colours.
    unruled = [np.abs(premultiplied(shown[k]) - interpolated_preview(final, k)[0]).max() for k in checkpoints]
    assert max(unruled) > 20 / 255
    # More Render() calls change nothing once done; a camera change restarts.
    mapper.SetRaysPerPass(checkpoints[0])
    scene.window.Render()
    assert mapper.GetFractionDone() == 1.0
    scene.renderer.GetActiveCamera().Azimuth(15)
    scene.window.Render()
    assert mapper.GetFractionDone() == pytest.approx(checkpoints[0] / total)
    assert mapper.GetNumberOfPassesDone() == 1


def test_thread_count_does_not_change_the_image():
    grid = sparsegrid.scene("galaxy", 6)
    matrix = camera_matrix(64, 48)
    table = np.array([[0, 0, 0, 0], [1, 0.5, 0.2, 0.5]])
    images = [
        sparsegrid.render(grid, matrix, 64, 48, tf_table=table, unit_distance=0.1, threads=t)[0] for t in (1, 2, 3)
    ]
    assert np.array_equal(images[0], images[1]) and np.array_equal(images[0], images[2])


@pytest.mark.parametrize("evaluation", ["direct", "incremental"])
def test_the_order_of_the_pixel_list_does_not_change_a_pixel(evaluation):
    # The caster casts each thread's rays in an order of its own (neighbours after each other).
    grid = sparsegrid.scene("galaxy", 6)
    matrix = camera_matrix(64, 48)
    table = np.array([[0, 0, 0, 0], [1, 0.5, 0.2, 0.5]])
    listed = sparsegrid.pixel_order(64, 48)[:1500]
    shuffled = np.random.default_rng(4).permutation(listed)
    images = [
        sparsegrid.render(
            grid, matrix, 64, 48, pixels=p, tf_table=table, unit_distance=0.1, evaluation=evaluation, threads=2
        )[0]
        for p in (listed, shuffled)
    ]
    assert np.array_equal(images[0], images[1]) and images[0].any()


def test_mapper_errors_are_reported_not_crashes():
    from vtkmodules.vtkCommonDataModel import vtkImageData

    source = scene_source("hdr", 4)
    scene = Scene(source.GetOutputPort(), source.GetOutput(), (32, 32))
    errors = VTKErrors(scene.mapper)
    assert not scene.mapper.SetRenderModeByName("phong")
    assert "unknown render mode 'phong'" in errors.text()
    empty = vtkImageData()
    empty.SetDimensions(4, 4, 4)
    scene.mapper.SetInputData(empty)
    scene.window.Render()
    assert "carries no sparse grid" in errors.text()


def run_sgrender(ranks, out, *extra):
    result = subprocess.run(
        [
            "mpiexec",
            "-n",
            str(ranks),
            sys.executable,
            SGRENDER,
            "--scene",
            "galaxy",
            "--level",
            "6",
            "--size",
            "90",
            "61",
            "--out",
            str(out),
            "--threads",
            "1",
            "--stats",
            str(out) + ".json",
            *extra,
        ],
        capture_output=True,
        text=True,
        timeout=300,
        env=MPI_ENV,
    )
    assert result.returncode == 0, result.stdout + result.stderr
    return result


def test_one_two_and_three_ranks_render_identical_images(tmp_path):
    import json

    images = {}
    for ranks in (1, 2, 3):
        run_sgrender(ranks, tmp_path / f"r{ranks}", "--previews", "6.25")
        images[ranks] = read_png(tmp_path / f"r{ranks}_final.png")
        stats = json.loads((tmp_path / f"r{ranks}.json").read_text())
        assert len(stats["ranks"]) == ranks
        assert sum(r["rays"] for r in stats["ranks"]) == 90 * 61
        assert all(r["rays"] > 0 and r["samples"] > 0 for r in stats["ranks"])
        assert 0 < stats["load_balance"] <= 1
    assert np.array_equal(images[1], images[2]) and np.array_equal(images[1], images[3])
    assert images[1].max() > 50


def test_sgrender_rejects_bad_arguments(tmp_path):
    for bad in (["--size", "0", "10"], ["--previews", "150"], ["--mode", "phong"], ["--scene", "teapot"]):
        result = subprocess.run(
            [sys.executable, SGRENDER, "--out", str(tmp_path / "x"), *bad], capture_output=True, text=True, timeout=120
        )
        assert result.returncode != 0 and "error" in result.stderr, bad
    missing = subprocess.run(
        [sys.executable, SGRENDER, "--file", str(tmp_path / "none.sgrid"), "--out", str(tmp_path / "x")],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert missing.returncode == 1 and "cannot load" in missing.stderr
    assert not list(tmp_path.glob("x*"))


def test_sgrender_renders_sgpp_and_tasmanian_files_as_the_same_grid(tmp_path):
    grid = sparsegrid.scene("galaxy", 6)
    grid.save(str(tmp_path / "g.sgrid"))
    sparsegrid.write_sgpp(grid, tmp_path / "g.grid", tmp_path / "surpluses.txt")
    sparsegrid.write_tasmanian(grid, tmp_path / "g.tsg", binary=True)
    images = {}
    for name, source in (
        ("sgrid", ["g.sgrid"]),
        ("sgpp", ["g.grid", "--surplus-file", "surpluses.txt"]),
        ("tasmanian", ["g.tsg"]),
    ):
        result = subprocess.run(
            [sys.executable, SGRENDER, "--size", "90", "61", "--out", name, "--file", *source],
            capture_output=True,
            text=True,
            timeout=120,
            cwd=tmp_path,
        )
        assert result.returncode == 0, result.stdout + result.stderr
        images[name] = read_png(tmp_path / f"{name}_final.png")
    assert images["sgrid"].std() > 5
    assert np.array_equal(images["sgpp"], images["sgrid"]) and np.array_equal(images["tasmanian"], images["sgrid"])
    missing = subprocess.run(
        [sys.executable, SGRENDER, "--file", "g.grid", "--out", "x"],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert missing.returncode == 1 and "cannot open 'g.alpha'" in missing.stderr  # the default surplus file


def test_interrupt_stops_refinement_until_a_restart():
    source = scene_source("galaxy", 5)
    scene = Scene(source.GetOutputPort(), source.GetOutput(), (64, 48), "dvr")
    scene.mapper.SetRaysPerPass(300)
    scene.window.Render()
    first = scene.mapper.GetFractionDone()
    assert scene.mapper.IsRefining()
    scene.mapper.Interrupt()
    assert not scene.mapper.IsRefining()
    scene.window.Render()
    assert scene.mapper.GetFractionDone() == first
    scene.renderer.GetActiveCamera().Elevation(5)
    scene.window.Render()
    assert scene.mapper.GetFractionDone() == first  # restarted, then one pass of 300 rays
    assert scene.mapper.IsRefining()
    scene.window.Render()
    assert scene.mapper.GetFractionDone() == pytest.approx(2 * first)


def test_data_away_from_the_origin_and_parallel_projection():
    source = scene_source("orbital", 6)
    images = []
    for offset in ((0.0, 0.0, 0.0), (1000.0, -250.0, 40.0)):
        scene = Scene(source.GetOutputPort(), source.GetOutput(), (80, 60), "mip", outline=False)
        scene.volume.SetPosition(*offset)
        camera = scene.renderer.GetActiveCamera()
        camera.SetPosition(*(np.array(camera.GetPosition()) + offset))
        camera.SetFocalPoint(*(np.array(camera.GetFocalPoint()) + offset))
        scene.renderer.ResetCameraClippingRange()
        scene.window.Render()
        images.append(last_image(scene.mapper, 80, 60))
    # Rounding of the shifted coordinates may move a colour by one level, never more.
    assert np.abs(images[0].astype(int) - images[1].astype(int)).max() <= 1
    assert images[0][..., 3].max() > 200
    parallel = Scene(source.GetOutputPort(), source.GetOutput(), (80, 60), "mip", outline=False)
    parallel.renderer.GetActiveCamera().ParallelProjectionOn()
    parallel.renderer.ResetCamera()
    parallel.window.Render()
    image = last_image(parallel.mapper, 80, 60)
    assert image[..., 3].max() > 200 and (image[..., 3] == 0).mean() > 0.3
