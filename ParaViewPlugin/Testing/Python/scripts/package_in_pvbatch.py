"""The sparsegrid package in pvbatch: the source and from_image; prints "coefficients N value V"
(test_pvbatch.py).

    pvbatch package_in_pvbatch.py
"""

import sparsegrid

source = sparsegrid.vtkSparseGridSource()
source.SetSceneName("orbital")
source.SetLevel(6)
source.Update()
grid = sparsegrid.from_image(source.GetOutput())
print("coefficients", grid.num_points, "value", grid.evaluate([[0.0, 0.0, 0.3]])[0])
