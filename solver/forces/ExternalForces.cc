#include "ExternalForces.h"

#include <cmath>

namespace sph {
namespace {

float falloff(const ForceField& f, float d) {
    if (d > f.radius) return 0.0f;
    switch (f.falloff) {
    case ForceField::Falloff::None: return 1.0f;
    case ForceField::Falloff::Linear: return 1.0f - d / f.radius;
    case ForceField::Falloff::InverseSquare: {
        const float c2 = f.coreRadius * f.coreRadius;
        return c2 / (c2 + d * d);
    }
    }
    return 0.0f;
}

} // namespace

Vec3 fieldAcceleration(const ForceField& f, const Vec3& x, double t) {
    if (t < f.startTime || t >= f.endTime) return Vec3::Zero();
    if (f.hasRegion && ((x.array() < f.region.min.array()).any() ||
                        (x.array() > f.region.max.array()).any()))
        return Vec3::Zero();
    switch (f.kind) {
    case ForceField::Kind::Uniform: return f.acceleration;
    case ForceField::Kind::Point: {
        const Vec3 toCenter = f.center - x;
        const float d = toCenter.norm();
        if (d < 1e-9f) return Vec3::Zero();
        return toCenter * (f.strength * falloff(f, d) / d);
    }
    case ForceField::Kind::Vortex: {
        const Vec3 rel = x - f.center;
        const Vec3 radial = rel - f.axis * f.axis.dot(rel); // from the axis to x
        const float d = radial.norm();
        if (d < 1e-9f) return Vec3::Zero();
        return f.axis.cross(radial) * (f.strength * falloff(f, d) / d);
    }
    }
    return Vec3::Zero();
}

void ExternalForces::addAccelerations(StepContext& ctx) const {
    FluidParticles& p = ctx.fluid;
    forEachOwned(ctx, [&](std::size_t i) {
        Vec3 acc = mGravity;
        for (const ForceField& f : mFields) acc += fieldAcceleration(f, p.x[i], ctx.time);
        p.a[i] += acc;
    });
}

} // namespace sph
