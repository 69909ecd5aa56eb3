# Ossa::engine — the engine library. Public headers under include/ossa/<module>/,
# sources under src/<module>/. Only src/gpu/ includes Vulkan (checked by the
# Arch.OnlyGpuIncludesVulkan test); public headers are Vulkan-free (pimpl).
file(GLOB_RECURSE OSSA_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(ossa_engine STATIC ${OSSA_ENGINE_SOURCES})
add_library(Ossa::engine ALIAS ossa_engine)
set_target_properties(ossa_engine PROPERTIES EXPORT_NAME engine OUTPUT_NAME ossa_engine)
target_include_directories(ossa_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(ossa_engine PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_RADIANS GLM_ENABLE_EXPERIMENTAL)
target_link_libraries(ossa_engine
  PUBLIC glm::glm
  PRIVATE Vulkan::Vulkan glfw PkgConfig::IMGUI PNG::PNG spdlog::spdlog fmt::fmt ${CMAKE_DL_LIBS} Threads::Threads)
target_include_directories(ossa_engine PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)

# ossa_image_oiio — the image codec module on OpenImageIO, loaded with dlopen()
# on first use (src/assets/image_codec.hpp says why). Building the engine builds it.
add_library(ossa_image_oiio MODULE ${CMAKE_CURRENT_SOURCE_DIR}/modules/image_oiio/oiio_codec.cpp)
set_target_properties(ossa_image_oiio PROPERTIES PREFIX "" OUTPUT_NAME ossa_image_oiio CXX_VISIBILITY_PRESET hidden)
target_include_directories(ossa_image_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ossa_image_oiio PRIVATE PkgConfig::OIIO)
ossa_warnings(ossa_image_oiio)
add_dependencies(ossa_engine ossa_image_oiio)
set(OSSA_IMAGE_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/ossa CACHE INTERNAL "where ossa_image_oiio.so is installed")
file(RELATIVE_PATH ossa_image_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_PREFIX}/${OSSA_IMAGE_MODULE_DIR})
set_property(SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/assets/image_io.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  OSSA_IMAGE_MODULE_NAME="ossa_image_oiio.so"
  OSSA_IMAGE_MODULE_FROM_BINDIR="${ossa_image_from_bindir}"
  OSSA_IMAGE_MODULE_INSTALLED="${CMAKE_INSTALL_PREFIX}/${OSSA_IMAGE_MODULE_DIR}/ossa_image_oiio.so"
  OSSA_IMAGE_MODULE_BUILT="$<TARGET_FILE:ossa_image_oiio>")
ossa_warnings(ossa_engine)
if(OSSA_SANITIZE)
  # An instrumented static library needs the sanitizer runtimes in whatever links
  # it, also a program built against the installed package.
  target_link_options(ossa_engine INTERFACE -fsanitize=address,undefined)
endif()

# GLSL in shaders/ -> SPIR-V words embedded as ossa_spv_<file>_<stage>[] (see engine/src/gpu/shaders.hpp).
file(GLOB OSSA_SHADER_SOURCES CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/shaders
  ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag ${PROJECT_SOURCE_DIR}/shaders/*.comp)
file(GLOB OSSA_SHADER_INCLUDES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.glsl)
ossa_embed_shaders(ossa_engine SOURCE_DIR ${PROJECT_SOURCE_DIR}/shaders SOURCES ${OSSA_SHADER_SOURCES} DEPENDS ${OSSA_SHADER_INCLUDES})
