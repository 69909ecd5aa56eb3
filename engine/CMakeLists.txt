# The engine: one static library per module, public headers under
# include/ossa/<module>/, sources under src/<module>/. Each module links only the
# modules it may use (tests/support/check_layering.cmake checks the includes of
# every module against the same table, as the test Arch.ModuleIncludes):
#
#   core    (GLM, logging)                    ossa_core
#   ecs     -> core                           ossa_ecs
#   assets  -> core  (libpng, libjpeg inside) ossa_assets   (importers link only this and core)
#   scene   -> ecs, assets, core              ossa_scene    (components; header-only)
#   anim    -> scene, ecs, assets, core       ossa_anim     (nlohmann-json inside: the graph reader)
#   gpu     -> assets, core  (Vulkan inside)  ossa_gpu      (the only module that includes Vulkan)
#   render  -> every module above             ossa_render   (meshoptimizer inside)
#
# Ossa::engine is all of them.
set(OSSA_ENGINE_MODULES core ecs assets scene anim gpu render CACHE INTERNAL "engine modules, bottom up")

# ossa_engine_module(NAME [DEPS module...] [PRIVATE lib...])
function(ossa_engine_module name)
  cmake_parse_arguments(M "" "" "DEPS;PRIVATE" ${ARGN})
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  set(deps)
  foreach(d ${M_DEPS})
    list(APPEND deps ossa_${d})
  endforeach()
  if(srcs)
    add_library(ossa_${name} STATIC ${srcs})
    target_include_directories(ossa_${name} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_include_directories(ossa_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(ossa_${name} PUBLIC ${deps} PRIVATE ${M_PRIVATE})
    ossa_warnings(ossa_${name})
  else()
    add_library(ossa_${name} INTERFACE)
    target_include_directories(ossa_${name} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(ossa_${name} INTERFACE ${deps})
  endif()
  add_library(Ossa::${name} ALIAS ossa_${name})
  set_target_properties(ossa_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ossa_${name})
  # The same table drives the include check (Arch.ModuleIncludes).
  string(REPLACE ";" "," deps_csv "${M_DEPS}")
  set_property(GLOBAL APPEND PROPERTY OSSA_ENGINE_LAYERS "${name}:${deps_csv}")
endfunction()

ossa_engine_module(core PRIVATE spdlog::spdlog fmt::fmt Threads::Threads)
target_link_libraries(ossa_core PUBLIC glm::glm)
target_compile_definitions(ossa_core PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)
ossa_engine_module(ecs DEPS core)
ossa_engine_module(assets DEPS core PRIVATE PNG::PNG JPEG::JPEG ${CMAKE_DL_LIBS})
ossa_engine_module(scene DEPS ecs assets core)
ossa_engine_module(anim DEPS scene ecs assets core PRIVATE nlohmann_json::nlohmann_json)
ossa_engine_module(gpu DEPS assets core PRIVATE Vulkan::Vulkan glfw PkgConfig::IMGUI)
ossa_engine_module(render DEPS anim gpu scene ecs assets core PRIVATE meshoptimizer::meshoptimizer Threads::Threads)

add_library(ossa_engine INTERFACE)
add_library(Ossa::engine ALIAS ossa_engine)
set_target_properties(ossa_engine PROPERTIES EXPORT_NAME engine)
target_link_libraries(ossa_engine INTERFACE ossa_render)

# ossa_image_oiio — the image codec module on OpenImageIO, loaded with dlopen()
# on first use (src/assets/image_codec.hpp says why). Building the engine builds it.
add_library(ossa_image_oiio MODULE ${CMAKE_CURRENT_SOURCE_DIR}/modules/image_oiio/oiio_codec.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/assets/image_downscale.cpp)
set_target_properties(ossa_image_oiio PROPERTIES PREFIX "" OUTPUT_NAME ossa_image_oiio CXX_VISIBILITY_PRESET hidden)
target_include_directories(ossa_image_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ossa_image_oiio PRIVATE PkgConfig::OIIO)
ossa_warnings(ossa_image_oiio)
add_dependencies(ossa_assets ossa_image_oiio)
set(OSSA_IMAGE_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/ossa CACHE INTERNAL "where ossa_image_oiio.so is installed")
file(RELATIVE_PATH ossa_image_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${OSSA_IMAGE_MODULE_DIR})
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/assets/image_io.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  OSSA_IMAGE_MODULE_NAME="ossa_image_oiio.so"
  OSSA_IMAGE_MODULE_FROM_BINDIR="${ossa_image_from_bindir}"
  OSSA_IMAGE_MODULE_INSTALLED="${CMAKE_INSTALL_PREFIX}/${OSSA_IMAGE_MODULE_DIR}/ossa_image_oiio.so"
  OSSA_IMAGE_MODULE_BUILT="$<TARGET_FILE:ossa_image_oiio>")
if(OSSA_SANITIZE)
  # An instrumented static library needs the sanitizer runtimes in whatever links
  # it, also a program built against the installed package.
  target_link_options(ossa_core INTERFACE -fsanitize=address,undefined)
endif()

# GLSL in shaders/ -> SPIR-V words embedded as ossa_spv_<file>_<stage>[] (see engine/src/gpu/shaders.hpp).
file(GLOB OSSA_SHADER_SOURCES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/shaders
  ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag ${PROJECT_SOURCE_DIR}/shaders/*.comp)
file(GLOB OSSA_SHADER_INCLUDES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
ossa_embed_shaders(ossa_gpu SOURCE_DIR ${PROJECT_SOURCE_DIR}/shaders SOURCES ${OSSA_SHADER_SOURCES} DEPENDS ${OSSA_SHADER_INCLUDES})
