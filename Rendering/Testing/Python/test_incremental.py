"""The incremental ray walker, level of detail and empty-space skipping through the renderer:
against direct evaluation, bisection on direct evaluation and the same render without skipping."""

# ctest labels: rendering
import numpy as np
import pytest

import sparsegrid
from sgtesting.rendering import camera_matrix, last_image, rays_through_box, scene_source

TABLE = np.array([[0, 0, 0, 0], [1, 0.5, 0.2, 0.0], [1, 1, 1, 1.0]])  # transparent below 0.5
BOX = [-1, 1, -1, 1, -1, 1]


def render(grid, width, height, **options):
    matrix = camera_matrix(width, height)
    return sparsegrid.render(grid, matrix, width, height, **options)


def max_difference_255(a, b):
    return float(np.abs(a - b).max() * 255)


@pytest.mark.parametrize("scene", ["marschner-lobb", "galaxy"])
def test_incremental_emission_absorption_equals_direct_at_the_same_step(scene):
    grid = sparsegrid.scene(scene, 7)
    step = 0.5 * 2.0 / 2**7
    common = dict(mode="dvr", step=step, tf_table=TABLE, unit_distance=0.1)
    direct, _, s1 = render(grid, 48, 36, evaluation="direct", **common)
    walked, _, s2 = render(grid, 48, 36, evaluation="incremental", **common)
    assert (s1["evaluation"], s2["evaluation"]) == ("direct", "incremental")
    assert max_difference_255(direct, walked) <= 1e-3


def test_iso_hits_equal_bisection_on_direct_evaluation():
    grid = sparsegrid.scene("marschner-lobb", 6)
    width, height, iso = 40, 30, 0.35
    matrix = camera_matrix(width, height)
    pixels = np.arange(0, width * height, 7)
    _, depth, _ = sparsegrid.render(
        grid, matrix, width, height, mode="iso", pixels=pixels, iso=[(iso, (1, 1, 1), 1.0)], evaluation="incremental"
    )
    checked = 0
    for p, (entry, direction, length) in zip(pixels, rays_through_box(matrix, width, height, pixels, BOX)):
        if length <= 0:
            continue

        # The first crossing by dense sampling, refined by bisection on the direct evaluator.
        # Points clamped into the box: the entry point may round to just outside (where f is 0).
        def inside(s):
            return np.clip(entry + np.atleast_1d(s)[:, None] * direction, -1.0, 1.0)

        s = np.linspace(0.0, length, 4001)
        v = grid.evaluate(inside(s)) - iso
        change = np.nonzero(np.sign(v[1:]) != np.sign(v[:-1]))[0]
        if len(change) == 0:
            assert depth.reshape(-1)[p] == 1.0, p
            continue
        lo, hi = s[change[0]], s[change[0] + 1]
        flo = v[change[0]]
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            fm = grid.evaluate(inside(mid))[0] - iso
            lo, hi, flo = (mid, hi, fm) if np.sign(fm) == np.sign(flo) else (lo, mid, flo)
        point = np.append(entry + 0.5 * (lo + hi) * direction, 1.0)
        clip = matrix @ point
        expected = 0.5 * (clip[2] / clip[3] + 1.0)
        assert depth.reshape(-1)[p] == pytest.approx(expected, abs=1e-6), p
        checked += 1
    assert checked > 20


@pytest.mark.parametrize("mode", ["dvr", "iso", "mip"])
def test_skipping_empty_space_does_not_change_the_image(mode):
    grid = sparsegrid.scene("galaxy", 8)
    options = dict(
        mode=mode,
        evaluation="incremental",
        tf_table=TABLE,
        tf_range=(0.0, 1.0),
        unit_distance=0.1,
        iso=[(0.6, (1, 0.5, 0.2), 0.8)],
        step=2.0 / 2**8,
    )
    skipped, _, _ = render(grid, 48, 36, skip_empty=True, **options)
    full, _, _ = render(grid, 48, 36, skip_empty=False, **options)
    assert skipped[..., 3].max() > 0.1, "the view must show something"
    assert max_difference_255(skipped, full) <= 1.0


@pytest.mark.parametrize("lod", ["global", "blockwise"])
def test_level_of_detail_stays_within_its_bound(lod):
    # X-ray integrates f_eps: |integral error| <= eps * length, so the intensities differ by at most
    # scale * eps * length (the derivative of 1 - exp(-x) is <= 1).
    grid = sparsegrid.scene("galaxy", 8)
    scale, eps = 1.0, 1e-3
    exact, _, _ = render(grid, 40, 30, mode="xray", xray_scale=scale, evaluation="incremental")
    coarse, _, stats = render(grid, 40, 30, mode="xray", xray_scale=scale, evaluation="incremental", eps=eps, lod=lod)
    assert 0 < stats["dropped_bound"] <= eps
    assert stats["mean_kept_subspaces"] < len(grid.subspace_levels())
    longest = 2 * np.sqrt(3.0)
    assert float(np.abs(exact - coarse).max()) <= scale * eps * longest * (1 + 1e-9)


def test_blockwise_keeps_fewer_subspaces_than_global_on_a_localized_scene():
    grid = sparsegrid.scene("galaxy", 8)
    stats = {
        lod: render(grid, 8, 6, mode="xray", evaluation="incremental", eps=1e-3, lod=lod)[2]
        for lod in ("global", "blockwise")
    }
    assert stats["blockwise"]["mean_kept_subspaces"] < stats["global"]["mean_kept_subspaces"]


def test_bad_evaluation_options_are_errors():
    grid = sparsegrid.scene("galaxy", 3)
    with pytest.raises(ValueError, match="unknown evaluation 'fast'"):
        render(grid, 4, 3, evaluation="fast")
    with pytest.raises(ValueError, match="lod must be"):
        render(grid, 4, 3, lod="local")
    with pytest.raises(ValueError, match="block level"):
        render(grid, 4, 3, evaluation="incremental", block_level=9)


def test_mapper_evaluation_properties_render_the_same_image():
    from sparsegrid.rendering import Scene

    source = scene_source("galaxy", 7)
    images = {}
    for name, evaluation, lod, skip in (
        ("direct", 1, 0, True),
        ("incremental", 2, 0, True),
        ("no skipping", 2, 0, False),
        ("global", 2, 1, True),
    ):
        scene = Scene(source.GetOutputPort(), source.GetOutput(), (40, 30), "dvr", outline=False)
        mapper = scene.mapper
        mapper.SetSampleDistance(0.5 * 2.0 / 2**7)
        mapper.SetEvaluation(evaluation)
        mapper.SetLevelOfDetail(lod)
        mapper.SetSkipEmptySpace(skip)
        assert (mapper.GetEvaluation(), mapper.GetLevelOfDetail(), mapper.GetSkipEmptySpace()) == (
            evaluation,
            lod,
            skip,
        )
        scene.window.Render()
        images[name] = last_image(mapper, 40, 30).astype(int)
    assert images["direct"][..., 3].max() > 100
    for name, image in images.items():
        assert np.abs(image - images["direct"]).max() <= 1, name
    mapper.SetEvaluation(7)  # out of range: clamped, not trusted
    assert mapper.GetEvaluation() == 2
