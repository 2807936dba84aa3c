set(classes
  vtkImageDataToSparseGrid
  vtkSGppReader
  vtkSGppWriter
  vtkSparseGridImage
  vtkSparseGridProbe
  vtkSparseGridReader
  vtkSparseGridSlice
  vtkSparseGridSource
  vtkSparseGridWriter
  vtkTasmanianReader
  vtkTasmanianWriter)

vtk_module_add_module(SparseGrid::Filters CLASSES ${classes})
vtk_module_link(SparseGrid::Filters PUBLIC SparseGrid::Core)
