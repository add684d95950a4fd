# tests/ mirrors the source tree: one Test<Thing>.cc per unit, registered with ctest.
# support/ (sph::test_support) comes first: the folders after it link it.
# The test programs' own code at -O1, after the Release build type's -O3 (directory options
# come last): their translation units, which instantiate GoogleTest's and OpenVDB's templates,
# compile in about 60% of the time (docs/robustness.md, "Cold CI"), and what they run is
# mostly the libraries' and tools' code, which keeps -O3. test_solver_physics, whose
# validation runs are header code (solver/validation/), sets -O3 again. Sanitizer builds
# already compile everything at -O1 (cmake/SphSanitizers.cmake).
set(sph_tests_at_o1 OFF)
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT SPH_SANITIZE)
    set(sph_tests_at_o1 ON)
    add_compile_options(-O1)
endif()
add_subdirectory(support)
foreach(dir geometry solver volume surfacing whitewater render tools dcc mpi)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
        add_subdirectory(${dir})
    endif()
endforeach()
