# --- scene reader tests ---
add_executable(test_scene_reader TestSceneReader.cc)
target_link_libraries(test_scene_reader PRIVATE
    sph::solver nlohmann_json::nlohmann_json GTest::gtest_main sph::warnings)
target_compile_definitions(test_scene_reader PRIVATE
    SPH_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
    SPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(test_scene_reader)
# --- solver unit tests: kernels, neighbour grid, sampling, time step, forces, conservation,
# determinism (one executable per file) ---
foreach(unit Kernels ParticleFields NeighborGrid Partition Sampling Shapes MovingObstacles Flow TimeStep Forces Conservation Determinism Dfsph Settle
             Checkpoint)
    string(TOLOWER "${unit}" lower)
    set(target "test_solver_${lower}")
    add_executable(${target} Test${unit}.cc)
    target_link_libraries(${target} PRIVATE sph::solver GTest::gtest_main TBB::tbb sph::warnings)
    gtest_discover_tests(${target})
endforeach()
target_link_libraries(test_solver_checkpoint PRIVATE sph::test_support nlohmann_json::nlohmann_json)
target_link_libraries(test_solver_shapes PRIVATE sph::test_support)
# --- physics against analytic results and experiments (lead) ---
add_executable(test_solver_physics TestPhysics.cc)
target_link_libraries(test_solver_physics PRIVATE sph::solver GTest::gtest_main TBB::tbb sph::warnings)
# Its validation scenes and measurements are header code: optimised as the solver is, not at
# the other tests' -O1 (tests/CMakeLists.txt).
if(NOT SPH_SANITIZE)
    target_compile_options(test_solver_physics PRIVATE $<$<CONFIG:Release>:-O3>)
endif()
target_compile_definitions(test_solver_physics PRIVATE SPH_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
    SPH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Label `physics`: validation runs of seconds to minutes each (release: up to 20 s; under
# ASan up to 200 s); the sanitizer builds run the same code paths in the shorter solver tests.
gtest_discover_tests(test_solver_physics DISCOVERY_TIMEOUT 30 PROPERTIES LABELS physics)
