add_executable(bench_solver BenchSolver.cc)
target_link_libraries(bench_solver PRIVATE sph::solver TBB::tbb sph::warnings)
add_executable(validate_dam_break ValidateDamBreak.cc)
target_link_libraries(validate_dam_break PRIVATE sph::solver TBB::tbb sph::warnings)
