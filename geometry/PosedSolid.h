#pragma once
/// @file PosedSolid.h  A solid carried by a rigid pose: what a moving obstacle is at one time.
/// Every question is asked of the body in its own frame (the obstacle as the scene placed it)
/// at the point the pose takes back there, so a mesh keeps its BVH and sign grid while it moves.

#include "RigidMotion.h"
#include "Solid.h"
#include "TriangleMesh.h"

namespace sph::geometry {

class PosedSolid final : public Solid {
public:
    /// @a body placed by @a pose (x_world = pose.apply(x_body)).
    PosedSolid(SolidPtr body, const Pose& pose);

    /// The box around the pose's image of the body's bounds (its eight corners).
    Box bounds() const override { return mBounds; }
    float signedDistance(const Vec3& p) const override;
    SurfacePoint closest(const Vec3& p) const override;
    bool inside(const Vec3& p) const override;
    float bandedDistance(const Vec3& p, float band) const override;
    /// The body's surface mesh, its vertices and normals carried by the pose.
    TriangleMesh surfaceMesh(float edge) const override;

    const Pose& pose() const { return mPose; }
    const SolidPtr& body() const { return mBody; }

private:
    SolidPtr mBody;
    Pose mPose;
    Box mBounds;
};

/// The box around the image under @a pose of the box @a b (its eight corners).
Box posedBounds(const Box& b, const Pose& pose);

} // namespace sph::geometry
