#pragma once
/// @file TriangleMesh.h
/// The indexed triangle mesh every mesher produces and every writer takes.

#include <array>
#include <cstdint>
#include <vector>

namespace sph::surfacing {

using Vec3f = std::array<float, 3>;
using Triangle = std::array<std::uint32_t, 3>;

/// Points in world units, one unit normal per point, triangles counter-clockwise seen from
/// outside the fluid (so the right-hand normal points out of it).
struct TriangleMesh {
    std::vector<Vec3f> points;
    std::vector<Vec3f> normals;
    std::vector<Triangle> triangles;

    bool empty() const { return triangles.empty(); }
};

} // namespace sph::surfacing
