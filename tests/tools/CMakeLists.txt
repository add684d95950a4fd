# --- sph_sim as a user runs it: resume after kill -9, refusing mixed runs, --overwrite,
# changed scenes, full disks (tools/sph_sim) ---
add_executable(test_sph_sim_cli TestSimResume.cc TestSimOutputs.cc TestSimObstacles.cc
    TestWhitewaterCli.cc SimTestSupport.cc)
target_link_libraries(test_sph_sim_cli PRIVATE sph::test_support sph::geometry sph_sim_run
    GTest::gtest_main sph::warnings)
target_compile_definitions(test_sph_sim_cli PRIVATE SPH_SIM_EXE="$<TARGET_FILE:sph_sim>"
    SPH_WHITEWATER_EXE="$<TARGET_FILE:sph_whitewater>")
add_dependencies(test_sph_sim_cli sph_sim sph_whitewater)
gtest_discover_tests(test_sph_sim_cli PROPERTIES LABELS tools)
