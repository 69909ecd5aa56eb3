# ossa_embed_shaders(target SOURCES a.vert b.frag ...)
# Compiles each GLSL file to SPIR-V with glslangValidator at build time and
# embeds the words into a generated C++ source as
#   const std::uint32_t ossa_spv_<name>_<stage>[]; const std::size_t ..._size;
# A GLSL error fails the build with glslang's message.
function(ossa_embed_shaders target)
  cmake_parse_arguments(ARG "" "SOURCE_DIR" "SOURCES;DEPENDS" ${ARGN})
  if(NOT ARG_SOURCE_DIR)
    set(ARG_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/spv)
  file(MAKE_DIRECTORY ${gen_dir})
  set(outputs)
  foreach(src ${ARG_SOURCES})
    get_filename_component(name ${src} NAME)
    string(REPLACE "." "_" sym ${name})
    set(out ${gen_dir}/${sym}.cpp)
    add_custom_command(
      OUTPUT ${out}
      COMMAND ${GLSLANG_VALIDATOR} --quiet -V --target-env vulkan1.1 --vn ossa_spv_${sym}
              -I${ARG_SOURCE_DIR} -o ${gen_dir}/${sym}.h ${ARG_SOURCE_DIR}/${src}
      COMMAND ${CMAKE_COMMAND} -DIN=${gen_dir}/${sym}.h -DOUT=${out} -DSYM=ossa_spv_${sym}
              -P ${PROJECT_SOURCE_DIR}/cmake/OssaWrapSpv.cmake
      DEPENDS ${ARG_SOURCE_DIR}/${src} ${ARG_DEPENDS} ${PROJECT_SOURCE_DIR}/cmake/OssaWrapSpv.cmake
      COMMENT "glslangValidator ${src}"
      VERBATIM)
    list(APPEND outputs ${out})
  endforeach()
  target_sources(${target} PRIVATE ${outputs})
endfunction()
