cmake_minimum_required(VERSION 3.16)
project(SparseGridVis VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)
include(CTest)
set(BUILD_SHARED_LIBS ON)

option(SPARSEGRID_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(SPARSEGRID_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
# Compiler warnings of the project's own code: every target built from our sources adds
# SPARSEGRID_WARNING_FLAGS (the code that VTK and ParaView generate for Python, client-server
# wrapping and the plugin does not). SPARSEGRID_WERROR makes them errors: ./sgvis test and CI turn
# it on, a user's build leaves it off, so that a newer compiler's new warning stops no one's build.
option(SPARSEGRID_WERROR "Make compiler warnings in the project's code errors (./sgvis test turns it on)" OFF)
set(SPARSEGRID_WARNING_FLAGS)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set(SPARSEGRID_WARNING_FLAGS -Wall -Wextra)
  if(SPARSEGRID_WERROR)
    list(APPEND SPARSEGRID_WARNING_FLAGS -Werror)
  endif()
endif()
# Flags of the numeric kernels (sgcore, sgrender): SIMD pragmas and the instruction set that
# SPARSEGRID_ARCH picks.
include(cmake/sgArch.cmake)
set(SPARSEGRID_SIMD_FLAGS -fopenmp-simd)
set(SPARSEGRID_OPTIMIZE_FLAGS ${SPARSEGRID_SIMD_FLAGS} ${SPARSEGRID_ARCH_FLAGS})

find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
# The sparsegrid package has the same layout in the build tree and under an install prefix, so
# `source build/env.sh` uses the build in place.
set(SPARSEGRID_PYTHON_SITE
  "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
set(SPARSEGRID_PYTHON_DIR "${CMAKE_BINARY_DIR}/${SPARSEGRID_PYTHON_SITE}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
# Relative, so an install tree works wherever it is put: libraries find each other in lib/, Python
# modules (lib/pythonX.Y/site-packages/sparsegrid) and the plugin (lib/paraview-5.11/plugins/X) find lib/.
set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/../../..")

add_subdirectory(Filters/Core)
add_subdirectory(Rendering/Core)

# VTK modules, built against ParaView 5.11's bundled VTK 9.2 (never Debian's libvtk9-dev).
option(SPARSEGRID_BUILD_PARAVIEW_PLUGIN "Build the SparseGridVis ParaView plugin" ON)
set(sparsegrid_vtk_components CommonCore CommonDataModel CommonExecutionModel CommonMath CommonMisc
  IOCore ParallelCore RenderingCore RenderingVolume WrappingPythonCore)
if(SPARSEGRID_BUILD_PARAVIEW_PLUGIN)
  # The plugin's GUI part (continuous refinement) links pqComponents, whose link closure reaches
  # these VTK modules: requesting them finds the system libraries they wrap (Qt 5 development
  # files, libxml2, HDF5, NetCDF, Boost), which ParaView's config does not request itself.
  list(APPEND sparsegrid_vtk_components GUISupportQt libxml2 hdf5 netcdf xdmf3)
endif()
# The VTK modules' own regression tests (<Module>/Testing: their TEST_DEPENDS).
if(BUILD_TESTING)
  set(sparsegrid_vtk_tests ON)
  list(APPEND sparsegrid_vtk_components FiltersModeling IOImage RenderingOpenGL2 TestingCore
    TestingRendering)
else()
  set(sparsegrid_vtk_tests OFF)
endif()
find_package(VTK 9.2 REQUIRED
  COMPONENTS ${sparsegrid_vtk_components}
  HINTS "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/paraview-5.11/vtk")
vtk_module_find_modules(sparsegrid_module_files
  "${CMAKE_CURRENT_SOURCE_DIR}/Filters" "${CMAKE_CURRENT_SOURCE_DIR}/IO"
  "${CMAKE_CURRENT_SOURCE_DIR}/Rendering")
vtk_module_scan(
  MODULE_FILES ${sparsegrid_module_files}
  REQUEST_MODULES SparseGrid::Filters SparseGrid::IO SparseGrid::Rendering
  PROVIDES_MODULES sparsegrid_modules
  ENABLE_TESTS ${sparsegrid_vtk_tests})
vtk_module_build(
  MODULES ${sparsegrid_modules}
  INSTALL_EXPORT SparseGridVTK
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/SparseGridVis"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/sparsegrid"
  VERSION "${PROJECT_VERSION}")
vtk_module_wrap_python(
  MODULES ${sparsegrid_modules}
  TARGET SparseGrid::PythonModules
  INSTALL_EXPORT SparseGridVTKPython
  PYTHON_PACKAGE "sparsegrid"
  MODULE_DESTINATION "${SPARSEGRID_PYTHON_SITE}"
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/SparseGridVis"
  BUILD_STATIC OFF
  INSTALL_HEADERS OFF)

find_package(pybind11 CONFIG REQUIRED)
add_subdirectory(Python)

# The ParaView plugin.
if(SPARSEGRID_BUILD_PARAVIEW_PLUGIN)
  find_package(ParaView 5.11 REQUIRED
    COMPONENTS RemotingCore RemotingServerManager RemotingViews pqComponents)
  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/ParaViewPlugin/paraview.plugin"
    PROVIDES_PLUGINS sparsegrid_plugins
    ENABLE_BY_DEFAULT ON)
  set(SPARSEGRID_PLUGIN_SUBDIR "paraview-5.11/plugins")
  paraview_plugin_build(
    PLUGINS ${sparsegrid_plugins}
    LIBRARY_SUBDIRECTORY "${SPARSEGRID_PLUGIN_SUBDIR}"
    TARGET SparseGrid::ParaViewPlugins)
  set(SPARSEGRID_PLUGIN_DIR "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/${SPARSEGRID_PLUGIN_SUBDIR}/SparseGridVis")
endif()


if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()

configure_file(cmake/env.sh.in "${CMAKE_BINARY_DIR}/env.sh" @ONLY)
