vtk_add_test_cxx(SparseGridIOCxxTests tests
  NO_DATA NO_VALID
  TestSparseGridBadInput.cxx
  TestSparseGridReaderWriter.cxx)
vtk_test_cxx_executable(SparseGridIOCxxTests tests)
target_compile_options(SparseGridIOCxxTests PRIVATE ${SPARSEGRID_WARNING_FLAGS})
