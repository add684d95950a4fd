# sph::volume: particles -> sparse OpenVDB grids (Rasterize.h) and frame files
# (FrameWriter.h, which tools include without pulling in OpenVDB).
add_library(sph_volume
    Collision.cc
    Collision.h
    Errors.h
    FrameWriter.cc
    FrameWriter.h
    ParticleView.h
    Points.cc
    Points.h
    Rasterize.cc
    Rasterize.h
    Surface.cc
    Surface.h
    VdbFile.cc
    VdbFile.h
)
add_library(sph::volume ALIAS sph_volume)
target_include_directories(sph_volume PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(sph_volume
    PUBLIC OpenVDB::openvdb TBB::tbb sph::geometry
    PRIVATE sph::version sph::warnings)
# One translation unit for the library (CMake's unity build): its sources all instantiate the
# same OpenVDB trees, parsed and compiled once instead of once a file (docs/robustness.md).
set_target_properties(sph_volume PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
