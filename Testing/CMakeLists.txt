# The pytest suite runs as one ctest per file so failures are named, each under an X server of its
# own (with_xvfb.sh). A file names the parts it tests in a "# ctest labels: ..." line (core, filters,
# rendering, paraview, mpi, benchmarks, setup), and runs pick tests by label (./sgvis test --sanitize).
set(SPARSEGRID_TEST_PYTHON "${Python3_EXECUTABLE}" CACHE FILEPATH
  "Interpreter for the pytest suite (the venv that ./sgvis makes, with Tasmanian)")
file(GLOB SPARSEGRID_PYTESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_*.py")
foreach(test_file ${SPARSEGRID_PYTESTS})
  get_filename_component(test_name "${test_file}" NAME_WE)
  file(STRINGS "${test_file}" label_line REGEX "^# ctest labels: " LIMIT_COUNT 1)
  if(NOT label_line)
    message(FATAL_ERROR "${test_file} has no '# ctest labels: ...' line")
  endif()
  string(REGEX REPLACE "^# ctest labels: *" "" labels "${label_line}")
  string(REGEX REPLACE " +" ";" labels "${labels}")
  add_test(NAME "python.${test_name}"
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/with_xvfb.sh"
      "${SPARSEGRID_TEST_PYTHON}" -m pytest -q -p no:cacheprovider "${test_file}")
  set_tests_properties("python.${test_name}" PROPERTIES
    LABELS "python;${labels}"
    ENVIRONMENT "PYTHONPATH=${SPARSEGRID_PYTHON_DIR};PV_PLUGIN_PATH=${SPARSEGRID_PLUGIN_DIR};SPARSEGRID_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;LIBC_FATAL_STDERR_=1"
    TIMEOUT 1800)
endforeach()

add_subdirectory(Performance)
