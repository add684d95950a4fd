#pragma once
// Small grids and checks shared by the surfacing tests.

#include <surfacing/MeshStats.h>
#include <surfacing/TriangleMesh.h>

#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace sph::surfacing::test {

inline openvdb::FloatGrid::Ptr emptyFog(double voxelSize = 1.0) {
    openvdb::initialize();
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(voxelSize));
    grid->setGridClass(openvdb::GRID_FOG_VOLUME);
    grid->setName("density");
    return grid;
}

/// Closed, consistently oriented, no degenerate triangle, no two vertices at one place.
inline ::testing::AssertionResult isCleanClosedMesh(const TriangleMesh& mesh) {
    const EdgeReport r = edgeReport(mesh);
    if (!r.watertight()) {
        return ::testing::AssertionFailure()
               << "boundary " << r.boundaryEdges << ", non-manifold " << r.nonManifoldEdges
               << ", misoriented " << r.misorientedEdges << ", degenerate "
               << r.degenerateTriangles;
    }
    std::vector<Vec3f> sorted = mesh.points;
    std::sort(sorted.begin(), sorted.end());
    if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
        return ::testing::AssertionFailure() << "duplicate vertex positions";
    }
    for (const Triangle& t : mesh.triangles) {
        for (std::uint32_t v : t) {
            if (v >= mesh.points.size())
                return ::testing::AssertionFailure() << "bad index";
        }
    }
    if (mesh.normals.size() != mesh.points.size()) {
        return ::testing::AssertionFailure() << "normals missing";
    }
    return ::testing::AssertionSuccess();
}

/// Removes the scratch directories when the test program exits.
struct ScratchDirs {
    std::vector<std::filesystem::path> dirs;
    ~ScratchDirs() {
        std::error_code ec;
        for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
    }
};

/// A fresh empty directory under the system temp directory, removed at exit.
inline std::filesystem::path scratchDir(const std::string& name) {
    static ScratchDirs all;
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("sph_surfacing_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    all.dirs.push_back(dir);
    return dir;
}

} // namespace sph::surfacing::test
