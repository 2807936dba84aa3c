vtk_add_test_cxx(SparseGridFiltersCxxTests tests
  NO_DATA NO_VALID
  TestImageDataToSparseGrid.cxx
  TestSparseGridSource.cxx)
vtk_test_cxx_executable(SparseGridFiltersCxxTests tests)
target_compile_options(SparseGridFiltersCxxTests PRIVATE ${SPARSEGRID_WARNING_FLAGS})
