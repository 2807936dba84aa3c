set(classes
  vtkSMSparseGridImageRepresentationProxy
  vtkSparseGridImageRepresentation
  vtkSparseGridVolumeRepresentation)

vtk_module_add_module(SparseGrid::Representation CLASSES ${classes})
vtk_module_link(SparseGrid::Representation PRIVATE SparseGrid::RenderCore)
vtk_module_compile_options(SparseGrid::Representation PRIVATE ${SPARSEGRID_WARNING_FLAGS})
