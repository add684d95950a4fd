#pragma once
/// @file Meshes.h  Small meshes for the geometry tests, built by hand.

#include <geometry/TriangleMesh.h>


namespace sph::geometry::test {

/// The box [lo, hi] as 12 triangles on 8 vertices, counter-clockwise seen from outside.
inline TriangleMesh cube(const Vec3& lo = Vec3::Zero(), const Vec3& hi = Vec3::Ones()) {
    TriangleMesh m;
    for (int k = 0; k < 8; ++k)
        m.vertices.emplace_back(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                                k & 4 ? hi.z() : lo.z());
    // Two triangles a face, each quad (a, b, c, d) counter-clockwise seen from outside.
    const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& q : quads) {
        m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[1]), std::uint32_t(q[2])});
        m.triangles.push_back({std::uint32_t(q[0]), std::uint32_t(q[2]), std::uint32_t(q[3])});
    }
    return m;
}

/// @a m with every triangle its own three vertices (as an STL file has them).
inline TriangleMesh unshared(const TriangleMesh& m) {
    TriangleMesh out;
    for (const Triangle& t : m.triangles) {
        const auto base = std::uint32_t(out.vertices.size());
        for (std::uint32_t i : t)
            out.vertices.push_back(m.vertices[i]);
        out.triangles.push_back({base, base + 1, base + 2});
    }
    return out;
}

} // namespace sph::geometry::test
