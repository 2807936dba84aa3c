"""A slice of a level-20 grid whose coefficients are mostly never touched: prints FULL (the image's
point count and the full grid's), POINTS, ERROR (against the grid's own evaluation, and the
values' size) and GROWTH (of the process during the slice, and the coefficients' bytes)
(test_slice.py).

    python3 slice_level20.py
"""

import resource

import numpy as np
from vtkmodules.util import numpy_support

import sparsegrid

level = 20
count = sparsegrid.point_count(level, False)
surpluses = np.zeros(count)  # calloc: pages untouched stay unallocated
# Random surpluses on the subspaces of level sum <= 8 (storage order keeps their offsets).
offset, rng = 0, np.random.default_rng(7)
grid = sparsegrid.SparseGrid.from_surpluses(level, surpluses, ((-1, 1),) * 3, False, "f")
for levels in grid.subspace_levels():
    size = 2 ** int(levels.sum() - 3)
    if levels.sum() <= 8:
        surpluses[offset : offset + size] = rng.standard_normal(size)
    offset += size
assert offset == count
image = sparsegrid.to_image(grid)
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
s = sparsegrid.vtkSparseGridSlice()
s.SetInputData(image)
s.SetOrigin(0.1, -0.2, 0.05)
s.SetNormal(0.2, 0.4, 1.0)
s.SetResolution(64)
s.Update()
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
out = s.GetOutput()
points = numpy_support.vtk_to_numpy(out.GetPoints().GetData())
values = numpy_support.vtk_to_numpy(out.GetPointData().GetArray("f"))
print("FULL", image.GetNumberOfPoints(), (2**level + 1) ** 3)
print("POINTS", len(points))
print("ERROR", np.abs(values - grid.evaluate(points)).max(), np.abs(values).max())
print("GROWTH", after - before, 8 * count)
