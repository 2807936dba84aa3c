# The file formats' parsing and writing is in the VTK-free core (Filters/Core: sgFormat, sgSGpp,
# sgTasmanian, sgFiles), shared with the Python module; these classes put it in VTK pipelines.
set(classes
  vtkSGppReader
  vtkSGppWriter
  vtkSparseGridReader
  vtkSparseGridWriter
  vtkTasmanianReader
  vtkTasmanianWriter)

vtk_module_add_module(SparseGrid::IO CLASSES ${classes})
vtk_module_link(SparseGrid::IO PUBLIC SparseGrid::Core)
vtk_module_compile_options(SparseGrid::IO PRIVATE ${SPARSEGRID_WARNING_FLAGS})
