"""SparseGrid::IO's .sgrid reader and writer: a bit-exact round trip, and bad files and inputs that
fail with an error naming the problem (SG++ and Tasmanian files: test_sgpp_files.py,
test_tasmanian_files.py)."""

# ctest labels: filters io
import os

from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkImageData

import sparsegrid
from sgtesting.vtk_errors import VTKErrors


def make_source(scene, level):
    source = sparsegrid.vtkSparseGridSource()
    assert source.SetSceneName(scene)
    source.SetLevel(level)
    source.Update()
    return source


def surpluses(image):
    return numpy_support.vtk_to_numpy(sparsegrid.vtkSparseGridImage.GetCoefficients(image))


def test_writer_reader_round_trip_is_bit_exact(tmp_path):
    source = make_source("hdr", 8)
    path = str(tmp_path / "hdr.sgrid")
    writer = sparsegrid.vtkSparseGridWriter()
    writer.SetInputConnection(source.GetOutputPort())
    writer.SetFileName(path)
    assert writer.Write() == 1 and writer.GetErrorCode() == 0
    reader = sparsegrid.vtkSparseGridReader()
    reader.SetFileName(path)
    reader.Update()
    a, b = source.GetOutput(), reader.GetOutput()
    assert surpluses(a).tobytes() == surpluses(b).tobytes()
    assert a.GetBounds() == b.GetBounds() and a.GetExtent() == b.GetExtent()
    assert sparsegrid.vtkSparseGridImage.GetValueName(b) == "hdr"
    assert sparsegrid.vtkSparseGridReader.CanReadFile(path) == 1
    assert os.listdir(tmp_path) == ["hdr.sgrid"]


def test_reader_and_writer_errors_fail_cleanly(tmp_path):
    good = tmp_path / "good.sgrid"
    sparsegrid.scene("orbital", 5).save(str(good))
    data = good.read_bytes()
    cases = {
        "wrong magic": b"X" + data[1:],
        "truncated": data[:-20],
        "checksum mismatch": data[:200] + bytes([data[200] ^ 4]) + data[201:],
        "level 40 is out of range": data[:16] + (40).to_bytes(4, "little") + data[20:],
        "cannot open": None,
    }
    for expected, content in cases.items():
        path = tmp_path / "bad.sgrid"
        if content is None:
            path = tmp_path / "missing.sgrid"
        else:
            path.write_bytes(content)
        reader = sparsegrid.vtkSparseGridReader()
        errors = VTKErrors(reader)
        reader.SetFileName(str(path))
        reader.Update()
        assert expected in errors.text(), (expected, errors.messages)
        assert not sparsegrid.vtkSparseGridImage.IsSparseGridImage(reader.GetOutput())
    writer = sparsegrid.vtkSparseGridWriter()
    errors = VTKErrors(writer)
    writer.SetInputData(vtkImageData())
    writer.SetFileName(str(tmp_path / "out.sgrid"))
    writer.Write()
    assert writer.GetErrorCode() != 0 and "carries no sparse grid" in errors.text()
    assert not (tmp_path / "out.sgrid").exists()
