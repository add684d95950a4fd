#include "MeshSolid.h"

#include "Errors.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace sph::geometry {
namespace {

constexpr std::uint32_t kLeafSize = 4;
/// A cluster is summed by its expansion when the point is beyond beta times its radius
/// (Barill et al. 2018 use 2). Measured on a 5120-triangle sphere, 300 random points: the
/// largest error of the winding number is 0.022 at beta 2.5 (first order), 0.0075 at 4 and
/// under 0.005 at 5 (second order; the test pins that); 5 keeps it far from the 1/2 that
/// decides inside.
constexpr double kBeta = 5.0;
constexpr double kPi = 3.14159265358979323846;

/// The solid angle of triangle (a, b, c) seen from the origin (van Oosterom and Strackee
/// 1983), positive when the triangle winds counter-clockwise seen from the origin's far side.
double solidAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double det = a.dot(b.cross(c));
    const double div = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    return 2.0 * std::atan2(det, div);
}

/// The point of triangle (a, b, c) nearest to p (Ericson, Real-Time Collision Detection 5.1.5);
/// @a face is set when it lies inside the triangle rather than on an edge or a corner.
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, bool& face) {
    face = false;
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const float d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0)
        return a;
    const Vec3 bp = p - b;
    const float d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3)
        return b;
    const float vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0)
        return a + (d1 / (d1 - d3)) * ab;
    const Vec3 cp = p - c;
    const float d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6)
        return c;
    const float vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0)
        return a + (d2 / (d2 - d6)) * ac;
    const float va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const float denom = 1.0f / (va + vb + vc);
    face = true;
    return a + ab * (vb * denom) + ac * (vc * denom);
}

float boxDistance2(const Box& b, const Vec3& p) {
    return (p.cwiseMax(b.min).cwiseMin(b.max) - p).squaredNorm();
}

} // namespace

MeshSolid::MeshSolid(const TriangleMesh& mesh) : mTopology(analyse(mesh)) {
    mMesh = oriented(mesh, &mFlipped);
    if (mMesh.triangles.empty())
        throw GeometryError("a mesh solid needs a triangle of non-zero area");
    mBounds = geometry::bounds(mMesh);
    const std::size_t n = mMesh.triangles.size();
    mFaceNormals.resize(n);
    for (std::size_t t = 0; t < n; ++t) {
        const Triangle& f = mMesh.triangles[t];
        const Vec3 a = mMesh.vertices[f[0]], b = mMesh.vertices[f[1]], c = mMesh.vertices[f[2]];
        mFaceNormals[t] = (b - a).cross(c - a).normalized();
    }
    mOrder.resize(n);
    for (std::size_t t = 0; t < n; ++t)
        mOrder[t] = static_cast<std::uint32_t>(t);
    mNodes.reserve(2 * n / kLeafSize + 2);
    build(0, static_cast<std::uint32_t>(n));
    if (mTopology.closed())
        buildSignGrid();
}

void MeshSolid::buildSignGrid() {
    // About 40 cells along the longest side: cheap to build, and most points of a particle
    // simulation lie more than a cell from the surface.
    const Vec3 ext = mBounds.max - mBounds.min;
    mGridCell = std::max(ext.maxCoeff() / 40.0f, 1e-6f);
    mGridOrigin = mBounds.min - Vec3::Constant(mGridCell);
    for (int a = 0; a < 3; ++a)
        mGridSize[a] = int(std::ceil(ext[a] / mGridCell)) + 3;
    mGrid.resize(std::size_t(mGridSize.prod()));
    for (int k = 0; k < mGridSize[2]; ++k)
        for (int j = 0; j < mGridSize[1]; ++j)
            for (int i = 0; i < mGridSize[0]; ++i) {
                const Vec3 p = mGridOrigin + mGridCell * Vec3(float(i), float(j), float(k));
                // Distances beyond a few cells are never needed (a query is at most half a
                // cell diagonal from its node): a bounded search, the sign from the nearest
                // triangle where it decides, the winding number (cheap far away) otherwise.
                const float cap = 3 * mGridCell;
                const Nearest n = nearestOf(p, cap * cap);
                const bool found = n.d2 < cap * cap;
                const float d = found ? std::sqrt(n.d2) : cap;
                const bool in = found ? sideFromNearest(p, n) : windingNumber(p) >= 0.5;
                mGrid[(std::size_t(k) * mGridSize[1] + j) * mGridSize[0] + i] = in ? -d : d;
            }
}

int MeshSolid::gridSide(const Vec3& p) const {
    // The nearest node: |p - node| <= half the cell diagonal.
    const Vec3 g = (p - mGridOrigin) / mGridCell;
    const int i = std::clamp(int(std::lround(g.x())), 0, mGridSize[0] - 1),
              j = std::clamp(int(std::lround(g.y())), 0, mGridSize[1] - 1),
              k = std::clamp(int(std::lround(g.z())), 0, mGridSize[2] - 1);
    const float d = mGrid[(std::size_t(k) * mGridSize[1] + j) * mGridSize[0] + i];
    const Vec3 node = mGridOrigin + mGridCell * Vec3(float(i), float(j), float(k));
    // The segment from the node to p is shorter than the node's distance to the surface: it
    // crosses no triangle, so p is on the node's side (a closed mesh's winding number changes
    // only across its triangles).
    if ((p - node).norm() < std::abs(d) * 0.999f)
        return d < 0 ? 1 : 0;
    return -1;
}

bool MeshSolid::sideFromNearest(const Vec3& p, const Nearest& n) const {
    // A closed, outward mesh: when the nearest surface point lies inside a triangle, p is off
    // that triangle's plane on the side its normal says. Points nearest to an edge or a corner
    // (and any point of a self-intersecting mesh near where it intersects itself, which this
    // may answer wrongly) go to the winding number.
    if (mTopology.closed() && n.face && n.d2 > 0.0f)
        return (p - n.point).dot(mFaceNormals[n.tri]) < 0.0f;
    return windingNumber(p) >= 0.5;
}

MeshSolid::Nearest MeshSolid::nearestOf(const Vec3& p, float limit) const {
    Nearest n;
    nearest(p, n.d2, n.point, n.tri, &n.face, limit);
    return n;
}

bool MeshSolid::side(const Vec3& p, const Nearest* known) const {
    if (!mBounds.contains(p))
        return false;
    if (mGrid.empty())
        return windingNumber(p) >= 0.5;
    if (const int g = gridSide(p); g >= 0)
        return g == 1;
    return sideFromNearest(p, known ? *known : nearestOf(p));
}

bool MeshSolid::inside(const Vec3& p) const {
    return side(p, nullptr);
}

float MeshSolid::bandedDistance(const Vec3& p, float band) const {
    const Nearest n = nearestOf(p, band * band);
    if (!(n.d2 < band * band))
        return side(p, nullptr) ? -band : band;
    const float d = std::sqrt(n.d2);
    return side(p, &n) ? -d : d;
}

std::uint32_t MeshSolid::build(std::uint32_t first, std::uint32_t count) {
    const std::uint32_t id = static_cast<std::uint32_t>(mNodes.size());
    mNodes.emplace_back();
    Box box = Box::empty(), centroids = Box::empty();
    Eigen::Vector3d dipole = Eigen::Vector3d::Zero(), weighted = Eigen::Vector3d::Zero();
    double area = 0;
    const auto centroid = [&](std::uint32_t t) {
        const Triangle& f = mMesh.triangles[t];
        return Vec3((mMesh.vertices[f[0]] + mMesh.vertices[f[1]] + mMesh.vertices[f[2]]) / 3.0f);
    };
    for (std::uint32_t k = first; k < first + count; ++k) {
        const Triangle& f = mMesh.triangles[mOrder[k]];
        const Eigen::Vector3d a = mMesh.vertices[f[0]].cast<double>(),
                              b = mMesh.vertices[f[1]].cast<double>(),
                              c = mMesh.vertices[f[2]].cast<double>();
        const Eigen::Vector3d an = 0.5 * (b - a).cross(c - a);
        const double ta = an.norm();
        dipole += an;
        weighted += ta * (a + b + c) / 3.0;
        area += ta;
        for (std::uint32_t i : f)
            box.add(mMesh.vertices[i]);
        centroids.add(centroid(mOrder[k]));
    }
    Node node;
    node.box = box;
    node.dipole = dipole;
    node.centre = area > 0 ? Eigen::Vector3d(weighted / area)
                           : Eigen::Vector3d(0.5 * (box.min + box.max).cast<double>());
    for (std::uint32_t k = first; k < first + count; ++k) {
        const Triangle& f = mMesh.triangles[mOrder[k]];
        const Eigen::Vector3d a = mMesh.vertices[f[0]].cast<double>(),
                              b = mMesh.vertices[f[1]].cast<double>(),
                              c = mMesh.vertices[f[2]].cast<double>();
        node.moment += ((a + b + c) / 3.0 - node.centre) * (0.5 * (b - a).cross(c - a)).transpose();
    }
    for (std::uint32_t k = first; k < first + count; ++k)
        for (std::uint32_t i : mMesh.triangles[mOrder[k]])
            node.radius =
                std::max(node.radius, (mMesh.vertices[i].cast<double>() - node.centre).norm());
    if (count <= kLeafSize) {
        node.first = first;
        node.count = count;
        mNodes[id] = node;
        return id;
    }
    // Split at the median centroid along the longest extent of the centroids (ties by index:
    // the hierarchy, and so every answer, is the same on every run).
    const Vec3 ext = centroids.max - centroids.min;
    int axis = 0;
    if (ext[1] > ext[axis])
        axis = 1;
    if (ext[2] > ext[axis])
        axis = 2;
    const std::uint32_t mid = first + count / 2;
    std::nth_element(mOrder.begin() + first, mOrder.begin() + mid, mOrder.begin() + first + count,
                     [&](std::uint32_t x, std::uint32_t y) {
                         const float cx = centroid(x)[axis], cy = centroid(y)[axis];
                         return cx < cy || (cx == cy && x < y);
                     });
    node.left = build(first, mid - first);
    node.right = build(mid, first + count - mid);
    mNodes[id] = node;
    return id;
}

double MeshSolid::windingNumber(const Vec3& q) const {
    const Eigen::Vector3d p = q.cast<double>();
    double w = 0;
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = mNodes[stack[--top]];
        const Eigen::Vector3d r = node.centre - p;
        const double dist = r.norm();
        if (node.count == 0 && dist > kBeta * node.radius) {
            // A triangle's solid angle far away is A.g(x - p), g(r) = r / |r|^3; about the
            // centre, x = centre + delta: g(r) + J(r) delta with J = I/|r|^3 - 3 r r^T/|r|^5.
            const double d3 = dist * dist * dist, d5 = d3 * dist * dist;
            w += node.dipole.dot(r) / d3 + node.moment.trace() / d3 -
                 3.0 * r.dot(node.moment * r) / d5;
            continue;
        }
        if (node.count > 0) {
            for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
                const Triangle& f = mMesh.triangles[mOrder[k]];
                w += solidAngle(mMesh.vertices[f[0]].cast<double>() - p,
                                mMesh.vertices[f[1]].cast<double>() - p,
                                mMesh.vertices[f[2]].cast<double>() - p);
            }
            continue;
        }
        stack[top++] = node.left;
        stack[top++] = node.right;
    }
    // The dipole term is the solid angle's far-field form: both are summed, then over 4 pi.
    return w / (4.0 * kPi);
}

void MeshSolid::nearest(const Vec3& p, float& best, Vec3& point, std::uint32_t& tri,
                        bool* onFace, float limit) const {
    best = limit;
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = mNodes[stack[--top]];
        if (boxDistance2(node.box, p) >= best)
            continue;
        if (node.count > 0) {
            for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
                const std::uint32_t t = mOrder[k];
                const Triangle& f = mMesh.triangles[t];
                bool face;
                const Vec3 c = closestOnTriangle(p, mMesh.vertices[f[0]], mMesh.vertices[f[1]],
                                                 mMesh.vertices[f[2]], face);
                const float d2 = (c - p).squaredNorm();
                if (d2 < best || (d2 == best && t < tri)) {
                    best = d2;
                    point = c;
                    tri = t;
                    if (onFace)
                        *onFace = face;
                }
            }
            continue;
        }
        // The nearer child last, so that it is searched first.
        const Node &l = mNodes[node.left], &r = mNodes[node.right];
        if (boxDistance2(l.box, p) < boxDistance2(r.box, p)) {
            stack[top++] = node.right;
            stack[top++] = node.left;
        } else {
            stack[top++] = node.left;
            stack[top++] = node.right;
        }
    }
}

float MeshSolid::signedDistance(const Vec3& p) const {
    const Nearest n = nearestOf(p);
    const float d = std::sqrt(n.d2);
    return side(p, &n) ? -d : d;
}

SurfacePoint MeshSolid::closest(const Vec3& p) const {
    const Nearest n = nearestOf(p);
    SurfacePoint s;
    s.point = n.point;
    const std::uint32_t tri = n.tri;
    const float d = std::sqrt(n.d2);
    const bool in = side(p, &n);
    s.distance = in ? -d : d;
    const Vec3 away = p - s.point;
    // Outward: from the surface towards an outside point, away from an inside one.
    if (d > 1e-7f * (1.0f + mBounds.max.cwiseAbs().maxCoeff()))
        s.normal = (in ? -away : away) / d;
    else
        s.normal = mFaceNormals[tri];
    return s;
}

} // namespace sph::geometry
