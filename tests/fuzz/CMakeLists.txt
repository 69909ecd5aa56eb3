# libFuzzer targets (OSSA_FUZZ=ON, clang only). scripts/fuzz.sh configures a
# separate build-fuzz/ with clang++ and
#   CMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined
# so every library the target links is instrumented for coverage; only the
# fuzz executable itself links the libFuzzer driver (-fsanitize=fuzzer).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(STATUS "OSSA_FUZZ: ${CMAKE_CXX_COMPILER_ID} is not Clang; fuzz targets skipped (use scripts/fuzz.sh)")
  return()
endif()

add_executable(fuzz_collada ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_collada.cpp)
# The importer and what it links (assets, core): the fuzz build compiles no GPU code.
target_link_libraries(fuzz_collada PRIVATE Ossa::collada)
target_compile_options(fuzz_collada PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
target_link_options(fuzz_collada PRIVATE -fsanitize=fuzzer,address,undefined)

# The glTF importer (importers/gltf), when it is part of the build.
if(TARGET Ossa::gltf)
  add_executable(fuzz_gltf ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_gltf.cpp)
  target_link_libraries(fuzz_gltf PRIVATE Ossa::gltf)
  target_compile_options(fuzz_gltf PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(fuzz_gltf PRIVATE -fsanitize=fuzzer,address,undefined)
endif()

# The JPEG decoder from memory (engine/src/assets/jpeg_codec.hpp). Registered
# only: scripts/fuzz.sh's timed run does not include it (run it by hand).
add_executable(fuzz_jpeg ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_jpeg.cpp)
target_link_libraries(fuzz_jpeg PRIVATE Ossa::assets)
target_include_directories(fuzz_jpeg PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
target_compile_options(fuzz_jpeg PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
target_link_options(fuzz_jpeg PRIVATE -fsanitize=fuzzer,address,undefined)
