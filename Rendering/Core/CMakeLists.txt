# VTK-free rendering core: the progressive pixel order, its distribution over ranks and threads,
# preview reconstruction and the ray caster. Namespace sparsegrid, static library sgrender.
add_library(sgrender STATIC
  sgBlockEvaluator.cxx
  sgBlockTable.cxx
  sgCompositing.cxx
  sgCubic.cxx
  sgLook.cxx
  sgMatrix.cxx
  sgPassPlanner.cxx
  sgPixelOrder.cxx
  sgPreview.cxx
  sgProxyGrid.cxx
  sgRayCaster.cxx
  sgRayDistribution.cxx
  sgRayModes.cxx
  sgRayWalker.cxx
  sgTransferFunction.cxx)
add_library(SparseGrid::RenderCore ALIAS sgrender)
target_include_directories(sgrender PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sparsegrid>)
target_compile_features(sgrender PUBLIC cxx_std_17)
target_link_libraries(sgrender PUBLIC SparseGrid::Core)
set_target_properties(sgrender PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_options(sgrender PRIVATE ${SPARSEGRID_OPTIMIZE_FLAGS} ${SPARSEGRID_WARNING_FLAGS})
install(TARGETS sgrender EXPORT SparseGridVTK ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES sgBlockEvaluator.h sgBlockTable.h sgCompositing.h sgCubic.h sgLook.h sgMatrix.h sgPassPlanner.h sgPixelOrder.h sgPreview.h sgProxyGrid.h sgRayCaster.h sgRayDistribution.h sgRayWalker.h
  sgTransferFunction.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sparsegrid)

if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()
