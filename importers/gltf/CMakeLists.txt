# Ossa::gltf — the glTF 2.0 importer plugin. Links only engine core/assets (its
# own JSON parser and walker, so every error carries a JSON pointer; see
# docs/gltf.md and docs/plugins.md); never sees the GPU. Also built as a loadable module
# (ossa_gltf_plugin) exporting `ossa_create_importer` for ImporterRegistry::loadModule().
file(GLOB OSSA_GLTF_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER OSSA_GLTF_SOURCES EXCLUDE REGEX "plugin_entry\\.cpp$")
add_library(ossa_gltf STATIC ${OSSA_GLTF_SOURCES})
add_library(Ossa::gltf ALIAS ossa_gltf)
set_target_properties(ossa_gltf PROPERTIES EXPORT_NAME gltf)
target_include_directories(ossa_gltf PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(ossa_gltf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ossa_gltf PUBLIC Ossa::assets Ossa::core)
ossa_warnings(ossa_gltf)

add_library(ossa_gltf_plugin MODULE ${CMAKE_CURRENT_SOURCE_DIR}/src/plugin_entry.cpp)
target_link_libraries(ossa_gltf_plugin PRIVATE ossa_gltf)
set_target_properties(ossa_gltf_plugin PROPERTIES PREFIX "" OUTPUT_NAME ossa_gltf_plugin)
ossa_warnings(ossa_gltf_plugin)
