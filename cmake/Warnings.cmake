# Warnings for the project's own targets: acumen_set_warnings(target)
function(acumen_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
                         -Wnon-virtual-dtor -Wimplicit-fallthrough -Wno-unused-parameter)
endfunction()
