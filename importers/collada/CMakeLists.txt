# Ossa::collada — the COLLADA importer plugin. Links only engine core/assets and
# pugixml; never sees the GPU. Also built as a loadable module (ossa_collada_plugin)
# exporting `ossa_create_importer` for ImporterRegistry::loadModule().
file(GLOB OSSA_COLLADA_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER OSSA_COLLADA_SOURCES EXCLUDE REGEX "plugin_entry\\.cpp$")
add_library(ossa_collada STATIC ${OSSA_COLLADA_SOURCES})
add_library(Ossa::collada ALIAS ossa_collada)
set_target_properties(ossa_collada PROPERTIES EXPORT_NAME collada)
target_include_directories(ossa_collada PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(ossa_collada PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ossa_collada PUBLIC Ossa::assets Ossa::core PRIVATE pugixml::static Threads::Threads)
ossa_warnings(ossa_collada)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/plugin_entry.cpp)
  add_library(ossa_collada_plugin MODULE ${CMAKE_CURRENT_SOURCE_DIR}/src/plugin_entry.cpp)
  target_link_libraries(ossa_collada_plugin PRIVATE ossa_collada)
  set_target_properties(ossa_collada_plugin PROPERTIES PREFIX "" OUTPUT_NAME ossa_collada_plugin)
  ossa_warnings(ossa_collada_plugin)
endif()
