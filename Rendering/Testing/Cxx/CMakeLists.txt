# Rendering needs an X display: each test runs under an X server of its own, as every other
# rendering test of the project. VTK's test functions put this variable in front of the test
# command (VTK sets it for its WebAssembly runner); CMake 3.25 has no test launcher property.
set(_vtk_test_cxx_pre_args "${PROJECT_SOURCE_DIR}/Testing/with_xvfb.sh")
# Each test compares with ../Data/Baseline/<test name>.png (and <test name>_1.png ..., alternative
# baselines). VTK passes them as ExternalData references, which name files of the source tree in
# place: nothing is fetched or copied.
vtk_add_test_cxx(SparseGridRenderingCxxTests tests
  NO_DATA
  # The image compared is the one the passes completed, not a render of its own.
  -NoRerender
  TestSparseGridRayCastMapper.cxx
  TestSparseGridRayCastMapperModes.cxx)
vtk_test_cxx_executable(SparseGridRenderingCxxTests tests RENDERING_FACTORY)
target_compile_options(SparseGridRenderingCxxTests PRIVATE ${SPARSEGRID_WARNING_FLAGS})
