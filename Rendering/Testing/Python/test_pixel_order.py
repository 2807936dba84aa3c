"""The progressive pixel order, its distribution over ranks and previews, through the Python API."""

# ctest labels: rendering
import numpy as np
import pytest

import sparsegrid

SELECTIONS = ["constant", "linear", "tiles", "golden", "random", "default"]


def sizes():
    rng = np.random.default_rng(4)
    fixed = [(1, 1), (1, 37), (37, 1), (2, 3), (64, 64), (55, 55), (100, 75), (17, 19), (128, 8)]
    return fixed + [tuple(int(v) for v in rng.integers(1, 120, 2)) for _ in range(12)]


@pytest.mark.parametrize("width,height", sizes())
def test_order_is_a_permutation_and_ranks_partition_it(width, height):
    order = sparsegrid.pixel_order(width, height)
    assert np.array_equal(np.sort(order), np.arange(width * height))
    assert np.array_equal(order, sparsegrid.pixel_order(width, height))
    positions = np.empty_like(order)
    positions[order] = np.arange(len(order))
    for n in (1, 2, 3, 5, 8, 64, width * height + 3):
        for selection in SELECTIONS:
            owners = np.full(width * height, -1)
            for rank in range(min(n, 70)):
                mine = sparsegrid.rank_pixels(width, height, n, rank, selection)
                slots = positions[mine] // n
                assert np.array_equal(slots, np.arange(len(mine))), "one ray per slot, in order"
                assert np.all(owners[mine] == -1)
                owners[mine] = rank
            if n <= 70:
                assert np.all(owners >= 0)
                assert np.array_equal(owners, sparsegrid.pixel_owners(width, height, n, selection))


def test_first_rays_of_a_square_are_its_coarse_grids():
    order = sparsegrid.pixel_order(64, 64)
    for k in range(7):
        step = 64 >> k
        ys, xs = np.mgrid[0:64:step, 0:64:step]
        assert set(order[: 4**k]) == set((ys * 64 + xs).ravel())


def reference_preview(image, rendered):
    """Straightforward: each pixel shows the rendered corner of its smallest dyadic block."""
    height, width = image.shape[:2]
    order = sparsegrid.pixel_order(width, height)
    done = np.zeros(width * height, bool)
    done[order[:rendered]] = True
    out = np.zeros_like(image)
    for y in range(height):
        for x in range(width):
            for s in range(0, 22):
                cx, cy = (x >> s) << s, (y >> s) << s
                if done[cy * width + cx]:
                    out[y, x] = image[cy, cx]
                    break
    return out


@pytest.mark.parametrize("width,height", [(64, 64), (55, 55), (1, 20), (33, 10)])
def test_preview_equals_reference_and_rank_composite(width, height, rng):
    image = rng.random((height, width, 3))
    total = width * height
    for rendered in (1, 3, total // 40, total // 8, total // 2, total):
        for method in ("block", "interpolate"):
            full = sparsegrid.preview(image, rendered, method=method)
            if method == "block":
                assert np.array_equal(full, reference_preview(image, rendered))
            for n in (2, 5):
                parts = [sparsegrid.preview(image, rendered, nranks=n, rank=r, method=method) for r in range(n)]
                assert np.array_equal(sum(parts), full)
                # Interpolated, a rank fills exactly the pixels it renders.
                if method == "interpolate":
                    owners = sparsegrid.pixel_owners(width, height, n).reshape(height, width)
                    for r, part in enumerate(parts):
                        assert not part[owners != r].any()
        assert np.array_equal(
            sparsegrid.preview(image, rendered)[known_mask(width, height, rendered)],
            image[known_mask(width, height, rendered)],
        )
    for method in ("block", "interpolate"):
        assert np.array_equal(sparsegrid.preview(image, total, method=method), image)
        assert not sparsegrid.preview(image, 0, method=method).any()


def known_mask(width, height, rendered):
    done = np.zeros(width * height, bool)
    done[sparsegrid.pixel_order(width, height)[:rendered]] = True
    return done.reshape(height, width)


def test_bad_arguments_raise():
    with pytest.raises(ValueError, match="image size"):
        sparsegrid.pixel_order(0, 4)
    with pytest.raises(ValueError, match="unknown selection"):
        sparsegrid.rank_pixels(8, 8, 2, 0, "best")
    with pytest.raises(ValueError, match="1..1048576"):
        sparsegrid.rank_pixels(8, 8, 0, 0)
    with pytest.raises(IndexError):
        sparsegrid.rank_pixels(8, 8, 2, 2)
    with pytest.raises(ValueError, match="outside"):
        sparsegrid.preview(np.zeros((4, 4)), 17)
    with pytest.raises(ValueError, match="outside"):
        sparsegrid.preview(np.zeros((4, 4)), 17, method="block")
    with pytest.raises(ValueError, match="method must be one of interpolate, block"):
        sparsegrid.preview(np.zeros((4, 4)), 3, method="bilinear")
    with pytest.raises(ValueError, match="rank 3"):
        sparsegrid.preview(np.zeros((4, 4)), 3, nranks=2, rank=3)
    with pytest.raises(ValueError, match=r"ray_ends must be \(4, 4\)"):
        sparsegrid.preview(np.zeros((4, 4)), 3, ray_ends=np.zeros(15))
    with pytest.raises(ValueError, match="ray ends for 15 pixels"):
        sparsegrid.preview_sources(4, 4, 3, np.zeros(15))
    with pytest.raises(ValueError, match="singular"):
        sparsegrid.ray_ends(np.zeros((4, 4)), 4, 4, (-1, 1, -1, 1, -1, 1))
