# tests/ mirrors the source tree: one Test<Thing>.cc per unit, registered with ctest.
# support/ (sph::test_support) comes first: the folders after it link it.
# The test programs' own code at -O1 in Release builds, after the build type's -O3 (directory
# options come last): their translation units, which instantiate GoogleTest's and OpenVDB's
# templates, compile in 50 to 60% of the time (docs/robustness.md, "The cold CI's builds").
# The libraries and tools keep -O3; inline and template code that a test program's own
# objects also instantiate may run as the test's -O1 copy there, and the same inline
# arithmetic may round differently in a test file than in a library (fused multiply-adds), so
# tests compare such results within roundings. test_solver_physics, whose validation runs are
# header code (solver/validation/), sets -O3 again. Sanitizer builds compile everything at
# -O1 (cmake/SphSanitizers.cmake).
if(NOT SPH_SANITIZE)
    add_compile_options($<$<CONFIG:Release>:-O1>)
endif()
add_subdirectory(support)
foreach(dir geometry solver volume surfacing whitewater render tools dcc mpi)
    if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
        add_subdirectory(${dir})
    endif()
endforeach()
