"""Passes sized in time (vtkSparseGridRayCastMapper::SetPassTime) rather than in rays.

A pass with a budget casts as many rays of the order as fit, the first pass after a restart timing
a few rays first; the ranks agree on every pass's rays. Checked without absolute clocks: the first
pass of a level-14 render costs a few budgets at most in the renderer's own measured per-ray
time; the previews and the final image do not depend on the budget, the rank count or on how the
passes were cut; without a pass time the mapper follows the time the renderer allots the volume
(interactive: a fraction of a second, VTK's still renders: the whole image).

Interactive passes (under a second) begin with the proxy's rays (SetInteractiveProxy): their
previews are far closer to the final image than a few exact rays, get closer with every exact ray,
have no holes, and depend on the rays cast only; the final image is still the exact one. The
tests of exact-ray budgets turn the proxy off."""

# ctest labels: rendering mpi
import math
import subprocess
import sys

import numpy as np
import pytest

from sgtesting.images import read_png
from sgtesting.paths import SGRENDER
from sgtesting.processes import MPI_ENV
from sgtesting.rendering import last_image, scene_source
from sparsegrid.rendering import Scene

SIZE = (160, 120)


def galaxy_scene(level, size=SIZE, proxy=False):
    source = scene_source("galaxy", level)
    scene = Scene(source.GetOutputPort(), source.GetOutput(), size, "dvr")
    scene.mapper.SetNumberOfThreads(1)
    scene.mapper.SetInteractiveProxy(proxy)
    return scene


def render_until_done(scene, limit=None):
    """Renders passes until the sequence is complete (or reaches `limit` rays per rank)."""
    mapper = scene.mapper
    if limit is not None:
        mapper.SetRaysLimit(limit)
    scene.window.Render()
    while mapper.IsRefining():
        scene.window.Render()
    return last_image(mapper, *scene.window.GetSize())


@pytest.fixture(scope="module")
def level14():
    return galaxy_scene(14)


def test_first_pass_of_a_level_14_render_keeps_the_budget(level14):
    mapper, budget = level14.mapper, 0.1
    mapper.SetPassTime(budget)
    level14.window.Render()
    first = mapper.GetLastPassRays()
    assert mapper.GetLastPassBudget() == budget
    assert 0 < first < SIZE[0] * SIZE[1] // 2
    render_until_done(level14)
    assert mapper.GetFractionDone() == 1.0 and mapper.GetNumberOfPassesDone() > 2
    # The renderer's own per-ray time over the whole image: the first pass's rays cost a few
    # budgets at most (the first rays of the order spread over the image, so they are typical;
    # on a loaded machine the speed the pass measured and the mean differ by up to about 2x).
    # Casting the whole image would cost hundreds of budgets here.
    seconds_per_ray = mapper.GetRenderSeconds() / mapper.GetRays()
    assert first * seconds_per_ray <= 5 * budget, (first, seconds_per_ray)


def test_a_pass_at_the_rays_limit_keeps_the_speed_for_the_next():
    """A render at the rays limit (a screenshot of a preview) casts nothing; the pass after the
    limit is raised must still keep its budget, not cast the rest of the image at once."""
    scene = galaxy_scene(13)
    mapper, budget = scene.mapper, 0.05
    mapper.SetPassTime(budget)
    render_until_done(scene, limit=SIZE[0] * SIZE[1] // 100)
    scene.window.Render()  # at the limit: no rays
    assert mapper.GetLastPassRays() == 0
    mapper.SetRaysLimit(0)
    left = SIZE[0] * SIZE[1] - mapper.GetRays()
    scene.window.Render()
    rays = mapper.GetLastPassRays()
    # Without the kept speed the pass cast all the rays left (99 % of the image, 40 times what
    # fits in the budget here); a bound in rays, not seconds, holds on a loaded machine too.
    assert 0 < rays < left / 10 and mapper.IsRefining(), (rays, left)


def test_previews_and_final_image_do_not_depend_on_the_budget():
    scene = galaxy_scene(8)
    mapper = scene.mapper
    total = SIZE[0] * SIZE[1]
    stops = [math.ceil(p / 100 * total) for p in (0.625, 3.125, 12.5)] + [total]
    # Reference: each stop in exactly the rays asked for, no budget.
    mapper.SetPassTime(-1)
    reference, done = [], 0
    for stop in stops:
        mapper.SetRaysPerPass(stop - done)
        scene.window.Render()
        done = stop
        reference.append(last_image(mapper, *SIZE))
    assert mapper.GetLastPassBudget() == 0
    for budget in (0.002, 0.02):
        fresh = galaxy_scene(8)  # the same view, a fresh sequence
        fresh.mapper.SetPassTime(budget)
        shown = [render_until_done(fresh, stop) for stop in stops]
        assert fresh.mapper.GetLastPassBudget() == budget
        for stop, got, want in zip(stops, shown, reference):
            assert np.array_equal(got, want), (budget, stop)
    assert not np.array_equal(reference[0], reference[-1])


def test_without_a_pass_time_the_renderer_allots_the_time():
    scene = galaxy_scene(8)
    mapper, window = scene.mapper, scene.window
    window.SetDesiredUpdateRate(15.0)  # what an interactor asks while the user drags
    window.Render()
    allotted = scene.volume.GetAllocatedRenderTime()
    assert 0 < allotted < 1 and mapper.GetLastPassBudget() == allotted
    assert mapper.IsRefining()
    window.SetDesiredUpdateRate(0.0001)  # VTK's still rate: thousands of seconds, all rays
    window.Render()
    assert mapper.GetLastPassBudget() == scene.volume.GetAllocatedRenderTime() > 1000
    assert mapper.GetFractionDone() == 1.0 and not mapper.IsRefining()


def test_a_maximum_pass_time_caps_what_the_renderer_allots():
    """SetMaximumPassTime (set by a client-server GUI that keeps refining): a still render becomes
    a pass of at most that long; an interactive render's shorter allotment and an explicit pass
    time are unchanged; the final image is the same as in one pass."""
    whole = render_until_done(galaxy_scene(8))
    scene = galaxy_scene(8)
    mapper, window = scene.mapper, scene.window
    mapper.SetMaximumPassTime(0.05)
    window.SetDesiredUpdateRate(0.0001)  # a still render's thousands of seconds
    window.Render()
    assert mapper.GetLastPassBudget() == 0.05 and mapper.IsRefining()
    assert np.array_equal(render_until_done(scene), whole)
    window.SetDesiredUpdateRate(100.0)  # an interactive render's few milliseconds: below the cap
    scene.renderer.GetActiveCamera().Azimuth(5)
    window.Render()
    assert 0 < mapper.GetLastPassBudget() == scene.volume.GetAllocatedRenderTime() < 0.05
    mapper.SetPassTime(0.2)  # an explicit pass time is the user's
    scene.renderer.GetActiveCamera().Azimuth(5)
    window.Render()
    assert mapper.GetLastPassBudget() == 0.2


def test_ranks_agree_on_budgeted_passes(tmp_path):
    """sgrender.py on 1, 2 and 3 ranks with interactive passes (the proxy's first): every preview
    and the final image equal."""
    images = {}
    for ranks, pass_time in ((1, "0.5"), (2, "0.005"), (3, "0.005")):
        prefix = tmp_path / f"r{ranks}"
        command = ["mpiexec", "-n", str(ranks), sys.executable, SGRENDER, "--scene", "galaxy", "--level", "7"]
        command += ["--size", *map(str, SIZE), "--threads", "1", "--previews", "1.5625,6.25", "--out", str(prefix)]
        command += ["--pass-time", pass_time, "--stats", f"{prefix}.json"]
        result = subprocess.run(command, capture_output=True, text=True, timeout=600, env=MPI_ENV)
        assert result.returncode == 0, result.stdout + result.stderr
        names = [f"{prefix}_preview_1.5625.png", f"{prefix}_preview_6.25.png", f"{prefix}_final.png"]
        images[ranks] = [read_png(name) for name in names]
    for ranks in (2, 3):
        for one, other in zip(images[1], images[ranks]):
            assert np.array_equal(one, other), ranks


def rms(a, b):
    return float(np.sqrt(np.mean((a.astype(float) - b.astype(float)) ** 2)))


@pytest.fixture(scope="module")
def proxied_previews():
    """Level-10 previews after interactive passes: the proxy's layer and the first k exact slots."""
    stops = (1, 192, 1920, SIZE[0] * SIZE[1] // 2, SIZE[0] * SIZE[1])
    scene = galaxy_scene(10, proxy=True)
    scene.mapper.SetPassTime(0.05)
    previews = [render_until_done(scene, stop) for stop in stops]
    exact_only = galaxy_scene(10)
    exact_only.mapper.SetPassTime(0.05)
    return previews, render_until_done(exact_only, 1)


def test_interactive_passes_show_the_proxy_and_refine_to_the_exact_image(proxied_previews):
    previews, exact_only = proxied_previews
    final = previews[-1]
    assert np.array_equal(final, render_until_done(galaxy_scene(10)))  # exact, as without a proxy
    errors = [rms(preview, final) for preview in previews]
    # One exact ray interpolated shows one colour; the proxy's layer shows the picture.
    assert errors[0] < rms(exact_only, final) / 4, (errors[0], rms(exact_only, final))
    # Every exact ray replaces a proxy pixel by its final value.
    assert all(later <= earlier for earlier, later in zip(errors, errors[1:])), errors
    assert errors[-2] < errors[0] and errors[-1] == 0.0


def test_proxy_previews_have_no_holes(proxied_previews):
    previews, _ = proxied_previews
    shown, final = previews[0].reshape(-1, 4), previews[-1].reshape(-1, 4)
    covered = final[:, 3] > 25  # where the final image shows the volume
    assert covered.sum() > 1000
    assert (shown[covered, 3] > 0).all()


def test_proxy_previews_depend_on_the_rays_only(proxied_previews):
    previews, _ = proxied_previews
    scene = galaxy_scene(10, proxy=True)
    scene.mapper.SetPassTime(0.005)  # other passes, the same rays at the stops
    assert np.array_equal(render_until_done(scene, 192), previews[1])
    assert np.array_equal(render_until_done(scene, 1920), previews[2])
