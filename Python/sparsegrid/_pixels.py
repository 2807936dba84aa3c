"""Progressive previews from partially rendered images."""
import numpy as np

from ._core import pixel_owners, preview_sources


def preview(image, rendered, nranks=1, rank=None, selection="default", depth_limit=None):
    """The preview of `image` (H, W) or (H, W, C) after the first `rendered` rays of the order.

    Only the rendered pixels of `image` are read. With `depth_limit` (H, W), the depth at which
    geometry stops each pixel's ray (1: none), a pixel only shows a ray that ended as its own would
    (the mapper's rule; 0 where none is rendered yet). With `rank` given, only the pixels whose
    preview source is one of that rank's rays are filled (the rest are 0): the sum of all ranks'
    results is the full preview."""
    image = np.asarray(image)
    if image.ndim not in (2, 3):
        raise ValueError(f"image must be (H, W) or (H, W, C), got shape {image.shape}")
    height, width = image.shape[:2]
    flat = image.reshape(height * width, -1)
    if depth_limit is not None and np.shape(depth_limit) != (height, width):
        raise ValueError(f"depth_limit must be ({height}, {width}), got shape {np.shape(depth_limit)}")
    sources = preview_sources(width, height, rendered, depth_limit)
    keep = sources >= 0
    if rank is not None:
        if not 0 <= rank < nranks:
            raise ValueError(f"rank {rank} is outside 0..{nranks - 1}")
        keep &= pixel_owners(width, height, nranks, selection)[np.maximum(sources, 0)] == rank
    out = np.zeros_like(flat)
    out[keep] = flat[sources[keep]]
    return out.reshape(image.shape)
