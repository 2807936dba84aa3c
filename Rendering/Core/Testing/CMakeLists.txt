find_package(GTest REQUIRED)
include(GoogleTest)

foreach(test_name TestBlockEvaluator TestCompositing TestLook TestPassPlanner TestPixelOrder
    TestProxyGrid TestRayDistribution TestPreview TestRayWalker TestRenderModes)
  add_executable(${test_name} ${test_name}.cxx)
  target_link_libraries(${test_name} PRIVATE SparseGrid::RenderCore GTest::gtest_main)
  target_compile_options(${test_name} PRIVATE ${SPARSEGRID_WARNING_FLAGS})
  gtest_discover_tests(${test_name} TEST_PREFIX "render." DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600 LABELS rendering)
endforeach()
# Point sets for the walker's tests on adaptive grids.
foreach(test_name TestBlockEvaluator TestProxyGrid TestRayWalker)
  target_include_directories(${test_name} PRIVATE "${PROJECT_SOURCE_DIR}/Filters/Core/Testing")
endforeach()
