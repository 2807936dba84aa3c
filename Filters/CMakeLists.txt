set(classes
  vtkImageDataToSparseGrid
  vtkSparseGridImage
  vtkSparseGridProbe
  vtkSparseGridSlice
  vtkSparseGridSource)

vtk_module_add_module(SparseGrid::Filters CLASSES ${classes})
vtk_module_link(SparseGrid::Filters PUBLIC SparseGrid::Core)
vtk_module_compile_options(SparseGrid::Filters PRIVATE ${SPARSEGRID_WARNING_FLAGS})
