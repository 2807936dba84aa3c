"""Four progressive passes of the galaxy, then the same image coloured by rank: writes
PREFIX_pass0..3.png and PREFIX_ranks.png and prints "CLIENT-RAYS n RANKS k" (the rays the client's
own mapper cast, the server ranks). A pvpython client (test_paraview.py, test_multihost.py) or, with
the target "builtin", pvbatch itself.

    pvpython passes_and_ranks.py TARGET PREFIX

TARGET: builtin, PORT, HOST:PORT, or rc:PORT (listen there for the servers to connect).
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import math
import sys

from paraview.simple import *

import sparsegrid.SparseGridRepresentation  # noqa: F401  (typed access to the client's own mapper)
from galaxy_view import show_galaxy

target = sys.argv[1]
if target.startswith("rc:"):
    ReverseConnect(target[3:])
elif target != "builtin":
    host, _, port = target.rpartition(":")
    Connect(host or "localhost", int(port))
out = sys.argv[2]
ranks = servermanager.ActiveConnection.GetNumberOfDataPartitions()
src, view, rep = show_galaxy(6, (120, 90))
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
