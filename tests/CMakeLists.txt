# One GoogleTest executable per folder (tests mirror the source tree).
# Files are globbed, so adding a test file needs no edit here.
include(GoogleTest)

set(OSSA_CORPUS_DIR "${PROJECT_SOURCE_DIR}/../shared/corpus" CACHE PATH "The COLLADA conformance corpus")
set(OSSA_GLTF_CORPUS_DIR "${PROJECT_SOURCE_DIR}/../shared/corpus-gltf" CACHE PATH "The glTF 2.0 test corpus")

# Suites that run Vulkan (in-process or through the ossa program). Under ASan the CI
# preloads lavapipe so that LeakSanitizer can name its allocations (ossa.sh); the other
# suites drop that preload: with lavapipe preloaded, a CPU-only test that then dlopen()s
# the image codec module crashed LeakSanitizer's exit-time tracer on a stale dynamic-TLS
# slot (docs/reliability.md, section 8), and they have no use for the driver.
set(OSSA_VULKAN_TEST_SUITES render cli)

function(ossa_test_suite name)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${name} ${srcs} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_main.cpp)
  target_link_libraries(test_${name} PRIVATE Ossa::engine ${ARGN} GTest::gtest GTest::gmock)
  target_include_directories(test_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${name} PRIVATE
    OSSA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OSSA_CORPUS_DIR="${OSSA_CORPUS_DIR}"
    OSSA_GLTF_CORPUS_DIR="${OSSA_GLTF_CORPUS_DIR}"
    OSSA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  ossa_warnings(test_${name})
  set(no_driver_preload "")
  if(OSSA_SANITIZE AND NOT name IN_LIST OSSA_VULKAN_TEST_SUITES)
    set(no_driver_preload ENVIRONMENT_MODIFICATION "LD_PRELOAD=unset:")
  endif()
  gtest_discover_tests(test_${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OSSA_TEST_OUT=${CMAKE_CURRENT_BINARY_DIR}/out" ${no_driver_preload})
endfunction()

ossa_test_suite(core)
ossa_test_suite(ecs)
ossa_test_suite(anim)
ossa_test_suite(assets PNG::PNG JPEG::JPEG)
# jpeg_codec_test.cpp also decodes from memory (engine/src/assets/jpeg_codec.hpp).
target_include_directories(test_assets PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
ossa_test_suite(collada Ossa::collada)
# parse_numbers_test.cpp tests the importer's number parsers directly (no XML in them).
target_include_directories(test_collada PRIVATE ${PROJECT_SOURCE_DIR}/importers/collada/src)
ossa_test_suite(gltf Ossa::gltf nlohmann_json::nlohmann_json JPEG::JPEG)
# json_value_test.cpp tests the importer's own JSON parser directly, against nlohmann-json.
target_include_directories(test_gltf PRIVATE ${PROJECT_SOURCE_DIR}/importers/gltf/src)
ossa_test_suite(render Ossa::collada Ossa::gltf nlohmann_json::nlohmann_json)
# Allocations counted at malloc, on every thread (alloc/all_threads_alloc_test.cpp defines
# malloc and operator new for its executable): not under the sanitizers, which own malloc.
if(NOT OSSA_SANITIZE)
  ossa_test_suite(alloc Ossa::collada)
  # The windowed run (alloc/viewer_alloc_test.cpp): `ossa view` under a preloaded counter.
  if(OSSA_BUILD_APP AND TARGET ossa)
    add_library(ossa_test_malloc_count MODULE ${CMAKE_CURRENT_SOURCE_DIR}/support/malloc_count_preload.cpp)
    target_include_directories(ossa_test_malloc_count PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(ossa_test_malloc_count PRIVATE ${CMAKE_DL_LIBS})
    ossa_warnings(ossa_test_malloc_count)
    add_dependencies(test_alloc ossa ossa_test_malloc_count)
    target_compile_definitions(test_alloc PRIVATE OSSA_EXE="$<TARGET_FILE:ossa>"
      OSSA_X_SESSION="${CMAKE_CURRENT_SOURCE_DIR}/support/x-session.sh"
      OSSA_MALLOC_PRELOAD="$<TARGET_FILE:ossa_test_malloc_count>")
  endif()
endif()
# lod_error_test.cpp tests the render module's internal surface distance (render/lod_error.hpp).
target_include_directories(test_render PRIVATE ${PROJECT_SOURCE_DIR}/engine/src)
if(OSSA_BUILD_APP)
  ossa_test_suite(cli Ossa::collada Ossa::gltf PNG::PNG)
  if(TARGET test_cli)
    add_dependencies(test_cli ossa)
    # Window tests: each runs on its own X server (support/x-session.sh); one
    # runs under a window manager that never maps a window (support/stuck_wm.cpp).
    find_package(X11 REQUIRED)
    add_executable(ossa_test_stuck_wm ${CMAKE_CURRENT_SOURCE_DIR}/support/stuck_wm.cpp)
    target_link_libraries(ossa_test_stuck_wm PRIVATE X11::X11)
    ossa_warnings(ossa_test_stuck_wm)
    add_dependencies(test_cli ossa_test_stuck_wm)
    # The viewer's drop/--watch logic runs in the test itself (view_reload_test.cpp), CPU only.
    target_sources(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/app/view_reload.cpp ${PROJECT_SOURCE_DIR}/app/view_actions.cpp
                   ${PROJECT_SOURCE_DIR}/app/common.cpp ${PROJECT_SOURCE_DIR}/app/scene_setup.cpp
                   ${PROJECT_SOURCE_DIR}/app/anim_args.cpp)
    target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/app)
    target_link_libraries(test_cli PRIVATE glfw)
    # The glTF writer's round trip (tests/cli/gltf_sample_test.cpp).
    add_dependencies(test_cli ossa_to_gltf)
    target_compile_definitions(test_cli PRIVATE OSSA_TO_GLTF="$<TARGET_FILE:ossa_to_gltf>")
    # --retarget: common.cpp and view_reload.cpp fit clips with it (app/retarget_clips.cpp, JSON map files).
    target_sources(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/app/retarget_clips.cpp)
    target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
    target_compile_definitions(test_cli PRIVATE OSSA_EXE="$<TARGET_FILE:ossa>"
      OSSA_X_SESSION="${CMAKE_CURRENT_SOURCE_DIR}/support/x-session.sh"
      OSSA_STUCK_WM="$<TARGET_FILE:ossa_test_stuck_wm>")
  endif()
endif()

# Architecture: only engine/src/gpu includes Vulkan; importers never do.
add_test(NAME Arch.OnlyGpuIncludesVulkan
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_vulkan_includes.cmake)
# Every module includes only the modules it links (the table of engine/CMakeLists.txt).
get_property(ossa_layers GLOBAL PROPERTY OSSA_ENGINE_LAYERS)
string(REPLACE ";" "|" ossa_layers_arg "${ossa_layers}")
add_test(NAME Arch.ModuleIncludes
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} "-DLAYERS=${ossa_layers_arg}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_layering.cmake)

# The README's C++ example runs and writes a non-blank frame.
if(TARGET ossa_example_crowd)
  add_test(NAME Api.ReadmeExample
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ossa_example_crowd> -DMODEL=${PROJECT_SOURCE_DIR}/assets/character.dae
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/out/readme_example.png -P ${CMAKE_CURRENT_SOURCE_DIR}/support/run_example.cmake)
  add_test(NAME Docs.ReadmeShowsTheExample
    COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md -DEXAMPLE=${PROJECT_SOURCE_DIR}/examples/crowd.cpp
            -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_readme_example.cmake)
endif()
# The README's second example: a character walks with root motion while a masked layer waves.
if(TARGET ossa_example_walk_and_wave)
  add_test(NAME Api.ReadmeWalkAndWave
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ossa_example_walk_and_wave> -DMODEL=${PROJECT_SOURCE_DIR}/tests/data/walk_forward.gltf
            -P ${CMAKE_CURRENT_SOURCE_DIR}/support/run_walk_and_wave.cmake)
  add_test(NAME Docs.ReadmeShowsTheWalkAndWaveExample
    COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md -DEXAMPLE=${PROJECT_SOURCE_DIR}/examples/walk_and_wave.cpp
            -P ${CMAKE_CURRENT_SOURCE_DIR}/support/check_readme_example.cmake)
endif()

# find_package(Ossa) works from an installed tree.
add_test(NAME Package.InstallAndConsume
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/package
          -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/package/consumer -DMODEL=${PROJECT_SOURCE_DIR}/assets/character.dae
          -P ${CMAKE_CURRENT_SOURCE_DIR}/package/install_and_consume.cmake)
set_tests_properties(Package.InstallAndConsume PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# The image codec module is mapped only on first use (ImageCodec.* in test_assets).
if(TARGET test_assets)
  add_executable(ossa_image_codec_probe ${CMAKE_CURRENT_SOURCE_DIR}/support/image_codec_probe.cpp)
  target_link_libraries(ossa_image_codec_probe PRIVATE Ossa::engine JPEG::JPEG)
  target_include_directories(ossa_image_codec_probe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  ossa_warnings(ossa_image_codec_probe)
  add_dependencies(test_assets ossa_image_codec_probe)
  target_compile_definitions(test_assets PRIVATE OSSA_IMAGE_PROBE="$<TARGET_FILE:ossa_image_codec_probe>")
endif()

# ImporterRegistry::loadModule with the real COLLADA plugin module.
if(TARGET test_assets AND TARGET ossa_collada_plugin)
  add_dependencies(test_assets ossa_collada_plugin)
  target_compile_definitions(test_assets PRIVATE OSSA_COLLADA_PLUGIN="$<TARGET_FILE:ossa_collada_plugin>")
endif()
if(TARGET test_collada AND TARGET ossa_collada_plugin)
  add_dependencies(test_collada ossa_collada_plugin)
endif()

# tests/anim/keyed_sampling_test.cpp checks today's jobs against the frozen
# pre-issue-17 copy that bench_anim also times (bench/baseline_anim.cpp).
if(TARGET test_anim)
  target_sources(test_anim PRIVATE ${PROJECT_SOURCE_DIR}/bench/baseline_anim.cpp)
  target_include_directories(test_anim PRIVATE ${PROJECT_SOURCE_DIR}/bench)
endif()

# The glTF plugin as a loadable module (tests/gltf/corpus_smoke_test.cpp).
if(TARGET test_gltf AND TARGET ossa_gltf_plugin)
  add_dependencies(test_gltf ossa_gltf_plugin)
  target_compile_definitions(test_gltf PRIVATE OSSA_GLTF_PLUGIN="$<TARGET_FILE:ossa_gltf_plugin>")
endif()
