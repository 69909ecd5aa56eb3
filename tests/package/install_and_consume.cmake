# Installs the build into a temporary prefix, configures and builds the
# consumer project against it, and runs it on the sample character.
set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix} RESULT_VARIABLE r OUTPUT_QUIET)
if(r)
  message(FATAL_ERROR "cmake --install failed: ${r}")
endif()
foreach(f bin/ossa lib/ossa/ossa_image_oiio.so include/ossa/gpu/gpu.hpp include/ossa/collada/collada_importer.hpp share/ossa/shaders/skinned.vert
          lib/cmake/Ossa/OssaConfig.cmake)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# The installed program finds the installed image codec module (<bindir>/../lib/ossa),
# ahead of the build tree's.
execute_process(COMMAND ${prefix}/bin/ossa --version RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(r OR NOT out MATCHES "image codec: OpenImageIO [^\n]*[(]${prefix}/lib/ossa/ossa_image_oiio[.]so[)]")
  message(FATAL_ERROR "the installed ossa does not load the installed image codec (${r}):\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SRC} -B ${WORK}/build -G Ninja -DCMAKE_PREFIX_PATH=${prefix}
  RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(r)
  message(FATAL_ERROR "configuring the consumer failed:\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK}/build RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(r)
  message(FATAL_ERROR "building the consumer failed:\n${out}\n${err}")
endif()
# The consumer lives outside the prefix: point it at the installed codec module.
execute_process(COMMAND ${CMAKE_COMMAND} -E env OSSA_IMAGE_MODULE=${prefix}/lib/ossa/ossa_image_oiio.so
                        ${WORK}/build/consumer ${MODEL} ${WORK}/consumer.png RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(r)
  message(FATAL_ERROR "the consumer failed (${r}):\n${out}\n${err}")
endif()
message(STATUS "${out}")
