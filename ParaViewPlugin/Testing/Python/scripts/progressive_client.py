"""A client of a pvserver that renders the level-11 galaxy progressively, printing "PASS k" after each
pass, for far longer than a test waits: test_paraview_faults.py kills it mid-render.

    pvpython progressive_client.py PORT
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys

from paraview.simple import *

from galaxy_view import show_galaxy

Connect("localhost", int(sys.argv[1]))
src, view, rep = show_galaxy(11, (640, 480))
rep.SparseGridSampleDistance = 0.004
rep.SparseGridRaysPerPass = 20000  # a pass of a few seconds on the server
for k in range(100):
    Render(view)
    print("PASS", k, flush=True)
