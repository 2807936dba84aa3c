"""The GUI's --script of test_paraview_information.py: the galaxy shown, before the playback opens the
Information tab.

    paraview --script=information_show.py --test-script=PLAYBACK.xml --exit
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

from paraview.simple import *

src = SparseGridSource(Scene="galaxy", Level=6)
Show(src, GetActiveViewOrCreate("RenderView"))
Render()
