find_package(GTest REQUIRED)
include(GoogleTest)

foreach(test_name TestLayout TestHierarchize TestEvaluator TestHardCases TestFormat TestInterop
    TestPointSet TestSlice TestStatistics)
  add_executable(${test_name} ${test_name}.cxx)
  target_link_libraries(${test_name} PRIVATE SparseGrid::Core GTest::gtest_main)
  target_compile_options(${test_name} PRIVATE ${SPARSEGRID_WARNING_FLAGS})
  gtest_discover_tests(${test_name} TEST_PREFIX "core." DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 600 LABELS core)
endforeach()

# The fuzz targets' seed corpus and every crash they ever found, replayed by the normal build.
set(fuzz_dir "${PROJECT_SOURCE_DIR}/Testing/Fuzz")
foreach(target read_grid:FuzzReadGrid volume:FuzzVolumeToSparseGrid read_sgpp:FuzzReadSGpp
    read_tasmanian:FuzzReadTasmanian)
  string(REPLACE ":" ";" parts "${target}")
  list(GET parts 0 name)
  list(GET parts 1 source)
  add_executable(Replay${source} "${fuzz_dir}/${source}.cxx" "${fuzz_dir}/FuzzReplay.cxx")
  target_link_libraries(Replay${source} PRIVATE SparseGrid::Core)
  target_compile_options(Replay${source} PRIVATE ${SPARSEGRID_WARNING_FLAGS})
  add_test(NAME core.fuzz_replay.${name}
    COMMAND Replay${source} "${fuzz_dir}/corpus/${name}" "${fuzz_dir}/regressions/${name}")
  set_tests_properties(core.fuzz_replay.${name} PROPERTIES LABELS core)
endforeach()
