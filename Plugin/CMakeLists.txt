# The ParaView plugin: server-manager proxies for the MultiMaterial::Filters classes.
# The module itself is built once at the top level; the plugin only names it.
paraview_add_plugin(MultiMaterialMeshing
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES MultiMaterial::Filters
  SERVER_MANAGER_XML MultiMaterialMeshing.xml
  XML_DOCUMENTATION OFF)
