# sph::volume tests: one executable, compiled as one translation unit (CMake's unity build):
# every file instantiates the same OpenVDB trees (docs/robustness.md, CI times).
add_executable(test_volume TestRasterize.cc TestFrameWriter.cc TestSurface.cc TestPoints.cc
    TestCollision.cc)
target_link_libraries(test_volume PRIVATE sph::volume sph::version sph::warnings GTest::gtest_main)
set_target_properties(test_volume PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
gtest_discover_tests(test_volume DISCOVERY_TIMEOUT 60)
