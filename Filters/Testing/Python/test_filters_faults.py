"""Faults and limits of the numeric core and the filters: a writer killed mid-write keeps the
previous file, and requests too large to allocate are refused, before allocating, with their
reason (the scripts' limits: Rendering/Testing/Python/test_render_faults.py)."""

# ctest labels: core filters large
import os
import pathlib
import signal
import subprocess

import numpy as np
import pytest

import sparsegrid
from sgtesting.paths import PYTHON
from sgtesting.processes import MPI_ENV, wait_until
from sgtesting.vtk_errors import VTKErrors

SCRIPTS = pathlib.Path(__file__).parent / "scripts"


@pytest.mark.parametrize("way", ["python", "vtk"])
def test_writer_killed_mid_write_leaves_the_previous_file_intact(tmp_path, way):
    target = tmp_path / "field.sgrid"
    old_grid = sparsegrid.scene("galaxy", 6)
    old_grid.save(str(target))
    old_bytes = target.read_bytes()
    writer = subprocess.Popen(
        [PYTHON, str(SCRIPTS / "big_writer.py"), str(target), way],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        env=MPI_ENV,
    )
    try:
        assert writer.stdout.readline() == "READY\n"
        writer.stdin.write("go\n")
        writer.stdin.flush()

        def growing_temporary():
            # sgFormat.cxx writes to <target>.tmp.<pid>.XXXXXX and renames it when complete.
            for name in os.listdir(tmp_path):
                if name.startswith("field.sgrid.tmp.") and os.path.getsize(tmp_path / name) > 0:
                    return name
            assert writer.poll() is None, "the writer finished before it could be killed"
            return None

        temporary = wait_until(growing_temporary, 60, "the writer's temporary file", interval=0)
        writer.kill()
        writer.wait(timeout=30)
    finally:
        if writer.poll() is None:
            writer.kill()
            writer.wait()
    assert writer.returncode == -signal.SIGKILL
    # Killed mid-write: the temporary holds less than the new coefficients.
    full_coefficient_bytes = 8 * sparsegrid.point_count(16)
    assert os.path.getsize(tmp_path / temporary) < full_coefficient_bytes
    # The previous file is intact, bit for bit, and loads.
    assert target.read_bytes() == old_bytes
    assert sparsegrid.SparseGrid.load(str(target)).surpluses.tobytes() == old_grid.surpluses.tobytes()
    # The dead writer's temporary stays until the next write (nothing runs at SIGKILL); it names
    # its writer's process, so the next write removes it, and the reader never looks at it.
    assert temporary.startswith(f"field.sgrid.tmp.{writer.pid}.")
    assert sorted(os.listdir(tmp_path)) == sorted(["field.sgrid", temporary])
    assert sparsegrid.SparseGrid.load(str(target)).surpluses.tobytes() == old_grid.surpluses.tobytes()
    new_grid = sparsegrid.scene("orbital", 5)
    new_grid.save(str(target))
    assert sparsegrid.SparseGrid.load(str(target)).surpluses.tobytes() == new_grid.surpluses.tobytes()
    assert os.listdir(tmp_path) == ["field.sgrid"]


def test_python_api_limits_of_the_core():
    with pytest.raises(MemoryError, match=r"needs .* bytes\) but only .* available"):
        sparsegrid.scene("galaxy", 30)
    for level in (0, 31):
        with pytest.raises(ValueError, match=f"level {level} is outside \\[1, 30\\]"):
            sparsegrid.SparseGrid.from_function(level, lambda p: p[:, 0])
        with pytest.raises(ValueError, match=f"level {level} is outside"):
            sparsegrid.point_count(level)
    grid = sparsegrid.scene("galaxy", 5)
    with pytest.raises(ValueError, match="eps must be >= 0"):
        grid.evaluate(np.zeros((2, 3)), eps=-1)
    with pytest.raises(ValueError, match=r"points must be an \(N, 3\) array"):
        grid.evaluate(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="a level 5 grid has"):
        sparsegrid.SparseGrid.from_surpluses(5, np.zeros(7))
    for threads in (-1, 10**6):
        with pytest.raises(ValueError, match=f"thread count must be within 0 .*got {threads}"):
            grid.evaluate(np.zeros((2, 3)), threads=threads)


def test_probe_refuses_a_huge_request_before_allocating():
    from vtkmodules.vtkCommonDataModel import vtkImageData

    source = sparsegrid.vtkSparseGridSource()
    source.SetSceneName("galaxy")
    source.SetLevel(5)
    points = vtkImageData()
    points.SetDimensions(2000, 2000, 2000)  # 8e9 points, never allocated
    probe = sparsegrid.vtkSparseGridProbe()
    probe.SetInputData(points)
    probe.SetSourceConnection(source.GetOutputPort())
    errors = VTKErrors(probe)
    probe.Update()
    assert "Probing 8000000000 points needs 264000 MB, above the MemoryLimit of 4096 MB" in errors.text()
    assert probe.GetOutput().GetNumberOfPoints() == 0
