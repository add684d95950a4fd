#include "TriangleMesh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <map>
#include <unordered_map>

namespace sph::geometry {
namespace {

Eigen::Vector3d dvec(const Vec3& v) {
    return v.cast<double>();
}

/// The index of the first vertex at each vertex's position (exact float bits; -0 and +0 apart).
std::vector<std::uint32_t> weldMap(const std::vector<Vec3>& vertices) {
    struct Key {
        std::uint32_t b[3];
        bool operator==(const Key& o) const { return std::memcmp(b, o.b, sizeof b) == 0; }
    };
    struct Hash {
        std::size_t operator()(const Key& k) const {
            return (std::size_t(k.b[0]) * 73856093u) ^ (std::size_t(k.b[1]) * 19349663u) ^
                   (std::size_t(k.b[2]) * 83492791u);
        }
    };
    std::unordered_map<Key, std::uint32_t, Hash> first;
    first.reserve(vertices.size());
    std::vector<std::uint32_t> map(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
        Key k;
        std::memcpy(k.b, vertices[i].data(), sizeof k.b);
        map[i] = first.emplace(k, static_cast<std::uint32_t>(i)).first->second;
    }
    return map;
}

bool degenerate(const Triangle& t, const std::vector<Vec3>& v) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
        return true;
    const Eigen::Vector3d a = dvec(v[t[0]]), b = dvec(v[t[1]]), c = dvec(v[t[2]]);
    return (b - a).cross(c - a).squaredNorm() == 0.0;
}

using Edge = std::pair<std::uint32_t, std::uint32_t>; // (smaller, larger) index

Edge undirected(std::uint32_t a, std::uint32_t b) {
    return a < b ? Edge(a, b) : Edge(b, a);
}

double volumeOf(const TriangleMesh& m, const std::vector<std::size_t>& tris) {
    double v = 0;
    for (std::size_t t : tris) {
        const Triangle& f = m.triangles[t];
        v += dvec(m.vertices[f[0]]).dot(dvec(m.vertices[f[1]]).cross(dvec(m.vertices[f[2]])));
    }
    return v / 6.0;
}

} // namespace

Box bounds(const TriangleMesh& mesh) {
    Box b = Box::empty();
    for (const Triangle& t : mesh.triangles)
        for (std::uint32_t i : t)
            b.add(mesh.vertices[i]);
    return b;
}

double surfaceArea(const TriangleMesh& mesh) {
    double area = 0;
    for (const Triangle& t : mesh.triangles) {
        const Eigen::Vector3d a = dvec(mesh.vertices[t[0]]), b = dvec(mesh.vertices[t[1]]),
                              c = dvec(mesh.vertices[t[2]]);
        area += 0.5 * (b - a).cross(c - a).norm();
    }
    return area;
}

double signedVolume(const TriangleMesh& mesh) {
    std::vector<std::size_t> all(mesh.triangles.size());
    for (std::size_t i = 0; i < all.size(); ++i)
        all[i] = i;
    return volumeOf(mesh, all);
}

MeshTopology analyse(const TriangleMesh& mesh) {
    const std::vector<std::uint32_t> w = weldMap(mesh.vertices);
    // Per undirected edge: uses in the (smaller -> larger) and the other direction.
    std::map<Edge, std::array<std::size_t, 2>> uses;
    MeshTopology topo;
    for (const Triangle& t : mesh.triangles) {
        const Triangle f{w[t[0]], w[t[1]], w[t[2]]};
        if (degenerate(f, mesh.vertices)) {
            ++topo.degenerateTriangles;
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = f[k], b = f[(k + 1) % 3];
            ++uses[undirected(a, b)][a < b ? 0 : 1];
        }
    }
    topo.edges = uses.size();
    for (const auto& [edge, u] : uses) {
        const std::size_t n = u[0] + u[1];
        if (n == 1)
            ++topo.boundaryEdges;
        else if (n > 2)
            ++topo.nonManifoldEdges;
        else if (u[0] == 2 || u[1] == 2)
            ++topo.flippedEdges;
    }
    return topo;
}

TriangleMesh welded(const TriangleMesh& mesh) {
    const std::vector<std::uint32_t> w = weldMap(mesh.vertices);
    TriangleMesh out;
    std::vector<std::uint32_t> index(mesh.vertices.size(), UINT32_MAX);
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
        if (w[i] == i) {
            index[i] = static_cast<std::uint32_t>(out.vertices.size());
            out.vertices.push_back(mesh.vertices[i]);
        }
    }
    for (const Triangle& t : mesh.triangles) {
        const Triangle f{index[w[t[0]]], index[w[t[1]]], index[w[t[2]]]};
        if (!degenerate(f, out.vertices))
            out.triangles.push_back(f);
    }
    return out;
}

TriangleMesh oriented(const TriangleMesh& mesh, std::size_t* flipped) {
    TriangleMesh out = welded(mesh);
    const std::size_t n = out.triangles.size();
    std::map<Edge, std::vector<std::size_t>> byEdge;
    for (std::size_t t = 0; t < n; ++t)
        for (int k = 0; k < 3; ++k)
            byEdge[undirected(out.triangles[t][k], out.triangles[t][(k + 1) % 3])].push_back(t);
    // Whether triangle t runs from a to b (true) or from b to a.
    const auto runs = [&](std::size_t t, std::uint32_t a, std::uint32_t b) {
        const Triangle& f = out.triangles[t];
        for (int k = 0; k < 3; ++k)
            if (f[k] == a && f[(k + 1) % 3] == b)
                return true;
        return false;
    };
    std::vector<char> seen(n, 0), flip(n, 0);
    std::size_t turned = 0;
    for (std::size_t start = 0; start < n; ++start) {
        if (seen[start])
            continue;
        std::vector<std::size_t> piece{start};
        std::deque<std::size_t> queue{start};
        seen[start] = 1;
        while (!queue.empty()) {
            const std::size_t t = queue.front();
            queue.pop_front();
            const Triangle& f = out.triangles[t];
            for (int k = 0; k < 3; ++k) {
                // The edge as t runs it after its own flip.
                std::uint32_t a = f[k], b = f[(k + 1) % 3];
                if (flip[t])
                    std::swap(a, b);
                const std::vector<std::size_t>& across = byEdge[undirected(a, b)];
                if (across.size() != 2)
                    continue; // an open or a non-manifold edge carries no orientation
                const std::size_t u = across[0] == t ? across[1] : across[0];
                if (seen[u])
                    continue;
                seen[u] = 1;
                // Consistent when u runs the shared edge the other way.
                flip[u] = runs(u, a, b) ? 1 : 0;
                piece.push_back(u);
                queue.push_back(u);
            }
        }
        for (std::size_t t : piece)
            if (flip[t])
                std::swap(out.triangles[t][1], out.triangles[t][2]);
        if (volumeOf(out, piece) < 0) {
            for (std::size_t t : piece) {
                std::swap(out.triangles[t][1], out.triangles[t][2]);
                flip[t] = !flip[t];
            }
        }
        for (std::size_t t : piece)
            turned += flip[t] ? 1 : 0;
    }
    if (flipped)
        *flipped = turned;
    return out;
}

TriangleMesh icosphere(int levels, const Vec3& centre, float radius) {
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
            if (auto it = mid.find(key); it != mid.end())
                return it->second;
            v.push_back((v[a] + v[b]).normalized());
            return mid[key] = std::uint32_t(v.size() - 1);
        };
        std::vector<Triangle> g;
        g.reserve(4 * f.size());
        for (const Triangle& x : f) {
            const std::uint32_t a = middle(x[0], x[1]), b = middle(x[1], x[2]),
                                c = middle(x[2], x[0]);
            g.insert(g.end(), {{x[0], a, c}, {x[1], b, a}, {x[2], c, b}, {a, b, c}});
        }
        f.swap(g);
    }
    TriangleMesh m;
    m.vertices.reserve(v.size());
    for (const auto& p : v)
        m.vertices.push_back(centre + radius * p.cast<float>());
    m.triangles = std::move(f);
    return m;
}

TriangleMesh withCreaseNormals(const TriangleMesh& mesh, float creaseDegrees) {
    const float cosCrease = std::cos(creaseDegrees * float(3.14159265358979323846 / 180.0));
    std::vector<Vec3> faceNormal; // area-weighted (twice the area)
    std::vector<Triangle> tris;
    for (const Triangle& t : mesh.triangles) {
        const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                           .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
        if (!(n.norm() > 0.0f) || t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
            continue;
        tris.push_back(t);
        faceNormal.push_back(n);
    }
    std::vector<std::vector<std::uint32_t>> around(mesh.vertices.size());
    for (std::uint32_t f = 0; f < tris.size(); ++f)
        for (std::uint32_t v : tris[f])
            around[v].push_back(f);
    TriangleMesh out;
    // Per original vertex, the split copies made so far: (normal, new index).
    std::vector<std::vector<std::pair<Vec3, std::uint32_t>>> copies(mesh.vertices.size());
    for (std::uint32_t f = 0; f < tris.size(); ++f) {
        const Vec3 nf = faceNormal[f].normalized();
        Triangle t;
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = tris[f][c];
            Vec3 sum = Vec3::Zero();
            for (std::uint32_t g : around[v])
                if (faceNormal[g].normalized().dot(nf) >= cosCrease)
                    sum += faceNormal[g];
            const Vec3 n = sum.normalized();
            std::uint32_t index = std::uint32_t(out.vertices.size());
            bool found = false;
            for (const auto& [normal, at] : copies[v])
                if (normal == n) {
                    index = at;
                    found = true;
                    break;
                }
            if (!found) {
                out.vertices.push_back(mesh.vertices[v]);
                out.normals.push_back(n);
                copies[v].emplace_back(n, index);
            }
            t[c] = index;
        }
        out.triangles.push_back(t);
    }
    return out;
}

} // namespace sph::geometry
