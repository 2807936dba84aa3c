set(classes
  vtkImageDataToSparseGrid
  vtkSparseGridImage
  vtkSparseGridProbe
  vtkSparseGridSlice
  vtkSparseGridSource)

vtk_module_add_module(SparseGrid::Filters CLASSES ${classes})
vtk_module_link(SparseGrid::Filters PUBLIC SparseGrid::Core)
