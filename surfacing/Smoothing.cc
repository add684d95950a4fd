#include "Smoothing.h"

#include "Errors.h"
#include "MeshStats.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace sph::surfacing {

void checkSmoothing(const SmoothingSettings& s) {
    if (s.iterations < 0)
        throw SettingsError("", "smoothing iterations must not be negative");
    if (!(s.lambda > 0.0f && s.lambda < 1.0f))
        throw SettingsError("", "smoothing lambda must lie in (0, 1), got " + std::to_string(s.lambda));
    if (!(s.mu < -s.lambda))
        throw SettingsError("", "smoothing mu must be below -lambda (" + std::to_string(-s.lambda) +
                                    "), got " + std::to_string(s.mu));
}

void taubinSmooth(TriangleMesh& mesh, const SmoothingSettings& s) {
    checkSmoothing(s);
    if (s.iterations == 0 || mesh.triangles.empty())
        return;
    const std::size_t n = mesh.points.size();
    // Neighbours along edges, and the vertices of open edges (used by one triangle only).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    edges.reserve(mesh.triangles.size() * 3);
    for (const Triangle& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = t[k], b = t[(k + 1) % 3];
            edges.emplace_back(std::min(a, b), std::max(a, b));
        }
    std::sort(edges.begin(), edges.end());
    std::vector<std::vector<std::uint32_t>> ring(n);
    std::vector<char> pinned(n, 0);
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        while (j < edges.size() && edges[j] == edges[i])
            ++j;
        const auto [a, b] = edges[i];
        ring[a].push_back(b);
        ring[b].push_back(a);
        if (j - i == 1)
            pinned[a] = pinned[b] = 1;
        i = j;
    }
    const std::vector<Vec3f> start = mesh.points;
    const double startVolume = enclosedVolume(mesh);
    std::vector<Vec3f> next(n);
    // Each step moves a vertex along its normal only (the normal part of the umbrella
    // Laplacian): the tangential part would slide the vertices over the surface, bunching the
    // marching-cubes triangles without smoothing anything.
    auto step = [&](float factor) {
        const std::vector<Vec3f> normal = areaWeightedNormals(mesh);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1024),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                              for (std::size_t v = r.begin(); v != r.end(); ++v) {
                                  const Vec3f& p = mesh.points[v];
                                  next[v] = p;
                                  if (pinned[v] || ring[v].empty())
                                      continue;
                                  double mean[3] = {0, 0, 0};
                                  for (std::uint32_t q : ring[v])
                                      for (int a = 0; a < 3; ++a) mean[a] += mesh.points[q][a];
                                  const double w = 1.0 / double(ring[v].size());
                                  double along = 0.0;
                                  for (int a = 0; a < 3; ++a)
                                      along += (mean[a] * w - p[a]) * normal[v][a];
                                  for (int a = 0; a < 3; ++a)
                                      next[v][a] = p[a] + factor * float(along) * normal[v][a];
                              }
                          });
        mesh.points.swap(next);
    };
    for (int it = 0; it < s.iterations; ++it) {
        step(s.lambda);
        step(s.mu);
    }
    // What lambda/mu still gain or lose in volume is given back by one offset along the
    // normals, (V0 - V) / area, the same for every free vertex.
    const double area = surfaceArea(mesh);
    if (area > 0.0 && startVolume != 0.0) {
        const float offset = static_cast<float>((startVolume - enclosedVolume(mesh)) / area);
        const std::vector<Vec3f> normal = areaWeightedNormals(mesh);
        for (std::size_t v = 0; v < n; ++v)
            if (!pinned[v])
                for (int a = 0; a < 3; ++a) mesh.points[v][a] += offset * normal[v][a];
    }
    if (s.maxDisplacement > 0.0f)
        for (std::size_t v = 0; v < n; ++v) {
            float d[3], len2 = 0.0f;
            for (int a = 0; a < 3; ++a) {
                d[a] = mesh.points[v][a] - start[v][a];
                len2 += d[a] * d[a];
            }
            if (len2 > s.maxDisplacement * s.maxDisplacement) {
                const float k = s.maxDisplacement / std::sqrt(len2);
                for (int a = 0; a < 3; ++a) mesh.points[v][a] = start[v][a] + d[a] * k;
            }
        }
    mesh.normals = areaWeightedNormals(mesh);
}

} // namespace sph::surfacing
