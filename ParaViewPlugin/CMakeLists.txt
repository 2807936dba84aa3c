# The ParaView plugin: glue only. The VTK modules it serves are built by the top-level build.
paraview_add_plugin(SparseGridVis
  REQUIRED_ON_SERVER
  REQUIRED_ON_CLIENT
  VERSION "${PROJECT_VERSION}"
  XML_DOCUMENTATION OFF
  MODULES SparseGrid::Filters SparseGrid::Rendering
  SERVER_MANAGER_XML SparseGridVis.xml)
