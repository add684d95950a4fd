# sph::volume tests: one executable per unit.
foreach(test Rasterize FrameWriter Surface Points)
    add_executable(test_volume_${test} Test${test}.cc)
    target_link_libraries(test_volume_${test} PRIVATE sph::volume sph::version sph::warnings
                          GTest::gtest_main)
    gtest_discover_tests(test_volume_${test} DISCOVERY_TIMEOUT 60)
endforeach()
