# Google Benchmark programs; see docs/performance.md for the commands and results.
foreach(b geometry solver volume surfacing)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${b}/CMakeLists.txt")
        add_subdirectory(${b})
    endif()
endforeach()
