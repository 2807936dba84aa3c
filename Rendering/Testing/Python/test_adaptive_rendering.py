"""Adaptive grids render natively (direct evaluation of the point set) as their regular embedding
renders, in every mode, and split over ranks' pixel lists as in one piece."""

# ctest labels: rendering
import numpy as np
import pytest

import sparsegrid
from sgtesting.interop import camera_matrix
from sgtesting.sgpp_grids import refined

WIDTH, HEIGHT = 80, 60
TABLE = np.array([[0.1, 0.2, 0.9, 0.0], [0.9, 0.8, 0.2, 0.6], [1.0, 0.3, 0.1, 0.9]])


@pytest.fixture(scope="module")
def adaptive():
    grid, alpha = refined(True, steps=8)
    ours = sparsegrid.from_sgpp(grid, alpha)
    assert not ours.is_regular
    return ours


def render(grid, mode, evaluation, pixels=None):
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
    )


def assert_same_picture(ours, theirs, what):
    a, b = (np.clip(np.rint(255 * x), 0, 255).astype(int) for x in (ours, theirs))
    differ = np.abs(a - b).max(axis=-1)
    assert (b[..., 3] > 0).mean() > 0.1, f"{what}: the volume fills too little of the view"
    assert differ.max() <= 1 and (differ > 0).mean() < 0.002, (
        f"{what}: {int((differ > 0).sum())} pixels differ, by up to {differ.max()}"
    )


@pytest.mark.parametrize("mode", ["dvr", "xray", "mip", "iso", "slice"])
def test_adaptive_grids_render_as_their_embedding(adaptive, mode):
    embedding = adaptive.to_regular()
    ours, _, stats = render(adaptive, mode, "auto")
    assert stats["evaluation"] == "direct"
    reference, _, _ = render(embedding, mode, "direct")
    assert_same_picture(ours, reference, f"{mode}, direct embedding")
    if mode in ("dvr", "xray"):  # exact on both paths: the embedding's walker, a second reference
        walked, _, walked_stats = render(embedding, mode, "incremental")
        assert walked_stats["evaluation"] == "incremental"
        assert_same_picture(ours, walked, f"{mode}, incremental embedding")


def test_pixels_split_over_ranks_give_the_same_image(adaptive):
    whole, depth, _ = render(adaptive, "dvr", "auto")
    order = sparsegrid.pixel_order(WIDTH, HEIGHT)
    parts = [render(adaptive, "dvr", "auto", pixels=list(order[rank::2])) for rank in range(2)]
    joined = parts[0][0] + parts[1][0]  # each rank leaves the other's pixels empty
    assert np.array_equal(joined, whole)
    assert np.array_equal(np.minimum(parts[0][1], parts[1][1]), depth)


def test_incremental_evaluation_of_an_adaptive_grid_is_refused(adaptive):
    with pytest.raises(ValueError, match=r"incremental evaluation \(the ray walker\) needs a regular sparse grid"):
        render(adaptive, "dvr", "incremental")
