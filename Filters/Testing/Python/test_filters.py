"""SparseGrid::Filters: the sparse grid image in VTK pipelines."""

# ctest labels: filters
import numpy as np
import pytest
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkFiltersSources import vtkLineSource, vtkPlaneSource
from vtkmodules.vtkIOXML import vtkXMLImageDataReader

import sparsegrid
from sgtesting.paths import shared_data
from sgtesting.reference_scenes import SCENES
from sgtesting.vtk_errors import VTKErrors

SCENE_BOUNDS = ((-1.0, 1.0),) * 3


def make_source(scene, level, **properties):
    source = sparsegrid.vtkSparseGridSource()
    assert source.SetSceneName(scene)
    source.SetLevel(level)
    for name, value in properties.items():
        getattr(source, "Set" + name)(value)
    source.Update()
    return source


def surpluses(image):
    return numpy_support.vtk_to_numpy(sparsegrid.vtkSparseGridImage.GetCoefficients(image))


@pytest.mark.parametrize("scene", sorted(SCENES))
def test_source_equals_from_function(scene):
    image = make_source(scene, 6).GetOutput()
    expected = sparsegrid.SparseGrid.from_function(6, SCENES[scene], bounds=SCENE_BOUNDS, boundary=True)
    got = surpluses(image)
    scale = np.abs(expected.nodal_values()).max()
    np.testing.assert_allclose(got, expected.surpluses, rtol=0, atol=1e-12 * scale)
    assert sparsegrid.vtkSparseGridImage.GetValueName(image) == scene


def test_source_parameters_change_the_field():
    a = surpluses(make_source("galaxy", 5, Seed=1).GetOutput())
    b = surpluses(make_source("galaxy", 5, Seed=2).GetOutput())
    assert not np.array_equal(a, b)
    narrow = make_source("marschner-lobb", 5, Frequency=3.0, Alpha=0.5).GetOutput()
    ref = sparsegrid.SparseGrid.from_function(
        5, lambda p: SCENES["marschner-lobb"](p, 3.0, 0.5), bounds=SCENE_BOUNDS, boundary=True
    )
    np.testing.assert_allclose(surpluses(narrow), ref.surpluses, rtol=0, atol=1e-12)


def test_sparse_grid_image_geometry_and_no_point_arrays():
    image = make_source("orbital", 9).GetOutput()
    assert image.GetPointData().GetNumberOfArrays() == 0
    assert image.GetCellData().GetNumberOfArrays() == 0
    assert image.GetExtent() == (0, 512, 0, 512, 0, 512)
    assert image.GetBounds() == (-1.0, 1.0, -1.0, 1.0, -1.0, 1.0)
    assert sparsegrid.vtkSparseGridImage.GetNumberOfCoefficients(image) == sparsegrid.point_count(9, True)
    # Above level 20 the equivalent full grid is shown with 2^20 cells per axis.
    assert sparsegrid.vtkSparseGridImage.GetFullGridCells(25) == 2**20


def test_bad_source_parameters_fail_cleanly():
    source = sparsegrid.vtkSparseGridSource()
    errors = VTKErrors(source)
    assert not source.SetSceneName("teapot")
    assert "unknown scene 'teapot'" in errors.text()
    for level in (0, 31):
        source.SetLevel(level)
        source.Update()
        assert "outside [1, 30]" in errors.text()
        assert not sparsegrid.vtkSparseGridImage.IsSparseGridImage(source.GetOutput())
    source.SetLevel(27)
    source.Update()
    assert "needs" in errors.text() and "bytes" in errors.text()
    source.SetLevel(4)
    source.SetSceneName("galaxy")
    source.SetNumberOfBlobs(0)
    source.Update()
    assert "1..100000 blobs" in errors.text()


def probe(source_port, input_algorithm, **properties):
    p = sparsegrid.vtkSparseGridProbe()
    p.SetInputConnection(input_algorithm.GetOutputPort())
    p.SetSourceConnection(source_port)
    for name, value in properties.items():
        getattr(p, "Set" + name)(value)
    p.Update()
    return p


def test_probe_equals_core_evaluation_exactly():
    source = make_source("galaxy", 8)
    grid = sparsegrid.from_image(source.GetOutput())
    plane = vtkPlaneSource()
    plane.SetOrigin(-1.2, -1.0, 0.1)
    plane.SetPoint1(1.2, -1.0, 0.1)
    plane.SetPoint2(-1.2, 1.0, 0.3)
    plane.SetResolution(80, 60)
    line = vtkLineSource()
    line.SetPoint1(-1, -1, -1)
    line.SetPoint2(1, 1, 1)
    line.SetResolution(999)
    outside_seen = []
    for algorithm in (plane, line):
        out = probe(source.GetOutputPort(), algorithm).GetOutput()
        points = numpy_support.vtk_to_numpy(out.GetPoints().GetData()).astype(np.float64)
        values = numpy_support.vtk_to_numpy(out.GetPointData().GetArray("galaxy"))
        mask = numpy_support.vtk_to_numpy(out.GetPointData().GetArray("vtkValidPointMask"))
        assert np.array_equal(values, grid.evaluate(points))
        inside = np.all(np.abs(points) <= 1.0, axis=1)
        assert np.array_equal(mask.astype(bool), inside)
        assert np.all(values[~inside] == 0.0)
        outside_seen.append(not inside.all())
    assert outside_seen == [True, False]  # the plane pokes out of the box, the diagonal does not


def test_probe_on_image_region_and_with_epsilon():
    source = make_source("marschner-lobb", 9)
    grid = sparsegrid.from_image(source.GetOutput())
    region = vtkImageData()
    region.SetDimensions(20, 15, 10)
    region.SetOrigin(-0.5, -0.4, -0.3)
    region.SetSpacing(0.05, 0.05, 0.05)

    from vtkmodules.vtkCommonExecutionModel import vtkTrivialProducer

    producer = vtkTrivialProducer()
    producer.SetOutput(region)
    out = probe(source.GetOutputPort(), producer, Epsilon=1e-3).GetOutput()
    assert out.GetDimensions() == (20, 15, 10)
    pts = np.array([out.GetPoint(k) for k in range(out.GetNumberOfPoints())])
    values = numpy_support.vtk_to_numpy(out.GetPointData().GetArray("marschner-lobb"))
    assert np.array_equal(values, grid.evaluate(pts, eps=1e-3))
    assert np.abs(values - grid.evaluate(pts)).max() <= 1e-3


def test_probe_refuses_requests_above_the_memory_limit():
    source = make_source("orbital", 5)
    plane = vtkPlaneSource()
    plane.SetResolution(200, 200)
    p = sparsegrid.vtkSparseGridProbe()
    errors = VTKErrors(p)
    p.SetInputConnection(plane.GetOutputPort())
    p.SetSourceConnection(source.GetOutputPort())
    p.SetMemoryLimit(0.5)
    p.Update()
    assert "above the MemoryLimit of 0.5 MB" in errors.text()
    not_a_grid = vtkPlaneSource()
    p.SetSourceConnection(not_a_grid.GetOutputPort())
    p.SetMemoryLimit(4096)
    p.Update()
    assert "not a sparse grid image" in errors.text() or "vtkImageData" in errors.text()


def linear_volume(dims=(17, 12, 9), origin=(-2.0, 1.0, 0.5), spacing=(0.25, 0.5, 0.125)):
    image = vtkImageData()
    image.SetDimensions(*dims)
    image.SetOrigin(*origin)
    image.SetSpacing(*spacing)
    z, y, x = np.meshgrid(*[origin[d] + spacing[d] * np.arange(dims[d]) for d in (2, 1, 0)], indexing="ij")
    values = (3.0 + 2.0 * x - y + 0.5 * z).ravel()
    array = numpy_support.numpy_to_vtk(values, deep=True)
    array.SetName("linear")
    image.GetPointData().SetScalars(array)
    return image


def convert(image, level, boundary=True, **properties):
    from vtkmodules.vtkCommonExecutionModel import vtkTrivialProducer

    producer = vtkTrivialProducer()
    producer.SetOutput(image)
    c = sparsegrid.vtkImageDataToSparseGrid()
    errors = VTKErrors(c)
    c.SetInputConnection(producer.GetOutputPort())
    c.SetLevel(level)
    c.SetBoundary(boundary)
    for name, value in properties.items():
        getattr(c, "Set" + name)(value)
    c.Update()
    return c, errors


def test_volume_conversion_reproduces_a_linear_field(rng):
    image = linear_volume()
    converter, _ = convert(image, 5)
    out = converter.GetOutput()
    grid = sparsegrid.from_image(out)
    assert out.GetBounds() == image.GetBounds()
    lo = np.array(image.GetBounds()[0::2])
    hi = np.array(image.GetBounds()[1::2])
    x = lo + rng.random((5000, 3)) * (hi - lo)
    expected = 3.0 + 2.0 * x[:, 0] - x[:, 1] + 0.5 * x[:, 2]
    np.testing.assert_allclose(grid.evaluate(x), expected, rtol=0, atol=1e-12)
    assert grid.name == "linear"
    # Without boundary hats the grid is pinned to 0 on the faces.
    zero, _ = convert(image, 5, boundary=False)
    assert sparsegrid.from_image(zero.GetOutput()).evaluate(lo.reshape(1, 3))[0] == 0.0


def test_volume_conversion_errors():
    flat = linear_volume(dims=(8, 8, 1))
    _, errors = convert(flat, 4)
    assert "at least 2 points" in errors.text()
    bad = linear_volume()
    bad.GetPointData().GetScalars().SetValue(17, np.nan)
    _, errors = convert(bad, 4)
    assert "non-finite value at point 17" in errors.text()
    _, errors = convert(linear_volume(), 4, Component=2)
    assert "Component 2 does not exist" in errors.text()
    _, errors = convert(linear_volume(), 0)
    assert "outside [1, 30]" in errors.text()


def read_vti(name):
    reader = vtkXMLImageDataReader()
    reader.SetFileName(shared_data(name))
    reader.Update()
    return reader.GetOutput()


def test_ct_head_error_falls_from_level_8_to_10():
    head = read_vti("ct_head_64x64x93.vti")
    voxels = numpy_support.vtk_to_numpy(head.GetPointData().GetScalars()).astype(np.float64)
    points = np.array([head.GetPoint(k) for k in range(head.GetNumberOfPoints())])
    rms = {}
    for boundary in (True, False):
        for level in (8, 10):
            converter, errors = convert(head, level, boundary)
            assert not errors.messages
            grid = sparsegrid.from_image(converter.GetOutput())
            rms[boundary, level] = float(np.sqrt(np.mean((grid.evaluate(points) - voxels) ** 2)))
    print("CT head RMS error at the voxels (value range 0..3926):")
    for (boundary, level), value in sorted(rms.items()):
        print(f"  level {level:2d} {'with' if boundary else 'without'} boundary hats: {value:.2f}")
    assert rms[True, 10] < rms[True, 8]
    assert rms[False, 10] < rms[False, 8]
    assert rms[True, 10] <= rms[False, 10]


def test_sparse_grid_survives_shallow_copy_and_delivery_serialization():
    from vtkmodules.vtkIOLegacy import vtkDataSetReader, vtkDataSetWriter
    from vtkmodules.vtkParallelCore import vtkCommunicator
    from vtkmodules.vtkCommonCore import vtkCharArray

    original = make_source("step-sphere", 7).GetOutput()
    reference = surpluses(original).tobytes()

    shallow = vtkImageData()
    shallow.ShallowCopy(original)
    assert surpluses(shallow).tobytes() == reference
    deep = vtkImageData()
    deep.DeepCopy(original)
    assert surpluses(deep).tobytes() == reference

    # ParaView's data delivery marshals data objects through the legacy writer.
    buffer = vtkCharArray()
    assert vtkCommunicator.MarshalDataObject(original, buffer)
    delivered = vtkImageData()
    assert vtkCommunicator.UnMarshalDataObject(buffer, delivered)
    assert sparsegrid.vtkSparseGridImage.IsSparseGridImage(delivered)
    assert surpluses(delivered).tobytes() == reference
    assert sparsegrid.vtkSparseGridImage.GetValueName(delivered) == "step-sphere"

    writer = vtkDataSetWriter()
    writer.SetInputData(original)
    writer.SetFileTypeToBinary()
    writer.WriteToOutputStringOn()
    writer.Write()
    reader = vtkDataSetReader()
    reader.ReadFromInputStringOn()
    reader.SetBinaryInputString(writer.GetOutputStdString(), len(writer.GetOutputStdString()))
    reader.Update()
    assert surpluses(reader.GetOutput()).tobytes() == reference


@pytest.mark.parametrize("scene, boundary", [("galaxy", False), ("marschner-lobb", True)])
def test_value_range_is_the_range_at_the_nodes(scene, boundary):
    grid = sparsegrid.scene(scene, 6, boundary=boundary)
    image = vtkImageData()
    sparsegrid.to_image(grid, image)
    values = grid.nodal_values()
    value_range = [0.0, 0.0]
    assert sparsegrid.vtkSparseGridImage.GetValueRange(image, value_range)
    assert value_range == [values.min(), values.max()]
    # The nodes' values straight from the scene's formula: the range really is theirs.
    formula = SCENES[scene](grid.points())
    assert value_range == pytest.approx([formula.min(), formula.max()], abs=1e-12)
    assert not sparsegrid.vtkSparseGridImage.GetValueRange(vtkImageData(), value_range)


@pytest.mark.parametrize("scene, boundary", [("galaxy", False), ("hdr", True)])
def test_the_value_range_travels_as_a_field_array_named_after_the_value(scene, boundary):
    """ParaView lists the field array named after the value in Color By and takes the colour map's
    range from it."""
    for image in (make_source(scene, 6, Boundary=boundary).GetOutput(), vtkImageData()):
        if image.GetFieldData().GetNumberOfArrays() == 0:
            sparsegrid.to_image(sparsegrid.scene(scene, 6, boundary=boundary), image)
        values = sparsegrid.scene(scene, 6, boundary=boundary).nodal_values()
        value_range = [0.0, 0.0]
        assert sparsegrid.vtkSparseGridImage.GetValueRange(image, value_range)
        array = image.GetFieldData().GetArray(scene)
        assert array.GetNumberOfTuples() == 2 and array.GetNumberOfComponents() == 1
        assert [array.GetValue(0), array.GetValue(1)] == value_range == [values.min(), values.max()]
