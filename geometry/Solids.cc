#include "Solid.h"
#include "TriangleMesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace sph::geometry {

// --- box -------------------------------------------------------------------------------------

bool BoxSolid::inside(const Vec3& p) const {
    return (p.array() > mBox.min.array()).all() && (p.array() < mBox.max.array()).all();
}

float BoxSolid::signedDistance(const Vec3& p) const {
    const Vec3 c = 0.5f * (mBox.min + mBox.max), half = 0.5f * (mBox.max - mBox.min);
    const Vec3 q = (p - c).cwiseAbs() - half;
    const float outside = q.cwiseMax(0.0f).norm();
    const float in = std::min(q.maxCoeff(), 0.0f);
    return outside + in;
}

SurfacePoint BoxSolid::closest(const Vec3& p) const {
    SurfacePoint s;
    s.distance = signedDistance(p);
    if (!inside(p)) {
        s.point = p.cwiseMax(mBox.min).cwiseMin(mBox.max);
        const Vec3 d = p - s.point;
        const float len = d.norm();
        if (len > 0.0f) {
            s.normal = d / len;
            return s;
        }
    }
    // Inside or on the surface: the nearest face (the first of equals, -x before +x).
    int axis = 0, side = 0;
    float best = std::numeric_limits<float>::max();
    for (int a = 0; a < 3; ++a) {
        if (p[a] - mBox.min[a] < best) {
            best = p[a] - mBox.min[a];
            axis = a;
            side = -1;
        }
        if (mBox.max[a] - p[a] < best) {
            best = mBox.max[a] - p[a];
            axis = a;
            side = 1;
        }
    }
    s.point = p;
    s.point[axis] = side < 0 ? mBox.min[axis] : mBox.max[axis];
    s.normal = Vec3::Zero();
    s.normal[axis] = float(side);
    return s;
}

// --- sphere ----------------------------------------------------------------------------------

Box SphereSolid::bounds() const {
    return {mCenter - Vec3::Constant(mRadius), mCenter + Vec3::Constant(mRadius)};
}

bool SphereSolid::inside(const Vec3& p) const {
    return (p - mCenter).squaredNorm() < mRadius * mRadius;
}

float SphereSolid::signedDistance(const Vec3& p) const {
    return (p - mCenter).norm() - mRadius;
}

SurfacePoint SphereSolid::closest(const Vec3& p) const {
    SurfacePoint s;
    const Vec3 d = p - mCenter;
    const float len = d.norm();
    s.normal = len > 1e-9f ? Vec3(d / len) : Vec3::UnitY();
    s.point = mCenter + mRadius * s.normal;
    s.distance = len - mRadius;
    return s;
}

// --- cylinder --------------------------------------------------------------------------------

CylinderSolid::CylinderSolid(const Vec3& center, const Vec3& axis, float radius, float height)
    : mCenter(center), mAxis(axis.normalized()), mRadius(radius), mHalf(0.5f * height) {}

Box CylinderSolid::bounds() const {
    // Per axis: the caps' discs reach radius * sqrt(1 - a_i^2) beyond the segment's ends.
    Box b = Box::empty();
    const Vec3 e = (Vec3::Ones() - mAxis.cwiseProduct(mAxis)).cwiseMax(0.0f).cwiseSqrt() * mRadius;
    for (float s : {-1.0f, 1.0f}) {
        const Vec3 end = mCenter + s * mHalf * mAxis;
        b.add(end - e);
        b.add(end + e);
    }
    return b;
}

float CylinderSolid::signedDistance(const Vec3& p) const {
    const Vec3 d = p - mCenter;
    const float along = d.dot(mAxis);
    const float radial = (d - along * mAxis).norm();
    const float qr = radial - mRadius, qa = std::abs(along) - mHalf;
    const float outside = Eigen::Vector2f(std::max(qr, 0.0f), std::max(qa, 0.0f)).norm();
    return outside + std::min(std::max(qr, qa), 0.0f);
}

SurfacePoint CylinderSolid::closest(const Vec3& p) const {
    const Vec3 d = p - mCenter;
    const float along = d.dot(mAxis);
    const Vec3 r = d - along * mAxis;
    const float radial = r.norm();
    Vec3 u = radial > 1e-9f ? Vec3(r / radial) : mAxis.unitOrthogonal();
    const float qr = radial - mRadius, qa = std::abs(along) - mHalf;
    const float sign = along < 0 ? -1.0f : 1.0f;
    SurfacePoint s;
    s.distance = signedDistance(p);
    if (qr <= 0 && qa <= 0) {
        // Inside: the nearer of the mantle and the cap.
        if (qr > qa) {
            s.point = mCenter + along * mAxis + mRadius * u;
            s.normal = u;
        } else {
            s.point = mCenter + r + sign * mHalf * mAxis;
            s.normal = sign * mAxis;
        }
        return s;
    }
    const float ca = std::clamp(along, -mHalf, mHalf);
    const float cr = std::min(radial, mRadius);
    s.point = mCenter + ca * mAxis + cr * u;
    const Vec3 away = p - s.point;
    const float len = away.norm();
    s.normal = len > 0 ? Vec3(away / len) : (qa > qr ? Vec3(sign * mAxis) : u);
    return s;
}

// --- surface meshes -------------------------------------------------------------------------

TriangleMesh BoxSolid::surfaceMesh(float) const {
    TriangleMesh m;
    for (int c = 0; c < 8; ++c)
        m.vertices.emplace_back(c & 1 ? mBox.max[0] : mBox.min[0], c & 2 ? mBox.max[1] : mBox.min[1],
                                c & 4 ? mBox.max[2] : mBox.min[2]);
    // Two triangles a face, counter-clockwise seen from outside (corner bit 1: x, 2: y, 4: z).
    m.triangles = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                   {2, 6, 7}, {2, 7, 3}, {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}};
    return m;
}

TriangleMesh SphereSolid::surfaceMesh(float edge) const {
    // The icosahedron's edge is 1.05 radii; each subdivision halves it. At least 1,280
    // triangles (1% of the volume short), at most 20,480.
    int levels = 3;
    while (levels < 5 && 1.05f * mRadius / float(1 << levels) > edge)
        ++levels;
    return icosphere(levels, mCenter, mRadius);
}

TriangleMesh CylinderSolid::surfaceMesh(float edge) const {
    const int n = std::clamp(int(std::ceil(2 * 3.14159265f * mRadius / std::max(edge, 1e-9f))), 12,
                             256);
    const Vec3 u = mAxis.unitOrthogonal(), w = mAxis.cross(u);
    TriangleMesh m;
    // Rims: vertex 2k on the bottom cap, 2k + 1 on the top; then the two cap centres.
    for (int k = 0; k < n; ++k) {
        const float a = 2 * 3.14159265f * float(k) / float(n);
        const Vec3 r = mRadius * (std::cos(a) * u + std::sin(a) * w);
        m.vertices.push_back(mCenter - mHalf * mAxis + r);
        m.vertices.push_back(mCenter + mHalf * mAxis + r);
    }
    const std::uint32_t bottom = std::uint32_t(2 * n), top = bottom + 1;
    m.vertices.push_back(mCenter - mHalf * mAxis);
    m.vertices.push_back(mCenter + mHalf * mAxis);
    // (u, w, axis) is right-handed: increasing angle runs counter-clockwise seen from the top.
    for (int k = 0; k < n; ++k) {
        const std::uint32_t b0 = 2 * k, t0 = b0 + 1, b1 = 2 * ((k + 1) % n), t1 = b1 + 1;
        m.triangles.push_back({b0, b1, t1});
        m.triangles.push_back({b0, t1, t0});
        m.triangles.push_back({top, t0, t1});
        m.triangles.push_back({bottom, b1, b0});
    }
    return m;
}

} // namespace sph::geometry
