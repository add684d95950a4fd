#include "MeshStats.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace sph::surfacing {

namespace {

struct V3 {
    double x, y, z;
};
inline V3 toV3(const Vec3f& p) {
    return {p[0], p[1], p[2]};
}
inline V3 operator-(const V3& a, const V3& b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline V3 operator+(const V3& a, const V3& b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline V3 operator*(const V3& a, double s) {
    return {a.x * s, a.y * s, a.z * s};
}
inline double dot(const V3& a, const V3& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline V3 cross(const V3& a, const V3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
V3 closestOnTriangle(const V3& p, const V3& a, const V3& b, const V3& c) {
    const V3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0)
        return a;
    const V3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3)
        return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0)
        return a + ab * (d1 / (d1 - d3));
    const V3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6)
        return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0)
        return a + ac * (d2 / (d2 - d6));
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    const double denom = 1.0 / (va + vb + vc);
    return a + ab * (vb * denom) + ac * (vc * denom);
}

/// Triangles bucketed by the grid cells their bounding boxes touch.
class TriangleGrid {
public:
    TriangleGrid(const TriangleMesh& mesh, double cellSize) : mMesh(mesh), mCell(cellSize) {
        for (std::uint32_t t = 0; t < mesh.triangles.size(); ++t) {
            int lo[3], hi[3];
            for (int d = 0; d < 3; ++d) {
                float mn = std::numeric_limits<float>::max(), mx = -mn;
                for (std::uint32_t v : mesh.triangles[t]) {
                    mn = std::min(mn, mesh.points[v][d]);
                    mx = std::max(mx, mesh.points[v][d]);
                }
                lo[d] = cellOf(mn);
                hi[d] = cellOf(mx);
            }
            for (int i = lo[0]; i <= hi[0]; ++i)
                for (int j = lo[1]; j <= hi[1]; ++j)
                    for (int k = lo[2]; k <= hi[2]; ++k)
                        mCells[key(i, j, k)].push_back(t);
        }
    }

    /// Distance from @a p to the nearest triangle.
    double distance(const V3& p) const {
        if (mMesh.triangles.empty())
            return std::numeric_limits<double>::infinity();
        const int ci = cellOf(p.x), cj = cellOf(p.y), ck = cellOf(p.z);
        double best = std::numeric_limits<double>::infinity();
        for (int r = 0; r <= kMaxRing; ++r) {
            // Visit only the shell at Chebyshev distance r.
            for (int i = ci - r; i <= ci + r; ++i) {
                for (int j = cj - r; j <= cj + r; ++j) {
                    for (int k = ck - r; k <= ck + r; ++k) {
                        if (std::max({std::abs(i - ci), std::abs(j - cj), std::abs(k - ck)}) != r) {
                            continue;
                        }
                        const auto it = mCells.find(key(i, j, k));
                        if (it == mCells.end())
                            continue;
                        for (std::uint32_t t : it->second)
                            best = std::min(best, distanceTo(p, t));
                    }
                }
            }
            // Anything in a farther shell is at least r cells away from p.
            if (best <= r * mCell)
                return best;
        }
        for (std::uint32_t t = 0; t < mMesh.triangles.size(); ++t) {
            best = std::min(best, distanceTo(p, t));
        }
        return best;
    }

private:
    static constexpr int kMaxRing = 8;

    int cellOf(double x) const { return static_cast<int>(std::floor(x / mCell)); }
    static std::int64_t key(int i, int j, int k) {
        return (std::int64_t(i & 0x1fffff) << 42) | (std::int64_t(j & 0x1fffff) << 21) |
               std::int64_t(k & 0x1fffff);
    }
    double distanceTo(const V3& p, std::uint32_t t) const {
        const Triangle& tri = mMesh.triangles[t];
        const V3 q = closestOnTriangle(p, toV3(mMesh.points[tri[0]]), toV3(mMesh.points[tri[1]]),
                                       toV3(mMesh.points[tri[2]]));
        const V3 d = p - q;
        return std::sqrt(dot(d, d));
    }

    const TriangleMesh& mMesh;
    double mCell;
    std::unordered_map<std::int64_t, std::vector<std::uint32_t>> mCells;
};

} // namespace

EdgeReport edgeReport(const TriangleMesh& mesh) {
    struct Directed {
        std::uint32_t lo, hi;
        bool forward;
        bool operator<(const Directed& o) const {
            return lo != o.lo ? lo < o.lo : (hi != o.hi ? hi < o.hi : forward < o.forward);
        }
    };
    EdgeReport report;
    std::vector<Directed> edges;
    edges.reserve(3 * mesh.triangles.size());
    for (const Triangle& t : mesh.triangles) {
        const V3 a = toV3(mesh.points[t[0]]), b = toV3(mesh.points[t[1]]),
                 c = toV3(mesh.points[t[2]]);
        const V3 n = cross(b - a, c - a);
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || dot(n, n) == 0.0) {
            ++report.degenerateTriangles;
        }
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t u = t[e], v = t[(e + 1) % 3];
            edges.push_back({std::min(u, v), std::max(u, v), u < v});
        }
    }
    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i, forward = 0;
        while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) {
            forward += edges[j].forward ? 1 : 0;
            ++j;
        }
        const std::size_t uses = j - i;
        ++report.edges;
        if (uses == 1)
            ++report.boundaryEdges;
        else if (uses > 2)
            ++report.nonManifoldEdges;
        else if (forward != 1)
            ++report.misorientedEdges;
        i = j;
    }
    return report;
}

double enclosedVolume(const TriangleMesh& mesh) {
    if (mesh.points.empty())
        return 0.0;
    // Relative to a vertex, for precision far from the origin.
    const V3 o = toV3(mesh.points[0]);
    double sum = 0.0;
    for (const Triangle& t : mesh.triangles) {
        const V3 a = toV3(mesh.points[t[0]]) - o, b = toV3(mesh.points[t[1]]) - o,
                 c = toV3(mesh.points[t[2]]) - o;
        sum += dot(a, cross(b, c));
    }
    return sum / 6.0;
}

double surfaceArea(const TriangleMesh& mesh) {
    double sum = 0.0;
    for (const Triangle& t : mesh.triangles) {
        const V3 a = toV3(mesh.points[t[0]]);
        const V3 n = cross(toV3(mesh.points[t[1]]) - a, toV3(mesh.points[t[2]]) - a);
        sum += 0.5 * std::sqrt(dot(n, n));
    }
    return sum;
}

std::vector<Vec3f> areaWeightedNormals(const TriangleMesh& mesh) {
    std::vector<V3> sum(mesh.points.size(), V3{0, 0, 0});
    for (const Triangle& t : mesh.triangles) {
        const V3 a = toV3(mesh.points[t[0]]);
        const V3 n = cross(toV3(mesh.points[t[1]]) - a, toV3(mesh.points[t[2]]) - a);
        for (std::uint32_t v : t)
            sum[v] = sum[v] + n;
    }
    std::vector<Vec3f> normals(mesh.points.size());
    for (std::size_t i = 0; i < sum.size(); ++i) {
        const double len = std::sqrt(dot(sum[i], sum[i]));
        normals[i] =
            len > 0.0 ? Vec3f{float(sum[i].x / len), float(sum[i].y / len), float(sum[i].z / len)}
                      : Vec3f{0.0f, 0.0f, 1.0f};
    }
    return normals;
}

SurfaceDistance surfaceDistance(const TriangleMesh& a, const TriangleMesh& b, double cellSize) {
    SurfaceDistance result;
    if (a.empty() && b.empty())
        return result;
    if (a.empty() || b.empty()) {
        result.mean = result.max = std::numeric_limits<double>::infinity();
        return result;
    }
    const TriangleGrid gridA(a, cellSize), gridB(b, cellSize);
    std::vector<double> d(a.points.size() + b.points.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, d.size(), 1024),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) {
                              d[i] = i < a.points.size()
                                         ? gridB.distance(toV3(a.points[i]))
                                         : gridA.distance(toV3(b.points[i - a.points.size()]));
                          }
                      });
    double sum = 0.0;
    for (double x : d) {
        sum += x;
        result.max = std::max(result.max, x);
    }
    result.mean = sum / double(d.size());
    return result;
}

} // namespace sph::surfacing
