# SPH_SANITIZE: build every sphvdb target (libraries, tools, tests) with GCC/Clang sanitizers.
#   ""                   off (the default)
#   "address,undefined"  AddressSanitizer + LeakSanitizer + UndefinedBehaviorSanitizer
#   "thread"             ThreadSanitizer (cannot be combined with address)
# scripts/sanitize.sh configures build-asan/ and build-tsan/ with these and runs ctest
# (docs/robustness.md). Third-party libraries (OpenVDB, oneTBB, assimp, Mesa) come from Debian
# uninstrumented; only their inline header code that we instantiate is checked.
set(SPH_SANITIZE "" CACHE STRING
    "Sanitizers for every target: empty, \"address,undefined\" or \"thread\"")
set_property(CACHE SPH_SANITIZE PROPERTY STRINGS "" "address,undefined" "address" "undefined"
                                                 "thread")
if(NOT SPH_SANITIZE)
    return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "SPH_SANITIZE needs GCC or Clang, not ${CMAKE_CXX_COMPILER_ID}")
endif()

string(REPLACE "," ";" sph_sanitizers "${SPH_SANITIZE}")
foreach(s IN LISTS sph_sanitizers)
    if(NOT s MATCHES "^(address|undefined|thread)$")
        message(FATAL_ERROR "SPH_SANITIZE: unknown sanitizer '${s}' (address, undefined, thread)")
    endif()
endforeach()
if("thread" IN_LIST sph_sanitizers AND "address" IN_LIST sph_sanitizers)
    message(FATAL_ERROR "SPH_SANITIZE: thread and address cannot be combined")
endif()

# -O1 after the build type's -O3 (directory options come last on the command line): fast enough
# for the test suite, yet stack traces keep their inlined frames. -g1 is the line tables the
# reports need (file:line for every frame) without the variable descriptions of -g, which cost
# a third more compile time on the OpenVDB translation units. Frame pointers make the
# sanitizers' fast unwinder reliable.
set(sph_sanitize_flags -fsanitize=${SPH_SANITIZE} -O1 -g1 -fno-omit-frame-pointer)
if("undefined" IN_LIST sph_sanitizers)
    # GCC leaves float-cast-overflow out of "undefined": a NaN or huge position cast to a cell
    # or voxel index is undefined behaviour all the same. A finding aborts the test instead of
    # printing a line that nobody reads.
    list(APPEND sph_sanitize_flags -fsanitize=float-cast-overflow
                                   -fno-sanitize-recover=undefined,float-cast-overflow)
endif()
if("address" IN_LIST sph_sanitizers)
    # libstdc++'s cheap precondition checks (vector::operator[] bounds, front() on empty, ...):
    # out-of-bounds indexing inside a vector's capacity is invisible to ASan otherwise.
    # They do not change the ABI.
    list(APPEND sph_sanitize_flags -D_GLIBCXX_ASSERTIONS)
endif()
add_compile_options(${sph_sanitize_flags})
add_link_options(-fsanitize=${SPH_SANITIZE})  # the runtimes; extra -fsanitize= need none
message(STATUS "sphvdb: sanitizers ${SPH_SANITIZE} (${sph_sanitize_flags})")
