# sph::surfacing tests: analytic grids built in code, both meshers, file formats, the CLI.
add_executable(sph_surfacing_tests
    SurfacingTestsUnit.cc # includes the .cc files below: one translation unit
    TestAnalyticShapes.cc
    TestFrameNames.cc
    TestMarchingCubes.cc
    TestMcTables.cc
    TestMeshIO.cc
    TestSmoothing.cc
    TestSphSurfaceCli.cc
    TestVdbIO.cc
)
target_link_libraries(sph_surfacing_tests PRIVATE sph::surfacing sph::test_support assimp::assimp
                                                  GTest::gtest_main sph::warnings)
if(TARGET sph_surface)
    target_compile_definitions(sph_surfacing_tests PRIVATE
        SPH_SURFACE_EXE="$<TARGET_FILE:sph_surface>")
    add_dependencies(sph_surfacing_tests sph_surface)
endif()
gtest_discover_tests(sph_surfacing_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS surfacing)
set_source_files_properties(TestAnalyticShapes.cc TestFrameNames.cc TestMarchingCubes.cc
    TestMcTables.cc TestMeshIO.cc TestSmoothing.cc TestSphSurfaceCli.cc TestVdbIO.cc
    PROPERTIES HEADER_FILE_ONLY ON)
# GCC warns of test fixtures in anonymous namespaces once their files are included.
target_compile_options(sph_surfacing_tests PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)

# Hostile input: corrupt copies of real frames (written by sph::volume) in-process and through
# sph_surface.
add_executable(sph_surfacing_corrupt_tests TestCorruptFrames.cc)
target_link_libraries(sph_surfacing_corrupt_tests PRIVATE sph::surfacing sph::volume
                                                          sph::test_support assimp::assimp
                                                          GTest::gtest_main sph::warnings)
if(TARGET sph_surface)
    target_compile_definitions(sph_surfacing_corrupt_tests PRIVATE
        SPH_SURFACE_EXE="$<TARGET_FILE:sph_surface>")
    add_dependencies(sph_surfacing_corrupt_tests sph_surface)
    gtest_discover_tests(sph_surfacing_corrupt_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS surfacing)
endif()

# sph_surface into a full disk and a read-only folder (a small tmpfs in a private mount
# namespace, tests/support/in_small_tmpfs.sh).
if(TARGET sph_surface)
    add_executable(sph_surfacing_output_tests TestOutputFailures.cc)
    target_link_libraries(sph_surfacing_output_tests PRIVATE sph::surfacing sph::test_support
                                                             assimp::assimp GTest::gtest_main
                                                             sph::warnings)
    target_compile_definitions(sph_surfacing_output_tests PRIVATE
        SPH_SURFACE_EXE="$<TARGET_FILE:sph_surface>")
    add_dependencies(sph_surfacing_output_tests sph_surface)
    gtest_discover_tests(sph_surfacing_output_tests DISCOVERY_TIMEOUT 60
                         PROPERTIES LABELS surfacing)
endif()

# The checked OpenVDB chunk readers (surfacing/OpenVdbChunkGuard.cc): interposed, reading what
# OpenVDB writes, refusing chunks whose size disagrees with the node, in-process and through
# sph_surface.
add_executable(sph_openvdb_chunk_guard_tests TestOpenVdbChunkGuard.cc)
target_link_libraries(sph_openvdb_chunk_guard_tests PRIVATE sph::surfacing sph::test_support GTest::gtest_main
                                                            sph::warnings)
if(TARGET sph_surface)
    target_compile_definitions(sph_openvdb_chunk_guard_tests PRIVATE
        SPH_SURFACE_EXE="$<TARGET_FILE:sph_surface>")
    add_dependencies(sph_openvdb_chunk_guard_tests sph_surface)
endif()
gtest_discover_tests(sph_openvdb_chunk_guard_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS surfacing)
