# A tiny project built against the installed Ossa package (Package.InstallAndConsume).
cmake_minimum_required(VERSION 3.25)
project(OssaConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Ossa 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE Ossa::engine Ossa::collada)
