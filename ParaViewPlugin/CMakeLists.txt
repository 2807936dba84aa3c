# The ParaView plugin: glue only. SparseGrid::Filters, SparseGrid::IO and SparseGrid::Rendering are
# built by the top-level build; the ParaView-only representation module is built here.
vtk_module_scan(
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  REQUEST_MODULES SparseGrid::Representation
  PROVIDES_MODULES sparsegrid_representation_modules)
vtk_module_build(
  MODULES ${sparsegrid_representation_modules}
  PACKAGE SparseGridRepresentation
  INSTALL_EXPORT SparseGridRepresentation
  ENABLE_WRAPPING ON
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/SparseGridVis"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/sparsegrid")

# GUI only: keeps rendering a view while one of its Sparse Grid Volumes refines.
paraview_plugin_add_auto_start(
  CLASS_NAME pqSparseGridRefinement
  STARTUP onStartup
  SHUTDOWN onShutdown
  INTERFACES refinement_interfaces
  SOURCES refinement_sources)

paraview_add_plugin(SparseGridVis
  REQUIRED_ON_SERVER
  REQUIRED_ON_CLIENT
  VERSION "${PROJECT_VERSION}"
  XML_DOCUMENTATION OFF
  MODULES SparseGrid::Filters SparseGrid::IO SparseGrid::Rendering SparseGrid::Representation
  SERVER_MANAGER_XML SparseGridVis.xml SparseGridVolume.xml SparseGridSettings.xml
  UI_INTERFACES ${refinement_interfaces}
  SOURCES GUI/pqSparseGridRefinement.cxx GUI/pqSparseGridRefinement.h
    GUI/pqSparseGridProgressBar.cxx GUI/pqSparseGridProgressBar.h ${refinement_sources})
target_include_directories(SparseGridVis PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/GUI")
# Warnings on the plugin's own sources, not on those that paraview_add_plugin and moc generate.
set_source_files_properties(GUI/pqSparseGridRefinement.cxx GUI/pqSparseGridProgressBar.cxx
  PROPERTIES COMPILE_OPTIONS "${SPARSEGRID_WARNING_FLAGS}")

# Python sees the representation's own methods (statistics) as sparsegrid.SparseGridRepresentation.
vtk_module_wrap_python(
  MODULES SparseGrid::Representation
  TARGET SparseGrid::RepresentationPython
  INSTALL_EXPORT SparseGridRepresentationPython
  PYTHON_PACKAGE "sparsegrid"
  MODULE_DESTINATION "${SPARSEGRID_PYTHON_SITE}"
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/SparseGridVis"
  BUILD_STATIC OFF
  INSTALL_HEADERS OFF)
