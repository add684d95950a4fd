#pragma once
// Vessels for the solver tests: meshes of the shapes users simulate in.

#include <geometry/TriangleMesh.h>

#include <cmath>

namespace sph::test {

/// A cup turned on a lathe about the vertical axis through (cx, 0, cz): outer radius R,
/// height H, inner radius r, floor thickness t (closed, as a glass of thick walls).
inline geometry::TriangleMesh cup(float cx, float cz, float R, float H, float r, float t, int n) {
    const float profile[6][2] = {{0, 0}, {R, 0}, {R, H}, {r, H}, {r, t}, {0, t}};
    geometry::TriangleMesh m;
    for (int j = 0; j < n; ++j) {
        const float a = float(2 * 3.14159265358979323846 * j / n);
        for (const auto& p : profile)
            m.vertices.emplace_back(cx + p[0] * std::cos(a), p[1], cz + p[0] * std::sin(a));
    }
    for (int j = 0; j < n; ++j)
        for (std::uint32_t i = 0; i + 1 < 6; ++i) {
            const std::uint32_t a = 6 * j + i, b = 6 * j + i + 1, c = 6 * ((j + 1) % n) + i + 1,
                                d = 6 * ((j + 1) % n) + i;
            m.triangles.push_back({a, b, c});
            m.triangles.push_back({a, c, d});
        }
    return m;
}

} // namespace sph::test
