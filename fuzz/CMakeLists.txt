# libFuzzer targets (scripts/fuzz.sh; docs/robustness.md). Configured only with SPH_BUILD_FUZZ,
# which instruments every library with ASan, UBSan and libFuzzer's coverage (clang only).
foreach(target scene vdb points)
    add_executable(fuzz_${target})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${target} PRIVATE sph::warnings)
endforeach()
target_sources(fuzz_scene PRIVATE FuzzScene.cc)
target_link_libraries(fuzz_scene PRIVATE sph::solver)
target_sources(fuzz_vdb PRIVATE FuzzVdb.cc)
target_link_libraries(fuzz_vdb PRIVATE sph::surfacing)
target_sources(fuzz_points PRIVATE FuzzPoints.cc)
# sph::surfacing for the checked chunk readers, as in sph_surface and sph_whitewater.
target_link_libraries(fuzz_points PRIVATE sph::volume sph::whitewater sph::surfacing)
