"""A client of a pvserver that renders the galaxy coloured by rank in three passes and saves it, then
prints SAVED (test_paraview_faults.py: the server a killed client left is usable).

    pvpython second_client.py PORT PNG
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys

from paraview.simple import *

from galaxy_view import show_galaxy

Connect("localhost", int(sys.argv[1]))
src, view, rep = show_galaxy(6, (120, 90))
rep.SparseGridColorByRank = 1
rep.SparseGridRaysPerPass = 2000
for _ in range(3):
    Render(view)
SaveScreenshot(sys.argv[2], view, ImageResolution=[120, 90])
print("SAVED", flush=True)
