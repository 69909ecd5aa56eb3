# ossa_make_sample: writes the sample character (COLLADA + texture), see docs/sample.md.
# Links Ossa::engine (writePng, writeFileAtomic, math), pugixml (XML writing) and
# CLI11 (flags); never the COLLADA importer.
find_package(CLI11 REQUIRED)
add_executable(ossa_make_sample ${CMAKE_CURRENT_SOURCE_DIR}/make_sample.cpp)
target_link_libraries(ossa_make_sample PRIVATE Ossa::engine pugixml::pugixml CLI11::CLI11)
ossa_warnings(ossa_make_sample)

# ossa_gltf_writer: ModelAsset -> glTF 2.0 (.gltf + .bin or .glb), tool code for
# ossa_to_gltf, the import benchmark's large glTF and the tests' fixtures.
add_library(ossa_gltf_writer STATIC ${CMAKE_CURRENT_SOURCE_DIR}/gltf_writer.cpp)
target_link_libraries(ossa_gltf_writer PUBLIC Ossa::engine PRIVATE nlohmann_json::nlohmann_json)
target_include_directories(ossa_gltf_writer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
ossa_warnings(ossa_gltf_writer)
# ossa_to_gltf: imports a COLLADA file and writes it as glTF (assets/character.gltf, docs/sample.md).
add_executable(ossa_to_gltf ${CMAKE_CURRENT_SOURCE_DIR}/to_gltf.cpp)
target_link_libraries(ossa_to_gltf PRIVATE ossa_gltf_writer Ossa::collada)
ossa_warnings(ossa_to_gltf)
