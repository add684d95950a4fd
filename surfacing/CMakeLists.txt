# sph::surfacing: VDB grids -> triangle meshes (our marching cubes, volumeToMesh as the
# reference), mesh files through assimp. See docs/surfacing.md.
add_library(sph_surfacing
    AnalyticGrids.cc
    FrameNames.cc
    MarchingCubes.cc
    McTables.cc
    MeshIO.cc
    MeshStats.cc
    Surfacer.cc
    VdbIO.cc
    VdbMesher.cc # the only translation unit including openvdb/tools/VolumeToMesh.h
)
add_library(sph::surfacing ALIAS sph_surfacing)
target_include_directories(sph_surfacing PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(sph_surfacing
    PUBLIC OpenVDB::openvdb TBB::tbb nlohmann_json::nlohmann_json
    PRIVATE assimp::assimp sph::warnings)
