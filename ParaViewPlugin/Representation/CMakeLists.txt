set(classes
  vtkSparseGridVolumeRepresentation)

vtk_module_add_module(SparseGrid::Representation CLASSES ${classes})
