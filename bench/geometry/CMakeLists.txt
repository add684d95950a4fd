# Mesh shapes: making a solid of a large mesh and sampling fluid and boundaries with it.
add_executable(bench_mesh_sampling BenchMeshSampling.cc)
target_link_libraries(bench_mesh_sampling PRIVATE sph::solver sph::geometry sph::warnings)
