# bench_rasterize: our SPH rasteriser against openvdb::tools::ParticlesToLevelSet.
add_executable(bench_rasterize BenchRasterize.cc)
target_link_libraries(bench_rasterize PRIVATE sph::volume sph::warnings)
