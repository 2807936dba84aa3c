"""Renders a 200 x 150 image on every rank twice, collecting the mapper's errors; rank 0 prints
"RANK r ERRORS n: messages" for every rank (test_render_faults.py starts rank 1 with a memory limit
too small for the image's buffers).

    mpiexec -n 1 python3 mapper_on_ranks.py : -n 1 -x SPARSEGRID_MEMORY_LIMIT=1000000 python3 mapper_on_ranks.py
"""

from mpi4py import MPI
from vtkmodules.vtkParallelMPI import vtkMPIController
import sparsegrid
from sparsegrid.rendering import Scene
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING

controller = vtkMPIController()
controller.Initialize()
source = sparsegrid.vtkSparseGridSource()
source.SetSceneName("marschner-lobb")
source.SetLevel(5)
source.Update()
scene = Scene(source.GetOutputPort(), source.GetOutput(), (200, 150), "dvr", controller=controller)
messages = []


@calldata_type(VTK_STRING)
def collect(_obj, _event, message):
    messages.append(message)


scene.mapper.AddObserver("ErrorEvent", collect)
scene.window.Render()
scene.window.Render()
text = " | ".join(m.replace("\n", " ") for m in messages)
# One print on rank 0: two ranks printing at once can interleave within a line on mpiexec's stdout.
lines = MPI.COMM_WORLD.gather(f"RANK {controller.GetLocalProcessId()} ERRORS {len(messages)}: {text}")
if lines:
    print("\n".join(lines), flush=True)
