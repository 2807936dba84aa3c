# pybind11 module over the numeric core, installed as sparsegrid._core.
pybind11_add_module(_core MODULE sgPythonModule.cxx sgPythonRendering.cxx)
target_link_libraries(_core PRIVATE SparseGrid::Core SparseGrid::RenderCore)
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
