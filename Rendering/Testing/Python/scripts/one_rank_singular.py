"""Renders on two ranks with a singular volume transform on rank 1, then with a regular one; rank 0
prints "RANK r FAILED f ERRORS n DONE fraction: messages" for every rank (test_volume_mapper_api.py).

    mpiexec -n 2 python3 one_rank_singular.py
"""

from mpi4py import MPI  # initializes MPI before VTK's controller; gathers the result lines
from vtkmodules.vtkParallelMPI import vtkMPIController
import sparsegrid
from sparsegrid.rendering import Scene
from vtkmodules.util.misc import calldata_type
from vtkmodules.util.vtkConstants import VTK_STRING

controller = vtkMPIController()
controller.Initialize()
rank = controller.GetLocalProcessId()
source = sparsegrid.vtkSparseGridSource()
source.SetSceneName("galaxy")
source.SetLevel(5)
source.Update()
scene = Scene(source.GetOutputPort(), source.GetOutput(), (64, 48), "dvr", outline=False, controller=controller)
messages = []


@calldata_type(VTK_STRING)
def collect(_obj, _event, message):
    messages.append(message.strip().splitlines()[-1])


scene.mapper.AddObserver("ErrorEvent", collect)
if rank == 1:
    scene.volume.SetScale(0.0)
scene.window.Render()
failed = len(messages)
scene.volume.SetScale(1.0)
scene.window.Render()
# One print on rank 0: two ranks printing at once can interleave within a line on mpiexec's stdout.
lines = MPI.COMM_WORLD.gather(
    f"RANK {rank} FAILED {failed} ERRORS {len(messages)} DONE {scene.mapper.GetFractionDone()}: " + " | ".join(messages)
)
if lines:
    print("\n".join(lines), flush=True)
