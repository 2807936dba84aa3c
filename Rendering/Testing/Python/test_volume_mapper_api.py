"""vtkSparseGridRayCastMapper as a VTK volume mapper: VTK's blend modes and the volume property's
iso values are honoured, and a transform no ray can be cast through is an error on every rank,
after which the mapper renders again."""

# ctest labels: rendering mpi
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from vtkmodules.vtkRenderingVolume import vtkVolumeMapper

import sparsegrid
from sgtesting.processes import MPI_ENV
from sgtesting.rendering import scene_source
from sgtesting.vtk_errors import VTKErrors
from sparsegrid.rendering import Scene

Mapper = sparsegrid.vtkSparseGridRayCastMapper
SIZE = (64, 48)


def galaxy_scene(mode="dvr"):
    source = scene_source("galaxy", 5)
    scene = Scene(source.GetOutputPort(), source.GetOutput(), SIZE, mode, outline=False)
    scene.source = source  # keeps the pipeline alive
    return scene


def rendered(scene):
    scene.window.Render()
    assert scene.mapper.GetFractionDone() == 1.0
    return scene.screenshot()


@pytest.mark.parametrize(
    "blend, mode",
    [
        (vtkVolumeMapper.COMPOSITE_BLEND, Mapper.EMISSION_ABSORPTION),
        (vtkVolumeMapper.ADDITIVE_BLEND, Mapper.XRAY),
        (vtkVolumeMapper.MAXIMUM_INTENSITY_BLEND, Mapper.MAXIMUM_INTENSITY),
    ],
)
def test_blend_mode_selects_the_render_mode(blend, mode):
    by_blend = galaxy_scene()
    by_mode = galaxy_scene()
    if blend != vtkVolumeMapper.COMPOSITE_BLEND:
        by_blend.mapper.SetRenderMode(Mapper.ISO_SURFACES)  # the blend mode must override it
    by_blend.mapper.SetBlendMode(blend)
    by_mode.mapper.SetRenderMode(mode)
    assert by_blend.mapper.GetRenderMode() == mode
    assert by_mode.mapper.GetBlendMode() == blend
    assert np.array_equal(rendered(by_blend), rendered(by_mode))


def test_blend_modes_give_different_images():
    images = []
    for blend in (
        vtkVolumeMapper.COMPOSITE_BLEND,
        vtkVolumeMapper.ADDITIVE_BLEND,
        vtkVolumeMapper.MAXIMUM_INTENSITY_BLEND,
    ):
        scene = galaxy_scene()
        scene.mapper.SetBlendMode(blend)
        images.append(rendered(scene))
    for a in range(3):
        for b in range(a):
            assert not np.array_equal(images[a], images[b])


def test_unsupported_blend_mode_warns_and_keeps_the_mode():
    scene = galaxy_scene()
    scene.mapper.SetRenderMode(Mapper.MAXIMUM_INTENSITY)
    warnings = []
    scene.mapper.AddObserver("WarningEvent", lambda *_: warnings.append(1))
    scene.mapper.SetBlendModeToMinimumIntensity()
    assert warnings, "no warning for an unsupported blend mode"
    assert scene.mapper.GetRenderMode() == Mapper.MAXIMUM_INTENSITY
    assert scene.mapper.GetBlendMode() == vtkVolumeMapper.MAXIMUM_INTENSITY_BLEND


def test_property_iso_values_are_drawn_with_the_transfer_function_colours():
    """VTK's way (ISOSURFACE_BLEND and the property's iso values) draws what the explicit surfaces
    with the transfer functions' colour and opacity at each value draw."""
    by_property = galaxy_scene()
    explicit = galaxy_scene()
    prop = by_property.volume.GetProperty()
    colors, opacity = prop.GetRGBTransferFunction(0), prop.GetScalarOpacity(0)
    lo, hi = colors.GetRange()
    values = [lo + 0.3 * (hi - lo), lo + 0.6 * (hi - lo)]
    for k, value in enumerate(values):
        prop.GetIsoSurfaceValues().SetValue(k, value)
        explicit.mapper.AddIsoSurface(value, *colors.GetColor(value), opacity.GetValue(value))
    by_property.mapper.SetBlendModeToIsoSurface()
    explicit.mapper.SetRenderMode(Mapper.ISO_SURFACES)
    image = rendered(by_property)
    assert np.array_equal(image, rendered(explicit))
    assert not np.array_equal(image, rendered(galaxy_scene()))  # not the dvr image
    # The mapper's own surfaces (with their colours) take precedence over the property's.
    by_property.mapper.AddIsoSurface(values[0], 1.0, 0.0, 0.0, 1.0)
    assert not np.array_equal(rendered(by_property), image)


def test_a_transform_without_rays_is_an_error_and_the_mapper_recovers():
    scene = galaxy_scene()
    good = rendered(scene)
    errors = VTKErrors(scene.mapper)
    scene.volume.SetScale(0.0)
    scene.window.Render()
    assert "Cannot render: the camera's view-projection matrix is singular" in errors.text()
    assert not scene.mapper.IsRefining()
    scene.volume.SetScale(1.0)
    assert np.array_equal(rendered(scene), good)
    assert len(errors.messages) == 1


def test_a_singular_transform_on_one_rank_stops_every_rank_without_a_hang(tmp_path):
    script = pathlib.Path(__file__).parent / "scripts" / "one_rank_singular.py"
    result = subprocess.run(
        ["mpiexec", "-n", "2", sys.executable, str(script)], capture_output=True, text=True, timeout=120, env=MPI_ENV
    )
    assert result.returncode == 0, result.stdout + result.stderr
    lines = sorted(line for line in result.stdout.splitlines() if line.startswith("RANK"))
    assert len(lines) == 2, result.stdout
    assert lines[0].startswith("RANK 0 FAILED 1 ERRORS 1 DONE 1.0: ") and "another rank could not" in lines[0]
    assert lines[1].startswith("RANK 1 FAILED 1 ERRORS 1 DONE 1.0: ") and "singular" in lines[1]
