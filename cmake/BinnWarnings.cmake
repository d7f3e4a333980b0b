# binn_set_warnings(TARGET): the project's warning set, errors when BINN_WERROR is on.
function(binn_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion $<$<BOOL:${BINN_WERROR}>:-Werror>)
  if(BINN_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()
