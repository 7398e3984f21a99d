# nmc_set_warnings(target): the project's warning set; errors with NMC_WERROR.
function(nmc_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused
    -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough)
  if(NMC_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
