find_package(GTest REQUIRED)
include(GoogleTest)

foreach(test_name TestLayout TestHierarchize TestEvaluator TestHardCases TestFormat)
  add_executable(${test_name} ${test_name}.cxx)
  target_link_libraries(${test_name} PRIVATE SparseGrid::Core GTest::gtest_main)
  gtest_discover_tests(${test_name} TEST_PREFIX "core." DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600)
endforeach()
