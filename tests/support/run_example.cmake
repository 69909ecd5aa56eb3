# Runs the README example and checks it wrote a PNG of plausible size.
file(REMOVE ${OUT})
execute_process(COMMAND ${EXE} ${MODEL} ${OUT} RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(r)
  message(FATAL_ERROR "example failed (${r}): ${out} ${err}")
endif()
if(NOT EXISTS ${OUT})
  message(FATAL_ERROR "example wrote no image")
endif()
file(SIZE ${OUT} size)
# A blank 640x360 frame compresses to a few hundred bytes; six textured characters do not.
if(size LESS 20000)
  message(FATAL_ERROR "example image is suspiciously small (${size} bytes): blank?")
endif()
# Six characters sharing one mesh: one instanced draw per level of detail in use.
if(NOT out MATCHES "^([0-9]+) draws for ([0-9]+) levels of detail" OR NOT CMAKE_MATCH_1 EQUAL CMAKE_MATCH_2)
  message(FATAL_ERROR "six characters sharing one mesh should be one instanced draw per level of detail: ${out}")
endif()
message(STATUS "${out}")
