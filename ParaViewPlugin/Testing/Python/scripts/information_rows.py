"""What the data information says the Information panel must show: prints "ROW name = ranges" for
the value and the grid's summary (test_paraview_information.py).

    pvbatch information_rows.py
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

from paraview.simple import *

src = SparseGridSource(Scene="galaxy", Level=6)
src.UpdatePipeline()
fields = src.GetDataInformation().DataInformation.GetFieldDataInformation()
for name in ("galaxy", "SparseGridSummary"):
    print("ROW", name, "=", fields.GetArrayInformation(name).GetRangesAsString())
