"""The source, the writer, the reader, the probe and Volume To Sparse Grid through paraview.simple;
prints SOURCE, REPRESENTATION, READER, PROBE and VOLUME lines (test_paraview.py).

    pvpython source_reader_writer.py OUT.sgrid CT_HEAD.vti
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import sys

from paraview.simple import *

out, head_file = sys.argv[1:3]
src = SparseGridSource(Scene="galaxy", Level=6)
src.UpdatePipeline()
print("SOURCE", src.GetDataInformation().GetBounds(), src.GetDataInformation().GetNumberOfPoints())
print("REPRESENTATION", Show(src).Representation)
SaveData(out, proxy=src)
reader = OpenDataFile(out)
reader.UpdatePipeline()
print("READER", reader.GetXMLName(), reader.GetDataInformation().GetBounds())
probe = SparseGridProbe(Input=Line(Point1=[-1, -1, -1], Point2=[1, 1, 1], Resolution=20), Source=reader)
probe.UpdatePipeline()
fetched = servermanager.Fetch(probe)
values = fetched.GetPointData().GetArray("galaxy")
print("PROBE", " ".join(repr(values.GetValue(k)) for k in range(values.GetNumberOfTuples())))
head = XMLImageDataReader(FileName=[head_file])
grid = VolumeToSparseGrid(Input=head, Level=6, Scalars=["POINTS", "scalars"])
grid.UpdatePipeline()
print("VOLUME", grid.GetDataInformation().GetBounds())
