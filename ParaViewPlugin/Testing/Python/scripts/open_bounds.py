"""OpenDataFile on each file, whatever its extension: prints "READER xml-name bounds" (test_paraview.py).

pvbatch open_bounds.py FILE [FILE ...]
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys

from paraview.simple import *

for path in sys.argv[1:]:
    reader = OpenDataFile(path)
    reader.UpdatePipeline()
    print("READER", reader.GetXMLName(), reader.GetDataInformation().GetBounds())
