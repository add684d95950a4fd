# Google Benchmark programs; see docs/performance.md for the commands and results.
foreach(b geometry solver volume surfacing)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${b}/CMakeLists.txt")
        add_subdirectory(${b})
        # Not in `all` (the top-level CMakeLists.txt): the `benchmarks` target builds them.
        get_property(targets DIRECTORY ${b} PROPERTY BUILDSYSTEM_TARGETS)
        if(targets)
            add_dependencies(benchmarks ${targets})
        endif()
    endif()
endforeach()
