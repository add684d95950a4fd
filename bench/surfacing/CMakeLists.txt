# Our marching cubes against openvdb::tools::volumeToMesh (docs/performance.md, "Surfacing").
add_executable(bench_surfacing BenchMeshers.cc)
target_link_libraries(bench_surfacing PRIVATE sph::surfacing benchmark::benchmark sph::warnings)

# Analytic frames (sphere, torus, two spheres) for `sph_surface --compare` in docs/surfacing.md.
add_executable(make_analytic_frames MakeAnalyticFrames.cc)
target_link_libraries(make_analytic_frames PRIVATE sph::surfacing sph::warnings)

# Alternating mc / vdb runs on the same grids: ratios robust to load from other jobs.
add_executable(paired_timing PairedTiming.cc)
target_link_libraries(paired_timing PRIVATE sph::surfacing sph::warnings)

# The isotropic against the anisotropic surface kernel (docs/surfacing.md, "Anisotropic kernels").
add_executable(measure_anisotropy MeasureAnisotropy.cc)
target_link_libraries(measure_anisotropy PRIVATE sph::solver sph::volume sph::surfacing sph::warnings)
