#pragma once
/// @file ExternalForces.h
/// Gravity (F = m g, seed section 2.4.2) and the scene's force fields on top of it: uniform
/// (wind), point attractor/repulsor and vortex, each with optional time window and region.

#include "Force.h"

#include <Eigen/Geometry>

namespace sph {

/// The acceleration one field gives a particle at x at time t (zero outside its window
/// or region).
Vec3 fieldAcceleration(const ForceField& field, const Vec3& x, double t);

class ExternalForces : public Force {
public:
    ExternalForces(const Vec3& gravity, std::vector<ForceField> fields)
        : mGravity(gravity), mFields(std::move(fields)) {}
    std::string name() const override { return "external/fields"; }
    void addAccelerations(StepContext& ctx) const override;

private:
    Vec3 mGravity;
    std::vector<ForceField> mFields;
};

} // namespace sph
