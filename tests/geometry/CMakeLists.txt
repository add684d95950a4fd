# sph::geometry: meshes, mesh files, solids.
add_executable(test_geometry TestTriangleMesh.cc TestSolids.cc TestMeshSolid.cc TestMeshFile.cc
    TestRigidMotion.cc)
target_link_libraries(test_geometry PRIVATE sph::geometry sph::test_support GTest::gtest_main
    sph::warnings)
gtest_discover_tests(test_geometry PROPERTIES LABELS geometry)
