#pragma once
/// @file Meshes.h  Small meshes for the geometry tests, built by hand.

#include <geometry/TriangleMesh.h>

#include <cmath>
#include <map>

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

/// A unit sphere about @a c of radius @a r: an icosahedron subdivided @a levels times.
inline TriangleMesh icosphere(int levels, const Vec3& c = Vec3::Zero(), float r = 1.0f) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                      {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                      {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& p : v)
        p.normalize();
    std::vector<Triangle> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                               {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                               {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                               {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
        const auto middle = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end())
                return it->second;
            v.push_back((v[a] + v[b]).normalized());
            return mid[key] = std::uint32_t(v.size() - 1);
        };
        std::vector<Triangle> g;
        for (const Triangle& x : f) {
            const std::uint32_t a = middle(x[0], x[1]), b = middle(x[1], x[2]),
                                cc = middle(x[2], x[0]);
            g.push_back({x[0], a, cc});
            g.push_back({x[1], b, a});
            g.push_back({x[2], cc, b});
            g.push_back({a, b, cc});
        }
        f.swap(g);
    }
    TriangleMesh m;
    for (const auto& p : v)
        m.vertices.push_back(c + r * p.cast<float>());
    m.triangles = f;
    return m;
}

} // namespace sph::geometry::test
