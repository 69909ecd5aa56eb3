# Runs the README's walk-and-wave example on tests/data/walk_forward.gltf (the hips travel
# 1.2 m per 1 s loop): after 2.25 s the character stands 2.7 m down +Z, and the masked wave
# turns the spine.
execute_process(COMMAND ${EXE} ${MODEL} walk wave spine RESULT_VARIABLE r OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(r)
  message(FATAL_ERROR "example failed (${r}): ${out} ${err}")
endif()
if(NOT out MATCHES "stands at (-?[0-9.]+) (-?[0-9.]+) (-?[0-9.]+)")
  message(FATAL_ERROR "no position in: ${out}")
endif()
if(CMAKE_MATCH_3 LESS 2.699 OR CMAKE_MATCH_3 GREATER 2.701)
  message(FATAL_ERROR "root motion should have moved the character 2.7 m: ${out}")
endif()
if(NOT out MATCHES "turns spine ([0-9.]+) degrees" OR CMAKE_MATCH_1 LESS 10)
  message(FATAL_ERROR "the masked wave should turn the spine: ${out}")
endif()
message(STATUS "${out}")
