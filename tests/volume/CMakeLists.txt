# sph::volume tests: one executable, one translation unit (VolumeTestsUnit.cc includes the test
# files): every file instantiates the same OpenVDB trees (docs/robustness.md, CI times).
add_executable(test_volume VolumeTestsUnit.cc TestRasterize.cc TestFrameWriter.cc TestSurface.cc
    TestPoints.cc TestCollision.cc TestAnisotropy.cc)
set_source_files_properties(TestRasterize.cc TestFrameWriter.cc TestSurface.cc TestPoints.cc
    TestCollision.cc TestAnisotropy.cc PROPERTIES HEADER_FILE_ONLY ON)
target_link_libraries(test_volume PRIVATE sph::volume Eigen3::Eigen sph::version sph::warnings GTest::gtest_main)
# GCC warns of test fixtures in anonymous namespaces once their files are included.
target_compile_options(test_volume PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-subobject-linkage>)
gtest_discover_tests(test_volume DISCOVERY_TIMEOUT 60)
