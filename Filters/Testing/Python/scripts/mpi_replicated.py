"""Run under mpiexec: every rank asks the source and the reader for its piece and must get the
whole grid. Rank 0 prints one line per rank and producer: rank, coefficient count, sha256 of the
coefficients, the image's extent."""

import hashlib
import sys

from mpi4py import MPI  # noqa: F401  (initializes MPI before VTK's controller)
from vtkmodules.util import numpy_support
from vtkmodules.vtkParallelMPI import vtkMPIController

import sparsegrid

controller = vtkMPIController()
controller.Initialize()
rank, size = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
path = sys.argv[1]

source = sparsegrid.vtkSparseGridSource()
source.SetSceneName("galaxy")
source.SetLevel(8)
source.UpdatePiece(rank, size, 0)
image = source.GetOutput()
if rank == 0:
    writer = sparsegrid.vtkSparseGridWriter()
    writer.SetInputData(image)
    writer.SetFileName(path)
    writer.Write()
controller.Barrier()
reader = sparsegrid.vtkSparseGridReader()
reader.SetFileName(path)
reader.UpdatePiece(rank, size, 0)

lines = []
for output in (image, reader.GetOutput()):
    coefficients = numpy_support.vtk_to_numpy(sparsegrid.vtkSparseGridImage.GetCoefficients(output))
    lines.append(
        f"{rank} {len(coefficients)} {hashlib.sha256(coefficients.tobytes()).hexdigest()} {output.GetExtent()}"
    )
everything = MPI.COMM_WORLD.gather(lines, root=0)
if rank == 0:
    for rank_lines in everything:
        print("\n".join(rank_lines))
