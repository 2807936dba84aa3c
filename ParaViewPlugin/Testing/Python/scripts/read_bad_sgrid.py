"""The .sgrid reader on a file that is not one: prints "POINTS count" (0); the reader's error goes to
stderr (test_paraview.py).

    pvpython read_bad_sgrid.py FILE.sgrid
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys

from paraview.simple import *

reader = SparseGridReader(FileName=sys.argv[1])
reader.UpdatePipeline()
print("POINTS", reader.GetDataInformation().GetNumberOfPoints())
