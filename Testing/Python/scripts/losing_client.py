"""The client of pvserver ranks on other test hosts that renders three passes, prints PAUSED, waits
for the file GO (the servers are lost meanwhile), reports the loss on its next request, then renders
in a builtin session of its own: writes PNG and prints USABLE (test_multihost.py).

    pvpython losing_client.py HOST:PORT GO PNG
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import os
import sys
import time
from paraview.simple import *

host, port = sys.argv[1].rsplit(":", 1)
go = sys.argv[2]
Connect(host, int(port))
src = SparseGridSource(Scene="galaxy", Level=8)
view = CreateView("RenderView")
view.ViewSize = [160, 120]
rep = Show(src, view)
rep.SetRepresentationType("Sparse Grid Volume")
rep.SparseGridRaysPerPass = 50  # a progressive sequence, three passes of it shown
for k in range(3):
    Render(view)
print("PAUSED", flush=True)
while not os.path.exists(go):  # the servers are lost meanwhile
    time.sleep(0.1)
src.Level = 7
src.UpdatePipeline()  # reports that the server is gone
Disconnect()
Connect()  # usable: a session of its own renders
view = CreateView("RenderView")
view.ViewSize = [64, 48]
Show(Sphere(), view)
Render(view)
SaveScreenshot(sys.argv[3], view)
print("USABLE", flush=True)
