"""Slice mode: the plane shown at the image's resolution, one evaluation per pixel where its ray
meets the plane; against the grid evaluated at independently computed ray-plane intersections, in
the core, the VTK mapper (VTK's slice blend mode and the volume property's slice function) and
sgrender on 1 and 2 ranks."""

# ctest labels: rendering mpi
import subprocess
import sys

import numpy as np
import pytest

import sparsegrid
from sgtesting.images import read_png
from sgtesting.paths import SGRENDER
from sgtesting.processes import MPI_ENV
from sgtesting.rendering import camera_matrix, last_image, rays_through_box, scene_source
from sgtesting.vtk_errors import VTKErrors
from sparsegrid.rendering import Scene

WIDTH, HEIGHT = 48, 36
TABLE = np.array([[0.0, 0.0, 0.3, 0.0], [0.2, 0.6, 1.0, 0.1], [1.0, 0.9, 0.2, 0.5], [1.0, 1.0, 1.0, 1.0]])
PLANE = ((0.1, -0.2, 0.15), (0.3, -0.4, 1.0))  # oblique, off the centre


def hits(matrix, plane, bounds):
    """Per pixel: the point where its ray meets `plane` inside `bounds`; None where it does not;
    ... where it meets it within a hair of the box's faces (either answer is right). Plain
    geometry, independent of the ray caster."""
    origin, normal = (np.asarray(v, float) for v in plane)
    result = []
    for entry, direction, length in rays_through_box(matrix, WIDTH, HEIGHT, range(WIDTH * HEIGHT), bounds):
        along = normal @ direction
        s = normal @ (origin - entry) / along if length > 0 and along != 0 else -1.0
        if 1e-9 < s < length - 1e-9:
            result.append(entry + s * direction)
        elif length > 0 and along != 0 and -1e-9 <= s <= length + 1e-9:
            result.append(...)
        else:
            result.append(None)
    return result


def met(points):
    return [p for p, point in enumerate(points) if isinstance(point, np.ndarray)]


def missed(points):
    return [p for p, point in enumerate(points) if point is None]


def box(grid):
    return [v for pair in grid.bounds for v in pair]


def window_depth(matrix, point):
    clip = matrix @ np.append(point, 1.0)
    return 0.5 * (clip[2] / clip[3] + 1.0)


def view_projection(scene):
    camera = scene.renderer.GetActiveCamera()
    m = camera.GetCompositeProjectionTransformMatrix(scene.renderer.GetTiledAspectRatio(), -1, 1)
    return np.array([[m.GetElement(i, j) for j in range(4)] for i in range(4)])


@pytest.mark.parametrize("parallel", [False, True])
def test_each_pixel_shows_the_grid_where_its_ray_meets_the_plane(parallel):
    grid = sparsegrid.scene("galaxy", 6)
    lo, hi = -0.2, 0.9
    matrix = camera_matrix(WIDTH, HEIGHT, parallel)
    rgba, depth, stats = sparsegrid.render(
        grid, matrix, WIDTH, HEIGHT, mode="slice", slice=PLANE, tf_range=(lo, hi), tf_table=TABLE
    )
    assert stats["evaluation"] == "direct"
    points = hits(matrix, PLANE, box(grid))
    on = met(points)
    assert 0.3 < len(on) / len(points) < 0.95  # the plane covers part of the image
    values = grid.evaluate(np.array([points[p] for p in on]))
    xs = np.linspace(lo, hi, len(TABLE))
    expected = np.stack([np.interp(values, xs, TABLE[:, c]) for c in range(3)], axis=1)
    flat, flat_depth = rgba.reshape(-1, 4), depth.reshape(-1)
    np.testing.assert_allclose(flat[on, :3], expected, rtol=0, atol=1e-6)
    assert np.all(flat[on, 3] == 1.0)  # opaque
    np.testing.assert_allclose(flat_depth[on], [window_depth(matrix, points[p]) for p in on], atol=1e-6)
    # Off the plane nothing is drawn, whatever the opacity function says.
    off = missed(points)
    assert np.all(flat[off] == 0.0) and np.all(flat_depth[off] == 1.0)


def test_ray_ends_of_a_slice_are_the_pixels_that_meet_it():
    grid = sparsegrid.scene("galaxy", 5)
    matrix = camera_matrix(WIDTH, HEIGHT)
    ends = sparsegrid.ray_ends(matrix, WIDTH, HEIGHT, box(grid), slice=PLANE)
    points = hits(matrix, PLANE, box(grid))
    assert np.all(ends[met(points)] == 0) and np.all(ends[missed(points)] == 2)
    # Without the plane the whole box's footprint crosses the volume.
    assert (sparsegrid.ray_ends(matrix, WIDTH, HEIGHT, box(grid)) == 0).sum() > (ends == 0).sum()


def test_bad_planes_are_refused():
    grid = sparsegrid.scene("galaxy", 4)
    matrix = camera_matrix(8, 8)
    for plane in (((0, 0, 0), (0, 0, 0)), ((np.nan, 0, 0), (0, 0, 1)), ((0, 0, 0), (np.inf, 0, 1))):
        with pytest.raises(ValueError, match="slice plane needs a finite origin and a non-zero normal"):
            sparsegrid.render(grid, matrix, 8, 8, mode="slice", slice=plane)


def slice_scene(source, plane, position=(0.0, 0.0, 0.0)):
    from vtkmodules.vtkCommonDataModel import vtkPlane
    from vtkmodules.vtkRenderingCore import vtkVolumeProperty

    scene = Scene(source.GetOutputPort(), source.GetOutput(), (WIDTH, HEIGHT), "dvr", outline=False)
    scene.mapper.SetBlendMode(scene.mapper.SLICE_BLEND)  # VTK's way to ask for a slice
    cut = vtkPlane()
    cut.SetOrigin(*plane[0])
    cut.SetNormal(*plane[1])
    prop = scene.volume.GetProperty()
    assert isinstance(prop, vtkVolumeProperty)
    prop.SetSliceFunction(cut)
    scene.volume.SetPosition(*position)
    return scene


def test_the_mapper_slices_with_the_volume_property_plane_in_world_coordinates():
    """VTK's SLICE_BLEND and vtkVolumeProperty::SetSliceFunction, with the volume moved: the
    plane stays where it is in the world, the grid moves under it."""
    source = scene_source("galaxy", 6)
    shift = np.array([0.15, 0.0, -0.1])
    scene = slice_scene(source, PLANE, shift)
    assert scene.mapper.GetRenderMode() == scene.mapper.SLICE
    scene.window.Render()
    assert scene.mapper.GetFractionDone() == 1.0
    image = last_image(scene.mapper, WIDTH, HEIGHT).reshape(-1, 4).astype(int)
    grid = sparsegrid.from_image(source.GetOutput())
    colors = scene.volume.GetProperty().GetRGBTransferFunction(0)
    # In the volume's coordinates: the camera moved with the volume, the plane against it.
    moved = np.eye(4)
    moved[:3, 3] = shift
    points = hits(view_projection(scene) @ moved, (np.asarray(PLANE[0]) - shift, PLANE[1]), box(grid))
    on = met(points)
    assert len(on) > 0.15 * WIDTH * HEIGHT
    values = grid.evaluate(np.array([points[p] for p in on]))
    expected = np.array([colors.GetColor(v) for v in values]) * 255
    # The mapper samples the colour map into a table: within two levels of its exact colours.
    close = np.all(np.abs(image[on, :3] - expected) <= 2.0, axis=1)
    assert close.mean() > 0.99, close.mean()
    assert np.all(image[on, 3] == 255) and np.all(image[missed(points), 3] == 0)


def test_a_slice_without_a_plane_is_an_error_not_a_crash():
    source = scene_source("galaxy", 5)
    scene = Scene(source.GetOutputPort(), source.GetOutput(), (16, 12), "slice", outline=False)
    scene.volume.GetProperty().SetSliceFunction(None)
    errors = VTKErrors(scene.mapper)
    scene.window.Render()
    assert "slice mode needs a vtkPlane" in errors.text()


def test_previews_of_a_slice_stay_on_the_plane():
    """Before the image is complete, pixels whose rays miss the plane show the background, not
    colours spread from the plane's pixels."""
    source = scene_source("galaxy", 6)
    scene = slice_scene(source, PLANE)
    scene.mapper.SetRaysLimit(WIDTH * HEIGHT // 16)
    scene.window.Render()
    assert 0 < scene.mapper.GetFractionDone() < 1
    shot = scene.screenshot()[::-1].reshape(-1, 3).astype(int)  # bottom row first, as the rays
    ends = sparsegrid.ray_ends(view_projection(scene), WIDTH, HEIGHT, source.GetOutput().GetBounds(), slice=PLANE)
    background = np.round(np.array(scene.renderer.GetBackground()) * 255)
    assert np.all(np.abs(shot[ends == 2] - background) <= 1)
    assert np.abs(shot[ends == 0] - background).max() > 30  # the plane is drawn


def run_sgrender(ranks, out, *extra):
    command = [sys.executable, str(SGRENDER), "--scene", "orbital", "--level", "6", "--size", "64", "48"]
    command += ["--mode", "slice", "--out", str(out), *extra]
    if ranks > 1:
        command = ["mpiexec", "-n", str(ranks), *command]
    return subprocess.run(command, capture_output=True, text=True, timeout=120, env=MPI_ENV)


def test_sgrender_slices_identically_on_one_and_two_ranks(tmp_path):
    plane = "0.1,0.2,-0.1,1,1,0.5"
    one = run_sgrender(1, tmp_path / "one", "--slice", plane)
    two = run_sgrender(2, tmp_path / "two", "--slice", plane)
    assert one.returncode == 0 and two.returncode == 0, one.stderr + two.stderr
    image = read_png(tmp_path / "one_final.png")
    assert np.array_equal(image, read_png(tmp_path / "two_final.png"))
    assert image[..., :3].std() > 20  # a coloured plane on the background


@pytest.mark.parametrize(
    "extra,message",
    [
        (["--slice", "1,2,3"], "six finite numbers"),
        (["--slice", "0,0,0,0,0,0"], "the normal must not be zero"),
        (["--slice", "a,b,c,d,e,f"], "six comma-separated numbers"),
    ],
)
def test_sgrender_rejects_bad_planes(tmp_path, extra, message):
    result = run_sgrender(1, tmp_path / "bad", *extra)
    assert result.returncode == 2 and message in result.stderr, result.stderr


def test_sgrender_wants_slice_mode_for_a_plane(tmp_path):
    command = [sys.executable, str(SGRENDER), "--scene", "orbital", "--slice", "0,0,0,0,0,1"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=60, env=MPI_ENV)
    assert result.returncode == 2 and "--slice needs --mode slice" in result.stderr
