#include "PosedSolid.h"

namespace sph::geometry {

Box posedBounds(const Box& b, const Pose& pose) {
    if (b.isEmpty())
        return b;
    Box out = Box::empty();
    for (int c = 0; c < 8; ++c)
        out.add(pose.apply(Vec3(c & 1 ? b.max[0] : b.min[0], c & 2 ? b.max[1] : b.min[1],
                                c & 4 ? b.max[2] : b.min[2])));
    return out;
}

PosedSolid::PosedSolid(SolidPtr body, const Pose& pose)
    : mBody(std::move(body)), mPose(pose), mBounds(posedBounds(mBody->bounds(), pose)) {}

float PosedSolid::signedDistance(const Vec3& p) const {
    return mBody->signedDistance(mPose.applyInverse(p));
}

SurfacePoint PosedSolid::closest(const Vec3& p) const {
    SurfacePoint s = mBody->closest(mPose.applyInverse(p));
    s.point = mPose.apply(s.point);
    s.normal = mPose.turn(s.normal);
    return s;
}

bool PosedSolid::inside(const Vec3& p) const {
    return mBody->inside(mPose.applyInverse(p));
}

float PosedSolid::bandedDistance(const Vec3& p, float band) const {
    return mBody->bandedDistance(mPose.applyInverse(p), band);
}

TriangleMesh PosedSolid::surfaceMesh(float edge) const {
    TriangleMesh m = mBody->surfaceMesh(edge);
    for (Vec3& v : m.vertices)
        v = mPose.apply(v);
    for (Vec3& n : m.normals)
        n = mPose.turn(n);
    return m;
}

} // namespace sph::geometry
