# The README's C++ example, built and run as a test (Api.ReadmeExample).
add_executable(ossa_example_crowd crowd.cpp)
target_link_libraries(ossa_example_crowd PRIVATE Ossa::engine Ossa::collada)
ossa_warnings(ossa_example_crowd)
