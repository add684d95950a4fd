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

} // namespace sph::surfacing::test
