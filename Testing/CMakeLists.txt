# The pytest suite runs as one ctest per file so failures are named, each under an X server of its
# own (with_xvfb.sh). Test files sit beside the modules they test (<Module>/Testing/Python), the
# cross-cutting ones (install, setup, benchmarks, hosts) here in Python/; their helpers are the
# package Python/sgtesting. A file names the parts it tests in a "# ctest labels: ..." line (core,
# filters, io, rendering, paraview, mpi, large, benchmarks, setup, install, multihost), and runs pick
# tests by label (./sgvis test --sanitize).
set(SPARSEGRID_TEST_PYTHON "${Python3_EXECUTABLE}" CACHE FILEPATH
  "Interpreter for the pytest suite (the venv that ./sgvis makes, with Tasmanian)")

# Until ctest has timed the tests on a machine (build/Testing/Temporary/CTestCostData.txt) it
# starts them in the order of their COST: the files of these labels first (rough seconds on two
# cores), so that a long file started last does not leave the other core idle at the end.
set(SPARSEGRID_LABEL_COSTS benchmarks=300 multihost=200 paraview=100 large=100 setup=60 mpi=50)

# Registers every test_*.py in the given folders as the ctest python.<file name>; names must be
# unique over all folders.
function(sparsegrid_add_pytests)
  foreach(folder ${ARGN})
    file(GLOB test_files CONFIGURE_DEPENDS "${folder}/test_*.py")
    foreach(test_file ${test_files})
      get_filename_component(test_name "${test_file}" NAME_WE)
      if(TEST "python.${test_name}")
        message(FATAL_ERROR "${test_file}: another folder has a ${test_name}.py (ctest names are python.<file name>)")
      endif()
      file(STRINGS "${test_file}" label_line REGEX "^# ctest labels: " LIMIT_COUNT 1)
      if(NOT label_line)
        message(FATAL_ERROR "${test_file} has no '# ctest labels: ...' line")
      endif()
      string(REGEX REPLACE "^# ctest labels: *" "" labels "${label_line}")
      string(REGEX REPLACE " +" ";" labels "${labels}")
      set(cost 10)
      foreach(label_cost ${SPARSEGRID_LABEL_COSTS})
        string(REPLACE "=" ";" label_cost "${label_cost}")
        list(GET label_cost 0 label)
        list(GET label_cost 1 label_seconds)
        if(label IN_LIST labels AND label_seconds GREATER cost)
          set(cost ${label_seconds})
        endif()
      endforeach()
      # A file whose tests all skipped ends with status 77 (conftest.py), which ctest reports as
      # "Skipped", not as passed.
      add_test(NAME "python.${test_name}"
        COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/with_xvfb.sh"
          "${SPARSEGRID_TEST_PYTHON}" -m pytest -q -p no:cacheprovider --all-skipped-status=77 "${test_file}")
      # PYTHONPATH: the built package and the tests' helpers (sgtesting).
      set_tests_properties("python.${test_name}" PROPERTIES
        LABELS "python;${labels}"
        ENVIRONMENT "PYTHONPATH=${SPARSEGRID_PYTHON_DIR}:${CMAKE_CURRENT_SOURCE_DIR}/Python;PV_PLUGIN_PATH=${SPARSEGRID_PLUGIN_DIR};SPARSEGRID_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;LIBC_FATAL_STDERR_=1"
        SKIP_RETURN_CODE 77
        COST ${cost}
        TIMEOUT 1800)
    endforeach()
  endforeach()
endfunction()

sparsegrid_add_pytests(
  "${PROJECT_SOURCE_DIR}/Filters/Testing/Python"
  "${PROJECT_SOURCE_DIR}/IO/Testing/Python"
  "${PROJECT_SOURCE_DIR}/Rendering/Testing/Python"
  "${PROJECT_SOURCE_DIR}/ParaViewPlugin/Testing/Python"
  "${CMAKE_CURRENT_SOURCE_DIR}/Python")

# The code must be formatted as .clang-format and ruff.toml say (./sgvis format applies both).
add_test(NAME lint COMMAND "${SPARSEGRID_TEST_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/lint.py")
set_tests_properties(lint PROPERTIES LABELS lint)

add_subdirectory(Performance)
