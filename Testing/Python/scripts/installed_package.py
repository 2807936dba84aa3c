"""The installed package imports from SITE (not from the build) and its source runs: prints the
coefficient count of a level-5 grid (test_install.py).

    PYTHONPATH=SITE python3 installed_package.py SITE
"""

import sys

import sparsegrid

assert sparsegrid.__file__.startswith(sys.argv[1])
s = sparsegrid.vtkSparseGridSource()
s.SetLevel(5)
s.Update()
print(sparsegrid.vtkSparseGridImage.GetNumberOfCoefficients(s.GetOutput()))
