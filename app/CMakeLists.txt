# The `ossa` program: view, render, inspect, pose.
file(GLOB OSSA_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ossa ${OSSA_APP_SOURCES})
target_link_libraries(ossa PRIVATE Ossa::engine Ossa::collada Ossa::gltf CLI11::CLI11 nlohmann_json::nlohmann_json glfw
                      PkgConfig::IMGUI fmt::fmt)
target_compile_definitions(ossa PRIVATE OSSA_VERSION="${PROJECT_VERSION}")
ossa_warnings(ossa)
install(TARGETS ossa RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
