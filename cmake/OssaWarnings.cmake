# ossa_warnings(target): the project's warning set; errors when OSSA_WERROR is on (CI).
function(ossa_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local -Wno-missing-field-initializers)
  if(OSSA_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
