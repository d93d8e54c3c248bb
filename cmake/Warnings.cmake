# Warnings for the project's own targets: acumen_set_warnings(target)
# GCC (the default preset) and clang (the debug/fuzz preset) spell the local-shadowing warning
# differently.
function(acumen_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(shadow -Wshadow-uncaptured-local)
  else()
    set(shadow -Wshadow=local)
  endif()
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic ${shadow}
                         -Wnon-virtual-dtor -Wimplicit-fallthrough -Wno-unused-parameter)
endfunction()
