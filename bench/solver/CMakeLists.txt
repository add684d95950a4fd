add_executable(bench_solver BenchSolver.cc)
target_link_libraries(bench_solver PRIVATE sph::solver TBB::tbb sph::warnings)
