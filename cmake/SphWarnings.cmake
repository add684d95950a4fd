# Warnings for every sphvdb target (link sph::warnings PRIVATE).
add_library(sph_warnings INTERFACE)
target_compile_options(sph_warnings INTERFACE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow=local -Wno-unused-parameter>)
add_library(sph::warnings ALIAS sph_warnings)
