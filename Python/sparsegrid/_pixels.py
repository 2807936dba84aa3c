"""Progressive previews from partially rendered images."""

import numpy as np

from ._core import pixel_order, pixel_owners, preview_sources, reconstruct

PREVIEW_METHODS = ("interpolate", "block")


def preview(image, rendered, nranks=1, rank=None, selection="default", ray_ends=None, method="interpolate"):
    """The preview of `image` (H, W) or (H, W, C) after the first `rendered` rays of the order.

    Only the rendered pixels of `image` are read. method "interpolate" (the renderer's previews)
    fills the other pixels by pull-push interpolation between the rendered ones (computed in
    float32; integer images are rounded);
    "block" shows at each pixel the rendered corner of its finest rendered block. With `ray_ends`
    (H, W) from sparsegrid.ray_ends, a pixel only takes rays that ended as its own would (the
    mapper's rule; 0 where none is rendered yet). With `rank` given, only the pixels that rank
    draws are filled (the rest are 0), and the sum of all ranks' results is the full preview:
    interpolated, a rank draws the pixels it owns; as blocks, those whose source ray it owns."""
    image = np.asarray(image)
    if image.ndim not in (2, 3):
        raise ValueError(f"image must be (H, W) or (H, W, C), got shape {image.shape}")
    if method not in PREVIEW_METHODS:
        raise ValueError(f"method must be one of {', '.join(PREVIEW_METHODS)}, got {method!r}")
    height, width = image.shape[:2]
    if ray_ends is not None and np.shape(ray_ends) != (height, width):
        raise ValueError(f"ray_ends must be ({height}, {width}), got shape {np.shape(ray_ends)}")
    if rank is not None and not 0 <= rank < nranks:
        raise ValueError(f"rank {rank} is outside 0..{nranks - 1}")
    if not 0 <= rendered <= width * height:
        raise ValueError(f"rendered ray count {rendered} is outside [0, {width * height}]")
    if method == "block":
        sources = preview_sources(width, height, rendered, ray_ends)
        flat = image.reshape(height * width, -1)
    else:
        known = np.zeros(height * width, bool)
        known[pixel_order(width, height)[:rendered]] = True
        filled, valid = reconstruct(image, known.reshape(height, width), ray_ends)
        flat = filled.reshape(height * width, -1)
        if np.issubdtype(image.dtype, np.integer):
            flat = np.rint(flat)  # as the renderer quantizes
        flat = flat.astype(image.dtype)
        flat[known] = image.reshape(height * width, -1)[known]  # exactly, in the image's precision
        sources = np.where(valid.ravel(), np.arange(width * height), -1)
    keep = sources >= 0
    if rank is not None:
        keep &= pixel_owners(width, height, nranks, selection)[np.maximum(sources, 0)] == rank
    out = np.zeros(flat.shape, flat.dtype)
    out[keep] = flat[sources[keep]]
    return out.reshape(image.shape)
