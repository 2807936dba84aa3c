cmake_minimum_required(VERSION 3.16)
project(SparseGridVis VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
include(GNUInstallDirs)
include(CTest)

option(SPARSEGRID_NATIVE "Tune the numeric kernels for this machine's CPU (-march=native)" ON)
set(SPARSEGRID_OPTIMIZE_FLAGS -fopenmp-simd)
if(SPARSEGRID_NATIVE)
  list(APPEND SPARSEGRID_OPTIMIZE_FLAGS -march=native)
endif()

# Python packages are laid out under build/python so `source build/env.sh` can use them in place.
set(SPARSEGRID_PYTHON_DIR "${CMAKE_BINARY_DIR}/python")

add_subdirectory(Filters/Core)

find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG REQUIRED)
add_subdirectory(Python)

if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()

configure_file(cmake/env.sh.in "${CMAKE_BINARY_DIR}/env.sh" @ONLY)
