"""The renderer's tests' view of a scene: a fixed camera, rays through the box, built-in scene
sources, and the images and ray ends of a sparsegrid.rendering.Scene."""

import numpy as np

import sparsegrid


def camera_matrix(width, height, parallel=False):
    """The view-projection matrix of a fixed camera looking at the [-1, 1]^3 box of the built-in
    scenes from the front, slightly from above."""
    from vtkmodules.vtkRenderingCore import vtkCamera

    camera = vtkCamera()
    camera.SetPosition(0.3, -3.5, 1.2)
    camera.SetFocalPoint(0.05, 0.0, 0.1)
    camera.SetViewUp(0, 0, 1)
    camera.SetClippingRange(1.0, 8.0)
    if parallel:
        camera.ParallelProjectionOn()
        camera.SetParallelScale(1.3)
    m = camera.GetCompositeProjectionTransformMatrix(width / height, -1, 1)
    return np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])


def rays_through_box(matrix, width, height, pixels, bounds):
    """Entry point, direction (unit) and length inside the box of each pixel's ray."""
    inverse = np.linalg.inv(matrix)
    result = []
    for p in pixels:
        x, y = p % width, p // width
        ndc = [2 * (x + 0.5) / width - 1, 2 * (y + 0.5) / height - 1]
        ends = []
        for z in (-1.0, 1.0):
            h = inverse @ np.array([ndc[0], ndc[1], z, 1.0])
            ends.append(h[:3] / h[3])
        o, d = ends[0], ends[1] - ends[0]
        lo, hi = np.array(bounds[0::2]), np.array(bounds[1::2])
        with np.errstate(divide="ignore"):
            ta, tb = (lo - o) / d, (hi - o) / d
        t0 = max(0.0, np.max(np.minimum(ta, tb)))
        t1 = min(1.0, np.min(np.maximum(ta, tb)))
        result.append((o + t0 * d, d / np.linalg.norm(d), max(0.0, (t1 - t0) * np.linalg.norm(d))))
    return result


def scene_source(name, level):
    """An updated vtkSparseGridSource of a built-in scene."""
    source = sparsegrid.vtkSparseGridSource()
    source.SetSceneName(name)
    source.SetLevel(level)
    source.Update()
    return source


def last_image(mapper, width, height):
    """The mapper's last image: every rendered pixel's own ray, (H, W, 4) straight RGBA8."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonCore import vtkUnsignedCharArray

    size, rgba = [0, 0], vtkUnsignedCharArray()
    mapper.GetLastImage(size, rgba)
    assert size == [width, height]
    return numpy_support.vtk_to_numpy(rgba).reshape(height, width, 4).copy()


def scene_ray_ends(scene, image, width, height):
    """sparsegrid.ray_ends of a Scene: its camera, its volume's box and the depth buffer of the
    scene drawn without its volume (where the outline stops each ray)."""
    from vtkmodules.vtkCommonCore import vtkFloatArray

    scene.volume.VisibilityOff()
    scene.window.Render()
    depth = vtkFloatArray()
    scene.window.GetZbufferData(0, 0, width - 1, height - 1, depth)
    scene.volume.VisibilityOn()
    camera = scene.renderer.GetActiveCamera()
    matrix = camera.GetCompositeProjectionTransformMatrix(scene.renderer.GetTiledAspectRatio(), -1, 1)
    view_projection = np.array([[matrix.GetElement(i, j) for j in range(4)] for i in range(4)])
    limit = np.array([depth.GetValue(k) for k in range(width * height)], dtype=np.float32)
    return sparsegrid.ray_ends(view_projection, width, height, image.GetBounds(), limit).reshape(height, width)


def premultiplied(straight):
    """Straight RGBA8 (..., 4) as premultiplied RGBA in [0, 1]."""
    s = np.asarray(straight, float) / 255.0
    return np.concatenate([s[..., :3] * s[..., 3:], s[..., 3:]], axis=-1)


def interpolated_preview(final, rendered, ray_ends=None):
    """The mapper's preview after `rendered` rays, rebuilt from its final straight RGBA8 image
    (H, W, 4): (premultiplied RGBA in [0, 1], valid), interpolated between the rendered rays that
    end as each pixel's own (all rays alike without `ray_ends`)."""
    height, width = final.shape[:2]
    known = np.zeros(width * height, bool)
    known[sparsegrid.pixel_order(width, height)[:rendered]] = True
    classes = None if ray_ends is None else np.reshape(ray_ends, (height, width))
    return sparsegrid.reconstruct(premultiplied(final), known.reshape(height, width), classes)
