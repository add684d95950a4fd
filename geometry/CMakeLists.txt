# sph::geometry: the bottom layer. Triangle meshes and their files, solids (box, sphere,
# cylinder, mesh: bounds, signed distance, inside, closest point), rigid motion (pose and
# velocity at a time). No OpenVDB, no solver.
add_library(sph_geometry
    MeshFile.cc
    MeshSolid.cc
    OptionText.cc
    PlyReader.cc
    PosedSolid.cc
    RigidMotion.cc
    Solids.cc
    TriangleMesh.cc
)
add_library(sph::geometry ALIAS sph_geometry)
target_include_directories(sph_geometry PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(sph_geometry
    PUBLIC Eigen3::Eigen
    PRIVATE assimp::assimp nlohmann_json::nlohmann_json sph::warnings)
