# The pytest suite runs as one ctest per file so failures are named.
set(SPARSEGRID_TEST_PYTHON "${Python3_EXECUTABLE}" CACHE FILEPATH
  "Interpreter for the pytest suite (the venv that ./sgvis makes, with Tasmanian)")
file(GLOB SPARSEGRID_PYTESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_*.py")
foreach(test_file ${SPARSEGRID_PYTESTS})
  get_filename_component(test_name "${test_file}" NAME_WE)
  add_test(NAME "python.${test_name}"
    COMMAND "${SPARSEGRID_TEST_PYTHON}" -m pytest -q -p no:cacheprovider "${test_file}")
  set_tests_properties("python.${test_name}" PROPERTIES
    ENVIRONMENT "PYTHONPATH=${SPARSEGRID_PYTHON_DIR};PV_PLUGIN_PATH=${SPARSEGRID_PLUGIN_DIR};SPARSEGRID_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;LIBC_FATAL_STDERR_=1"
    TIMEOUT 900)
endforeach()
