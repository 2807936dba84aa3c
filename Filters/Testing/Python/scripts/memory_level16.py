"""Builds a level-16 sparse grid image with vtkSparseGridSource and prints the coefficient bytes and
the process's peak resident memory (bytes) (test_filters_parallel.py)."""

import resource

import sparsegrid

source = sparsegrid.vtkSparseGridSource()
source.SetSceneName("marschner-lobb")
source.SetLevel(16)
source.SetBoundary(False)
source.Update()
count = sparsegrid.vtkSparseGridImage.GetNumberOfCoefficients(source.GetOutput())
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
print(count, 8 * count, peak)
