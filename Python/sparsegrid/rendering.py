"""A ready VTK rendering pipeline for a sparse grid image: default transfer function and camera
that show a scene well, used by sgrender.py, the tests and ParaView-free scripts."""

import os

import numpy as np
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkFiltersModeling import vtkOutlineFilter
from vtkmodules.vtkRenderingCore import (
    vtkActor,
    vtkColorTransferFunction,
    vtkPolyDataMapper,
    vtkRenderer,
    vtkRenderWindow,
    vtkVolume,
    vtkVolumeProperty,
    vtkWindowToImageFilter,
)
import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL render window)

from . import RENDER_MODES, look
from .SparseGridRendering import vtkSparseGridRayCastMapper
from ._outputs import atomic_output
from ._vtk import from_image


def default_property(lo, hi, box_size, start=None, colormap="cool-to-warm"):
    """A volume property with the default look (see sparsegrid.look) over [lo, hi], opacity
    starting at `start` (default lo)."""
    start = lo if start is None else start
    colors = vtkColorTransferFunction()
    for point in look.color_points(start, hi, colormap):
        colors.AddRGBPoint(*point)
    opacity = vtkPiecewiseFunction()
    for point in look.opacity_points(lo, hi, start):
        opacity.AddPoint(*point)
    prop = vtkVolumeProperty()
    prop.SetColor(colors)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(box_size / 40.0)
    prop.SetInterpolationTypeToLinear()
    return prop


def slice_plane(bounds, plane=None):
    """A vtkPlane: `plane` (origin, normal), or through the centre of `bounds`, normal to z."""
    from vtkmodules.vtkCommonDataModel import vtkPlane

    result = vtkPlane()
    if plane is None:
        plane = ([0.5 * (bounds[2 * a] + bounds[2 * a + 1]) for a in range(3)], (0.0, 0.0, 1.0))
    result.SetOrigin(*plane[0])
    result.SetNormal(*plane[1])
    return result


def image_levels(image):
    """(lo, hi, start) of a sparse grid image's nodal values (see sparsegrid.look.value_levels)."""
    return look.grid_levels(from_image(image))


class Scene:
    """Renderer, window, volume and outline around one sparse grid image."""

    def __init__(
        self,
        port,
        image,
        size=(400, 300),
        mode="dvr",
        outline=True,
        controller=None,
        colormap="cool-to-warm",
        iso=None,
        view=(30.0, 20.0),
        slice=None,
    ):
        """`iso`: [(value, opacity)] surfaces for mode "iso" (default: sparsegrid.look's); `slice`:
        the plane (origin, normal) of mode "slice" (default: through the box's centre, normal to z),
        coloured over the whole value range; `view`: the camera's (azimuth, elevation) in degrees
        from the default view down the z axis."""
        if mode not in RENDER_MODES:
            raise ValueError(f"unknown mode '{mode}'; choose one of {', '.join(RENDER_MODES)}")
        self.mapper = vtkSparseGridRayCastMapper()
        if controller is not None:
            self.mapper.SetController(controller)
        self.mapper.SetInputConnection(port)
        self.mapper.SetRenderModeByName(mode)
        lo, hi, start = image_levels(image)
        bounds = image.GetBounds()
        box = min(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4])
        if mode == "iso":
            for surface in look.iso_surfaces(lo, hi, start, colormap, iso):
                self.mapper.AddIsoSurface(*surface)
        if mode == "xray":
            self.mapper.SetXRayScale(2.0 / (max(abs(lo), abs(hi)) * box))
        self.volume = vtkVolume()
        self.volume.SetMapper(self.mapper)
        self.volume.SetProperty(default_property(lo, hi, box, lo if mode == "slice" else start, colormap))
        if mode == "slice":
            self.volume.GetProperty().SetSliceFunction(slice_plane(bounds, slice))
        self.renderer = vtkRenderer()
        self.renderer.SetBackground(0.08, 0.08, 0.1)
        self.renderer.AddVolume(self.volume)
        if outline:
            self.outline = vtkOutlineFilter()
            self.outline.SetInputConnection(port)
            outline_mapper = vtkPolyDataMapper()
            outline_mapper.SetInputConnection(self.outline.GetOutputPort())
            actor = vtkActor()
            actor.SetMapper(outline_mapper)
            actor.GetProperty().SetColor(0.9, 0.9, 0.9)
            self.renderer.AddActor(actor)
        self.window = vtkRenderWindow()
        if self.window.GetClassName() == "vtkXOpenGLRenderWindow" and not os.environ.get("DISPLAY"):
            # VTK would abort the process when it opens the window.
            raise RuntimeError(
                "rendering needs an X display and DISPLAY is not set: run under a virtual one, for example xvfb-run -a"
            )
        # No multisampling: the ray caster stops at the depth buffer, and a multisampled frame's
        # resolved colours and depths disagree at edges (as ParaView, which does not multisample).
        self.window.SetMultiSamples(0)
        self.window.SetOffScreenRendering(1)
        self.window.AddRenderer(self.renderer)
        self.window.SetSize(*size)
        self.renderer.ResetCamera(bounds)
        camera = self.renderer.GetActiveCamera()
        camera.Azimuth(view[0])
        camera.Elevation(view[1])
        camera.OrthogonalizeViewUp()
        camera.Zoom(1.0)
        self.renderer.ResetCameraClippingRange(bounds)

    def screenshot(self):
        """The window's pixels as an (H, W, 3) uint8 array, top row first."""
        from vtkmodules.util import numpy_support

        grab = vtkWindowToImageFilter()
        grab.SetInput(self.window)
        grab.ReadFrontBufferOff()
        grab.ShouldRerenderOff()  # a re-render would run an extra (collective) pass
        grab.Update()
        out = grab.GetOutput()
        w, h, _ = out.GetDimensions()
        pixels = numpy_support.vtk_to_numpy(out.GetPointData().GetScalars()).reshape(h, w, -1)
        return pixels[::-1, :, :3].copy()


def write_png(pixels, path):
    """Writes an (H, W, 3) uint8 array (top row first) as PNG, atomically: `path` is either the
    previous file or the complete new one, never a truncated image."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter

    h, w, c = pixels.shape
    image = vtkImageData()
    image.SetDimensions(w, h, 1)
    array = numpy_support.numpy_to_vtk(np.ascontiguousarray(pixels[::-1]).reshape(-1, c), deep=True)
    image.GetPointData().SetScalars(array)
    with atomic_output(path) as temp:
        writer = vtkPNGWriter()
        writer.SetFileName(temp)
        writer.SetInputData(image)
        writer.Write()
        if writer.GetErrorCode():
            raise OSError(f"cannot write the PNG image {path} (VTK error code {writer.GetErrorCode()})")
