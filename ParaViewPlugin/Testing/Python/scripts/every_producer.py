"""Show() of each sparse grid producer (the source, the three readers, Volume To Sparse Grid) in a
view of its own: prints "SHOWN name representation" and writes FOLDER/name.png and
FOLDER/name_hidden.png (test_paraview.py).

    pvpython every_producer.py FOLDER CT_HEAD.vti

FOLDER holds g.sgrid, g.sgpp and g.tsg, the same grid in the three formats.
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

import os
import sys

from paraview.simple import *

folder, head_file = sys.argv[1:3]
head = XMLImageDataReader(FileName=[head_file])
producers = {
    "source": SparseGridSource(Scene="orbital", Level=5),
    "sgrid": OpenDataFile(os.path.join(folder, "g.sgrid")),
    "sgpp": OpenDataFile(os.path.join(folder, "g.sgpp")),
    "tasmanian": OpenDataFile(os.path.join(folder, "g.tsg")),
    "volume": VolumeToSparseGrid(Input=head, Level=5, Scalars=["POINTS", "scalars"]),
}
for name, producer in producers.items():
    view = CreateView("RenderView")
    view.ViewSize = [64, 48]
    view.OrientationAxesVisibility = 0
    print("SHOWN", name, Show(producer, view).Representation)
    view.ResetCamera()
    Render(view)
    SaveScreenshot(os.path.join(folder, name + ".png"), view)
    Hide(producer, view)
    SaveScreenshot(os.path.join(folder, name + "_hidden.png"), view)
