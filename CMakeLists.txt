cmake_minimum_required(VERSION 3.20)
project(sphvdb VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SPH_BUILD_TOOLS "Build the command-line tools" ON)
option(SPH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(SPH_BUILD_RENDER "Build the OpenGL viewer and renderer" ON)
option(SPH_NATIVE "Optimise for this machine's processor (-march=native)" ON)
option(SPH_BUILD_FUZZ "Only the libraries, instrumented, and fuzz/ (clang; scripts/fuzz.sh)" OFF)
option(SPH_MPI "Run the tools on mpirun's processes when Open MPI is found (docs/parallel.md)" ON)
if(SPH_BUILD_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        message(FATAL_ERROR "SPH_BUILD_FUZZ needs clang (CXX=clang++)")
    endif()
    set(SPH_BUILD_TESTS OFF)
    set(SPH_BUILD_TOOLS OFF)
    set(SPH_BUILD_BENCH OFF)
    set(SPH_BUILD_RENDER OFF)
    # ccache does not hash the ignorelist's contents: its checksum on the command line makes a
    # changed list recompile instead of reusing objects built with the old one.
    file(MD5 "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/sanitizer-ignorelist.txt" sph_ignorelist_md5)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
                 "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/sanitizer-ignorelist.txt")
    # -O1 -gline-tables-only (after RelWithDebInfo's -O2 -g, which they override): libFuzzer's
    # own recommended optimisation, and the file:line of every frame that a finding's stack
    # trace needs without the variables' descriptions (with GCC under ASan, -g cost an OpenVDB
    # translation unit a third more than -g1). The fuzz build compiles the OpenVDB libraries'
    # units once more: docs/robustness.md, "The cold CI's builds".
    add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=all
        "-fsanitize-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/sanitizer-ignorelist.txt"
        -DSPH_FUZZ_IGNORELIST_MD5=${sph_ignorelist_md5}
        -fno-omit-frame-pointer -O1 -gline-tables-only -Wno-unknown-warning-option)
    add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(SPH_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    add_compile_options(-march=native)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake"
                              "/usr/lib/x86_64-linux-gnu/cmake/OpenVDB")
include(SphWarnings)
include(SphSanitizers) # option SPH_SANITIZE; scripts/sanitize.sh

find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(OpenVDB REQUIRED)
find_package(assimp REQUIRED)
# MPI is optional: without it the tools are the one-process programs (cluster/Processes.h).
set(SPH_WITH_MPI OFF)
if(SPH_MPI AND NOT SPH_BUILD_FUZZ)
    set(MPI_CXX_SKIP_MPICXX ON) # the C API only, not the deprecated C++ bindings
    find_package(MPI COMPONENTS CXX)
    if(MPI_CXX_FOUND)
        set(SPH_WITH_MPI ON)
    endif()
endif()
message(STATUS "sphvdb: MPI ${SPH_WITH_MPI}")
# FindOpenVDB.cmake sets BUILD_SHARED_LIBS ON; our libraries are static.
set(BUILD_SHARED_LIBS OFF)

configure_file(cmake/Version.h.in "${CMAKE_CURRENT_BINARY_DIR}/generated/sph/Version.h" @ONLY)
add_library(sph_version INTERFACE)
target_include_directories(sph_version INTERFACE "${CMAKE_CURRENT_BINARY_DIR}/generated")
add_library(sph::version ALIAS sph_version)

# Pipeline stages, each depending only on the ones before it:
# geometry -> solver -> volume -> surfacing -> render (geometry: meshes, solids, motion);
# cluster (the processes of a run under mpirun, MPI behind one class) sits below them all;
# whitewater (spray, foam, bubbles from the frames) needs none of them.
add_subdirectory(cluster)
add_subdirectory(geometry)
add_subdirectory(solver)
add_subdirectory(volume)
add_subdirectory(surfacing)
add_subdirectory(whitewater)
if(SPH_BUILD_RENDER)
    add_subdirectory(render)
endif()

if(SPH_BUILD_TOOLS)
    find_package(CLI11 REQUIRED)
    add_subdirectory(tools)
    add_subdirectory(blender) # the Blender add-on's installable zip
endif()

if(SPH_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    include(GoogleTest)
    add_subdirectory(tests)
endif()

# The benchmark and validation programs of docs/performance.md and docs/validation.md are not
# part of `all`: no test runs them. `cmake --build build --target benchmarks` builds them;
# scripts/build.sh builds both, the quick start and scripts/test.sh build `all` only.
add_custom_target(benchmarks)
if(SPH_BUILD_BENCH)
    find_package(benchmark REQUIRED)
    add_subdirectory(bench EXCLUDE_FROM_ALL)
endif()

if(SPH_BUILD_FUZZ)
    add_subdirectory(fuzz)
endif()
