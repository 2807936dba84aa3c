# VTK-free numeric core: plain C++17, namespace sparsegrid.
add_library(sgcore STATIC
  sgEmbedding.cxx
  sgEvaluator.cxx
  sgFiles.cxx
  sgFormat.cxx
  sgHatTree.cxx
  sgLayout.cxx
  sgScenes.cxx
  sgMemory.cxx
  sgSGpp.cxx
  sgRefine.cxx
  sgSlice.cxx
  sgSparseGrid.cxx
  sgStatistics.cxx
  sgTasmanian.cxx)
add_library(SparseGrid::Core ALIAS sgcore)
target_include_directories(sgcore PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sparsegrid>)
target_compile_features(sgcore PUBLIC cxx_std_17)
find_package(Threads REQUIRED)
target_link_libraries(sgcore PUBLIC Threads::Threads)
set_target_properties(sgcore PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(sgcore PRIVATE ${SPARSEGRID_OPTIMIZE_FLAGS} ${SPARSEGRID_WARNING_FLAGS})
install(TARGETS sgcore EXPORT SparseGridVTK
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES sgEmbedding.h sgEvaluator.h sgFiles.h sgFormat.h sgHash.h sgHatTree.h sgLayout.h sgMemory.h sgParallel.h sgRefine.h sgScenes.h sgSGpp.h sgSlice.h sgSparseGrid.h sgStatistics.h sgTasmanian.h sgVolume.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sparsegrid)

if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()
