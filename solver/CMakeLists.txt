# sph::solver: particles, kernels, neighbour search, forces, time stepping, scenes.
# No OpenVDB here (its headers cost about a minute per translation unit).
add_library(sph_solver
    Checkpoint.cc
    Density.cc
    NeighborGrid.cc
    Partition.cc
    Sampling.cc
    Flow.cc
    Shapes.cc
    Simulation.cc
    Slabs.cc
    forces/ExternalForces.cc
    forces/Registry.cc
    forces/SurfaceTension.cc
    forces/Viscosity.cc
    pressure/Registry.cc
    pressure/Dfsph.cc
    pressure/Wcsph.cc
)
add_library(sph::solver ALIAS sph_solver)
target_include_directories(sph_solver PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(sph_solver
    PUBLIC sph::geometry sph::cluster Eigen3::Eigen TBB::tbb
    PRIVATE sph::warnings)
# --- scene reader (SceneReader.cc and friends) ---
target_sources(sph_solver PRIVATE
    SceneParams.cc
    SceneReader.cc
)
target_link_libraries(sph_solver PRIVATE nlohmann_json::nlohmann_json)
