"""Adaptive grids render natively (direct evaluation of the point set, and the incremental walker
on it) as their regular embedding renders, in every mode, and split over ranks' pixel lists as in
one piece; empty-space skipping and level of detail keep their guarantees on them; sgrender renders
an adaptive .sgrid file on 1 and 2 ranks as it renders the embedding's file."""

# ctest labels: rendering mpi
import subprocess
import sys

import numpy as np
import pytest

import sparsegrid
from sgtesting.images import read_png
from sgtesting.interop import camera_matrix
from sgtesting.paths import SGRENDER
from sgtesting.processes import MPI_ENV
from sgtesting.sgpp_grids import refined

WIDTH, HEIGHT = 80, 60
XRAY_SCALE = 1.0
TABLE = np.array([[0.1, 0.2, 0.9, 0.0], [0.9, 0.8, 0.2, 0.6], [1.0, 0.3, 0.1, 0.9]])


@pytest.fixture(scope="module")
def adaptive():
    grid, alpha = refined(True, steps=8)
    ours = sparsegrid.from_sgpp(grid, alpha)
    assert not ours.is_regular
    return ours


def render(grid, mode, evaluation, pixels=None, **options):
    values = grid.nodal_values()
    lo, hi = float(values.min()), float(values.max())
    box = min(b - a for a, b in grid.bounds)
    return sparsegrid.render(
        grid,
        camera_matrix(grid.bounds, WIDTH, HEIGHT),
        WIDTH,
        HEIGHT,
        mode=mode,
        tf_range=(lo, hi),
        tf_table=TABLE,
        unit_distance=box / 8,
        step=box / 200,
        iso=[(lo + 0.4 * (hi - lo), (0.9, 0.6, 0.2), 0.8)],
        shade=mode == "iso",
        evaluation=evaluation,
        pixels=pixels,
        slice=((0.4, 0.5, 0.5), (1.0, 0.5, 0.2)),
        xray_scale=XRAY_SCALE,
        **options,
    )


def assert_same_picture(ours, theirs, what):
    a, b = (np.clip(np.rint(255 * x), 0, 255).astype(int) for x in (ours, theirs))
    differ = np.abs(a - b).max(axis=-1)
    assert (b[..., 3] > 0).mean() > 0.1, f"{what}: the volume fills too little of the view"
    assert differ.max() <= 1 and (differ > 0).mean() < 0.002, (
        f"{what}: {int((differ > 0).sum())} pixels differ, by up to {differ.max()}"
    )


@pytest.mark.parametrize("mode", sparsegrid.RENDER_MODES)
def test_adaptive_grids_render_as_their_embedding(adaptive, mode):
    embedding = adaptive.to_regular()
    reference, _, _ = render(embedding, mode, "direct")
    ours, _, stats = render(adaptive, mode, "direct")
    assert stats["evaluation"] == "direct"
    assert_same_picture(ours, reference, f"{mode}, direct")
    if mode != "slice":  # the walker on the point set against the walker on the embedding
        walked, _, walked_stats = render(adaptive, mode, "incremental")
        assert walked_stats["evaluation"] == "incremental"
        theirs, _, _ = render(embedding, mode, "incremental")
        assert_same_picture(walked, theirs, f"{mode}, incremental")
        if mode in ("dvr", "xray"):  # exact on both paths: direct evaluation, a second reference
            assert_same_picture(walked, reference, f"{mode}, incremental against direct")


def test_pixels_split_over_ranks_give_the_same_image(adaptive):
    whole, depth, _ = render(adaptive, "dvr", "auto")
    order = sparsegrid.pixel_order(WIDTH, HEIGHT)
    parts = [render(adaptive, "dvr", "auto", pixels=list(order[rank::2])) for rank in range(2)]
    joined = parts[0][0] + parts[1][0]  # each rank leaves the other's pixels empty
    assert np.array_equal(joined, whole)
    assert np.array_equal(np.minimum(parts[0][1], parts[1][1]), depth)


@pytest.mark.parametrize("mode", ["dvr", "iso", "mip"])
def test_skipping_empty_space_of_an_adaptive_grid_does_not_change_the_image(adaptive, mode):
    skipped, _, _ = render(adaptive, mode, "incremental", skip_empty=True)
    full, _, _ = render(adaptive, mode, "incremental", skip_empty=False)
    assert float(np.abs(skipped - full).max() * 255) <= 1.0


@pytest.mark.parametrize("lod", ["global", "blockwise"])
def test_level_of_detail_on_an_adaptive_grid_stays_within_its_bound(adaptive, lod):
    # X-ray integrates f_eps: the intensities differ by at most scale * eps * the longest ray.
    exact, _, _ = render(adaptive, "xray", "incremental")
    largest = np.asarray(adaptive.subspace_max_abs())
    eps = 1.5 * float(largest[largest > 0].min())  # room to drop at least one subspace
    coarse, _, stats = render(adaptive, "xray", "incremental", eps=eps, lod=lod)
    assert 0 < stats["dropped_bound"] <= eps
    assert stats["mean_kept_subspaces"] < len(adaptive.subspace_levels())
    longest = np.linalg.norm([b - a for a, b in adaptive.bounds])
    assert float(np.abs(exact - coarse).max()) <= XRAY_SCALE * eps * longest * (1 + 1e-9)


def sgrender(ranks, path, out, mode, *extra):
    command = [sys.executable, str(SGRENDER), "--file", str(path), "--size", "48", "36", "--mode", mode]
    command += ["--out", str(out), *extra]
    if ranks > 1:
        command = ["mpiexec", "-n", str(ranks), *command]
    result = subprocess.run(command, capture_output=True, text=True, timeout=180, env=MPI_ENV)
    assert result.returncode == 0, result.stdout + result.stderr[-3000:]
    return read_png(f"{out}_final.png").reshape(36, 48, -1)


@pytest.mark.parametrize("mode", sparsegrid.RENDER_MODES)
def test_sgrender_renders_an_adaptive_file_on_one_and_two_ranks_as_its_embedding(adaptive, mode, tmp_path):
    adaptive.save(str(tmp_path / "adaptive.sgrid"))
    adaptive.to_regular().save(str(tmp_path / "embedding.sgrid"))
    one = sgrender(1, tmp_path / "adaptive.sgrid", tmp_path / "one", mode)
    two = sgrender(2, tmp_path / "adaptive.sgrid", tmp_path / "two", mode)
    assert np.array_equal(one, two)
    embedding = sgrender(1, tmp_path / "embedding.sgrid", tmp_path / "embedding", mode)
    differ = np.abs(one.astype(int) - embedding.astype(int)).max(axis=-1)
    assert differ.max() <= 1 and (differ > 0).mean() < 0.002, f"{int((differ > 0).sum())} pixels differ"
    assert one[..., :3].std() > 5  # a picture, not a blank
