"""The installed plugin loads in pvpython (PV_PLUGIN_PATH) and its source runs: prints PLUGIN-OK
(test_install.py).

    PV_PLUGIN_PATH=PLUGIN_DIR pvpython installed_plugin.py
"""
# ruff: noqa: F403, F405  (paraview.simple's names, star-imported as ParaView's own traces do)

from paraview.simple import *

SparseGridSource(Level=4).UpdatePipeline()
print("PLUGIN-OK")
