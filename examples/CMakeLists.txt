# The README's C++ example, built and run as a test (Api.ReadmeExample).
add_executable(ossa_example_crowd crowd.cpp)
target_link_libraries(ossa_example_crowd PRIVATE Ossa::engine Ossa::collada)
ossa_warnings(ossa_example_crowd)
# The README's second example: root motion and a masked layer (Api.ReadmeWalkAndWave).
add_executable(ossa_example_walk_and_wave walk_and_wave.cpp)
target_link_libraries(ossa_example_walk_and_wave PRIVATE Ossa::engine Ossa::collada Ossa::gltf)
ossa_warnings(ossa_example_walk_and_wave)
