# pybind11 module over the numeric core, installed as sparsegrid._core.
pybind11_add_module(_core MODULE sgPythonModule.cxx sgPythonInterop.cxx sgPythonLook.cxx sgPythonRendering.cxx)
target_link_libraries(_core PRIVATE SparseGrid::Core SparseGrid::RenderCore)
target_compile_options(_core PRIVATE ${SPARSEGRID_WARNING_FLAGS})
# pybind11 links with plain -flto, for which GCC warns "lto-wrapper: warning: using serial
# compilation of N LTRANS jobs" (no -W option names it). One partition is one job, no warning.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_link_options(_core PRIVATE -flto-partition=one)
endif()
set_target_properties(_core PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY "${SPARSEGRID_PYTHON_DIR}/sparsegrid")

# The pure-Python part of the package is copied beside the extension at build time.
file(GLOB SPARSEGRID_PY_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/sparsegrid/*.py")
set(copied)
foreach(py ${SPARSEGRID_PY_FILES})
  get_filename_component(name "${py}" NAME)
  set(out "${SPARSEGRID_PYTHON_DIR}/sparsegrid/${name}")
  add_custom_command(OUTPUT "${out}" COMMAND ${CMAKE_COMMAND} -E copy "${py}" "${out}" DEPENDS "${py}")
  list(APPEND copied "${out}")
endforeach()
add_custom_target(sparsegrid_python ALL DEPENDS ${copied})

install(TARGETS _core LIBRARY DESTINATION "${SPARSEGRID_PYTHON_SITE}/sparsegrid")
install(FILES ${SPARSEGRID_PY_FILES} DESTINATION "${SPARSEGRID_PYTHON_SITE}/sparsegrid")

# Build facts for the benchmarks' records (sparsegrid.build_info()), written as Python literals.
function(sparsegrid_python_list out)
  set(items)
  foreach(item ${ARGN})
    string(REPLACE "\\" "\\\\" item "${item}")
    string(REPLACE "\"" "\\\"" item "${item}")
    list(APPEND items "\"${item}\"")
  endforeach()
  list(JOIN items ", " items)
  set(${out} "[${items}]" PARENT_SCOPE)
endfunction()
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
separate_arguments(cxx_flags UNIX_COMMAND "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type}}")
get_directory_property(directory_options COMPILE_OPTIONS)
sparsegrid_python_list(sparsegrid_kernel_flags_py ${cxx_flags} ${directory_options} ${SPARSEGRID_OPTIMIZE_FLAGS})
sparsegrid_python_list(sparsegrid_arch_flags_py ${SPARSEGRID_ARCH_FLAGS})
set(sparsegrid_sanitize_py False)
if(SPARSEGRID_SANITIZE)
  set(sparsegrid_sanitize_py True)
endif()
configure_file(sparsegrid/_build.py.in "${SPARSEGRID_PYTHON_DIR}/sparsegrid/_build.py" @ONLY)
install(FILES "${SPARSEGRID_PYTHON_DIR}/sparsegrid/_build.py" DESTINATION "${SPARSEGRID_PYTHON_SITE}/sparsegrid")
