# tests/ mirrors the source tree: one Test<Thing>.cc per unit, registered with ctest.
# support/ (sph::test_support) comes first: the folders after it link it.
add_subdirectory(support)
foreach(dir geometry solver volume surfacing whitewater render tools dcc mpi)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
        add_subdirectory(${dir})
    endif()
endforeach()
