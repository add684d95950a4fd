# sph::volume: particles -> sparse OpenVDB grids (Rasterize.h) and frame files
# (FrameWriter.h, which tools include without pulling in OpenVDB).
add_library(sph_volume
    VolumeUnit.cc # includes the .cc files below: the library is one translation unit
    Anisotropy.cc
    Anisotropy.h
    Collision.cc
    Collision.h
    Errors.h
    FrameWriter.cc
    FrameWriter.h
    LeafKey.h
    ParticleView.h
    Points.cc
    Points.h
    Rasterize.cc
    Rasterize.h
    Surface.cc
    Surface.h
    SurfaceCrossings.cc
    SurfaceCrossings.h
    VdbFile.cc
    VdbFile.h
    VdbStructure.cc
    VdbStructure.h
)
add_library(sph::volume ALIAS sph_volume)
target_include_directories(sph_volume PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(sph_volume
    PUBLIC OpenVDB::openvdb TBB::tbb sph::geometry
    PRIVATE Eigen3::Eigen sph::version sph::warnings)
# errno is never read; without it GCC can vectorise sqrt (Anisotropy.cc). Results are unchanged.
target_compile_options(sph_volume PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)
set_source_files_properties(Anisotropy.cc Collision.cc FrameWriter.cc Points.cc Rasterize.cc Surface.cc
    SurfaceCrossings.cc VdbFile.cc VdbStructure.cc PROPERTIES HEADER_FILE_ONLY ON)
