# sph::test_support: what the end-to-end tests share: commands run with their output and exit
# status captured, scratch folders and file contents, the small disk of in_small_tmpfs.sh.
add_library(sph_test_support STATIC
    Commands.cc
    Files.cc
    SmallTmpfs.cc
)
add_library(sph::test_support ALIAS sph_test_support)
target_include_directories(sph_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sph_test_support PRIVATE
    SPH_TMPFS_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/in_small_tmpfs.sh"
    SPH_FAULTFS_LIB="$<TARGET_FILE:sph_faultfs>")
target_link_libraries(sph_test_support PRIVATE sph::warnings)
add_dependencies(sph_test_support sph_faultfs)

# The faultfs shim, preloaded into the tools under test (and the programs they start, such as
# ffmpeg) where no mount namespace can be made. Never instrumented: the sanitizer options of a
# sanitizer build are taken off, since it is loaded into uninstrumented programs as well.
add_library(sph_faultfs MODULE faultfs/FaultFs.cc)
set_target_properties(sph_faultfs PROPERTIES COMPILE_OPTIONS "" LINK_OPTIONS "" PREFIX "lib")
target_compile_options(sph_faultfs PRIVATE -O2 -fno-exceptions -fno-rtti)
target_link_libraries(sph_faultfs PRIVATE dl)

# The shim on its own: a full folder, a read-only folder, stdio and ofstream writers.
add_executable(test_faultfs faultfs/TestFaultFs.cc)
target_link_libraries(test_faultfs PRIVATE sph::test_support GTest::gtest_main sph::warnings)
target_compile_definitions(test_faultfs PRIVATE SPH_FAULTFS_LIB="$<TARGET_FILE:sph_faultfs>"
    SPH_FAULTFS_PROBE="$<TARGET_FILE:faultfs_probe>")
# The probe is the shim's test, not our code: uninstrumented like the shim (the tools under
# test show the shim working inside sanitizer builds).
add_executable(faultfs_probe faultfs/Probe.cc)
set_target_properties(faultfs_probe PROPERTIES COMPILE_OPTIONS "" LINK_OPTIONS "")
target_link_libraries(faultfs_probe PRIVATE sph::warnings)
add_dependencies(test_faultfs sph_faultfs faultfs_probe)
gtest_discover_tests(test_faultfs PROPERTIES LABELS support)
