"""OpenDataFile on files that are not what they seem: prints "POINTS xml-name count" for each; the
readers' errors go to stderr (test_paraview.py).

    pvpython open_bad.py FILE [FILE ...]
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys

from paraview.simple import *

for path in sys.argv[1:]:
    reader = OpenDataFile(path)
    reader.UpdatePipeline()
    print("POINTS", reader.GetXMLName(), reader.GetDataInformation().GetNumberOfPoints())
