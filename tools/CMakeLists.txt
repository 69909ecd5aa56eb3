# ossa_make_sample: writes the sample character (COLLADA + texture), see docs/sample.md.
# Links Ossa::engine (writePng, writeFileAtomic, math), pugixml (XML writing) and
# CLI11 (flags); never the COLLADA importer.
find_package(CLI11 REQUIRED)
add_executable(ossa_make_sample ${CMAKE_CURRENT_SOURCE_DIR}/make_sample.cpp)
target_link_libraries(ossa_make_sample PRIVATE Ossa::engine pugixml::pugixml CLI11::CLI11)
ossa_warnings(ossa_make_sample)
