set(classes
  vtkSparseGridRayCastMapper)

vtk_module_add_module(SparseGrid::Rendering CLASSES ${classes})
vtk_module_link(SparseGrid::Rendering PRIVATE SparseGrid::RenderCore)
vtk_module_compile_options(SparseGrid::Rendering PRIVATE ${SPARSEGRID_WARNING_FLAGS})
