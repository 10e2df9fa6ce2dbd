# One plugin, one XML: every proxy is described in the root paraview_plugin.xml.
paraview_add_plugin(BubbleFlow
  VERSION "${PROJECT_VERSION}"
  MODULES BubbleFlow::Filters BubbleFlow::Readers
  SERVER_MANAGER_XML "${PROJECT_SOURCE_DIR}/paraview_plugin.xml")
