"""paraview.simple scripts that more than one test runs (pvpython, pvbatch, the GUI)."""


def show_galaxy_script(level, size):
    """Lines of a paraview.simple script: the galaxy scene of `level` in a new render view of `size`,
    shown as a Sparse Grid Volume with the "sparsegrid" colour map and opacity (names src, view, rep)."""
    return f"""
src = SparseGridSource(Scene="galaxy", Level={level})
view = CreateView("RenderView")
view.ViewSize = [{size[0]}, {size[1]}]
rep = Show(src, view)
rep.SetRepresentationType("Sparse Grid Volume")
rep.LookupTable = GetColorTransferFunction("sparsegrid")
rep.ScalarOpacityFunction = GetOpacityTransferFunction("sparsegrid")
"""


# Four progressive passes of the galaxy, then the same image coloured by rank (argv: target, output
# prefix; writes PREFIX_pass0..3.png and PREFIX_ranks.png and prints CLIENT-RAYS n RANKS k). Run by a
# pvpython client or, with the target "builtin", by pvbatch itself.
PASSES_AND_RANKS_CLIENT = (
    """
import math
import sys
from paraview.simple import *
import sparsegrid.SparseGridRepresentation  # typed access to the client's own mapper
target = sys.argv[1]  # builtin, PORT, HOST:PORT, or rc:PORT (wait for the servers to connect)
if target.startswith("rc:"):
    ReverseConnect(target[3:])
elif target != "builtin":
    host, _, port = target.rpartition(":")
    Connect(host or "localhost", int(port))
out = sys.argv[2]
ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
"""
    + show_galaxy_script(6, (120, 90))
    + """
# ParaView's default comes from the data information, which counts the replicated cells once a rank.
rep.ScalarOpacityUnitDistance = 0.05
# Progressive: each Render() adds one pass; the limit keeps the screenshot's render from adding rays.
done = 0
for k, fraction in enumerate([0.02, 0.1, 0.4, 1.0]):
    slots = math.ceil(fraction * 120 * 90 / ranks)
    rep.SparseGridRaysLimit = slots
    rep.SparseGridRaysPerPass = slots - done
    done = slots
    Render(view)
    SaveScreenshot(f"{out}_pass{k}.png", view, ImageResolution=[120, 90])
rep.SparseGridColorByRank = 1  # drawn from the finished rays: no restart
Render(view)
SaveScreenshot(f"{out}_ranks.png", view, ImageResolution=[120, 90])
client_mapper = rep.GetClientSideObject().GetActiveRepresentation().GetMapper()
print("CLIENT-RAYS", client_mapper.GetRays(), "RANKS", ranks)
"""
)
