"""Progressive previews from partially rendered images."""

import numpy as np

from ._core import pixel_owners, preview_sources


def preview(image, rendered, nranks=1, rank=None, selection="default", ray_ends=None):
    """The preview of `image` (H, W) or (H, W, C) after the first `rendered` rays of the order.

    Only the rendered pixels of `image` are read. With `ray_ends` (H, W) from
    sparsegrid.ray_ends, a pixel only shows a ray that ended as its own would (the mapper's rule; 0
    where none is rendered yet). With `rank` given, only the pixels whose
    preview source is one of that rank's rays are filled (the rest are 0): the sum of all ranks'
    results is the full preview."""
    image = np.asarray(image)
    if image.ndim not in (2, 3):
        raise ValueError(f"image must be (H, W) or (H, W, C), got shape {image.shape}")
    height, width = image.shape[:2]
    flat = image.reshape(height * width, -1)
    if ray_ends is not None and np.shape(ray_ends) != (height, width):
        raise ValueError(f"ray_ends must be ({height}, {width}), got shape {np.shape(ray_ends)}")
    sources = preview_sources(width, height, rendered, ray_ends)
    keep = sources >= 0
    if rank is not None:
        if not 0 <= rank < nranks:
            raise ValueError(f"rank {rank} is outside 0..{nranks - 1}")
        keep &= pixel_owners(width, height, nranks, selection)[np.maximum(sources, 0)] == rank
    out = np.zeros_like(flat)
    out[keep] = flat[sources[keep]]
    return out.reshape(image.shape)
