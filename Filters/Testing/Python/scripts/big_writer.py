"""Makes a level-16 grid (a 63 MB file), prints READY, waits for a line on stdin, writes the grid to
PATH (by the Python API or vtkSparseGridWriter), prints SAVED (test_filters_faults.py kills it
mid-write).

    python3 big_writer.py PATH python|vtk
"""

import functools
import sys

import numpy as np

import sparsegrid

path, way = sys.argv[1], sys.argv[2]
level = 16  # 7 929 855 coefficients: a 63 MB file
surpluses = np.random.default_rng(5).standard_normal(sparsegrid.point_count(level))
grid = sparsegrid.SparseGrid.from_surpluses(level, surpluses)
if way == "vtk":
    writer = sparsegrid.vtkSparseGridWriter()
    writer.SetInputData(sparsegrid.to_image(grid))
    writer.SetFileName(path)
    write = writer.Write
else:
    write = functools.partial(grid.save, path)
print("READY", flush=True)
sys.stdin.readline()
write()
print("SAVED", flush=True)
