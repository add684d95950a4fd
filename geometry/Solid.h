#pragma once
/// @file Solid.h  A solid: the one question every stage asks of geometry (sampling fluid in
/// it, boundary particles on it, collisions against it, drawing it). Box, sphere, cylinder and
/// triangle mesh implement it; docs/physics.md, "Geometry", says how the mesh answers.

#include "SolidFwd.h"
#include "Types.h"

#include <memory>

namespace sph::geometry {

struct TriangleMesh;

/// The point of a solid's surface nearest to a query point.
struct SurfacePoint {
    Vec3 point = Vec3::Zero();  ///< on the surface
    Vec3 normal = Vec3::UnitY(); ///< unit, pointing out of the solid
    float distance = 0.0f;      ///< signed distance of the query point: < 0 inside
};

/// A closed region of space. One inside rule everywhere: a point is inside when its signed
/// distance is negative (points on the surface are outside).
class Solid {
public:
    virtual ~Solid() = default;
    /// A box that contains the solid.
    virtual Box bounds() const = 0;
    /// The signed distance of @a p to the surface: negative inside, positive outside.
    virtual float signedDistance(const Vec3& p) const = 0;
    /// The nearest surface point, its outward normal and the signed distance of @a p.
    virtual SurfacePoint closest(const Vec3& p) const = 0;
    /// signedDistance(p) < 0, possibly faster.
    virtual bool inside(const Vec3& p) const { return signedDistance(p) < 0.0f; }
    /// signedDistance(p) where it is within @a band of the surface, else -band inside and band
    /// outside: what a sampler that looks only near the surface needs, possibly much faster.
    virtual float bandedDistance(const Vec3& p, float band) const {
        const float d = signedDistance(p);
        return d < -band ? -band : d > band ? band : d;
    }
    /// The surface as closed triangles, counter-clockwise seen from outside, with edges of
    /// about @a edge (a box's faces are two triangles, a mesh is its own triangles): what is
    /// drawn and written beside the frames.
    virtual TriangleMesh surfaceMesh(float edge) const = 0;
};

/// An axis-aligned box [min, max].
class BoxSolid final : public Solid {
public:
    explicit BoxSolid(const Box& box) : mBox(box) {}
    Box bounds() const override { return mBox; }
    float signedDistance(const Vec3& p) const override;
    SurfacePoint closest(const Vec3& p) const override;
    bool inside(const Vec3& p) const override;
    TriangleMesh surfaceMesh(float edge) const override;

private:
    Box mBox;
};

/// A ball of @a radius about @a center.
class SphereSolid final : public Solid {
public:
    SphereSolid(const Vec3& center, float radius) : mCenter(center), mRadius(radius) {}
    Box bounds() const override;
    float signedDistance(const Vec3& p) const override;
    SurfacePoint closest(const Vec3& p) const override;
    bool inside(const Vec3& p) const override;
    TriangleMesh surfaceMesh(float edge) const override;

private:
    Vec3 mCenter;
    float mRadius;
};

/// A capped cylinder: the points within @a radius of the segment of length @a height through
/// @a center along the unit vector @a axis (both ends flat).
class CylinderSolid final : public Solid {
public:
    CylinderSolid(const Vec3& center, const Vec3& axis, float radius, float height);
    Box bounds() const override;
    float signedDistance(const Vec3& p) const override;
    SurfacePoint closest(const Vec3& p) const override;
    TriangleMesh surfaceMesh(float edge) const override;

private:
    Vec3 mCenter, mAxis;
    float mRadius, mHalf;
};

} // namespace sph::geometry
