"""Replays the Python trace of a GUI session, then records the view with the GUI's own sg_record
(ParaViewPlugin/Testing/Data/GUI/record.py) as $SPARSEGRID_GUI_OUT/replayed.json and .png
(test_paraview_gui.py).

    SPARSEGRID_GUI_OUT=FOLDER pvpython replay_trace.py builtin|PORT TRACE.py RECORD.py
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys
from paraview.simple import *

target, trace, record = sys.argv[1:4]
if target != "builtin":
    Connect("localhost", int(target))
exec(open(trace).read())
exec(open(record).read())
sg_record("replayed")
