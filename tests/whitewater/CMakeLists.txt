# sph::whitewater tests: each generation criterion on a tiny input, the motion of each kind,
# determinism, the point cloud file.
add_executable(test_whitewater TestWhitewater.cc)
target_link_libraries(test_whitewater PRIVATE sph::whitewater TBB::tbb sph::warnings GTest::gtest_main)
gtest_discover_tests(test_whitewater DISCOVERY_TIMEOUT 60)
