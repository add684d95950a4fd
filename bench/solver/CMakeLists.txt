add_executable(bench_solver BenchSolver.cc)
target_link_libraries(bench_solver PRIVATE sph::solver TBB::tbb sph::warnings)
add_executable(bench_moving_obstacle BenchMovingObstacle.cc)
target_link_libraries(bench_moving_obstacle PRIVATE sph::solver TBB::tbb sph::warnings)
# Validation runs behind docs/validation.md (the tests use the same solver/validation/ headers).
add_executable(validate_dam_break ValidateDamBreak.cc)
target_link_libraries(validate_dam_break PRIVATE sph::solver TBB::tbb sph::warnings)
target_compile_definitions(validate_dam_break PRIVATE
    SPH_VALIDATION_DATA="${CMAKE_SOURCE_DIR}/tests/data/validation")
add_executable(validate_resting_column ValidateRestingColumn.cc)
target_link_libraries(validate_resting_column PRIVATE sph::solver TBB::tbb sph::warnings)
add_executable(validate_sloshing ValidateSloshing.cc)
target_link_libraries(validate_sloshing PRIVATE sph::solver TBB::tbb sph::warnings)
