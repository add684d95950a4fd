// Tests of the external force fields (solver/forces/ExternalForces.h: exact accelerations of
// uniform, point and vortex fields with every falloff, time window and region), of the Tait
// equation of state (solver/EquationOfState.h) and of the force registry's model order.

#include "solver/EquationOfState.h"
#include "solver/Simulation.h"
#include "solver/forces/ExternalForces.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace sph;

namespace {

constexpr float kTol = 1e-6f;

void expectVecNear(const Vec3& got, const Vec3& want, float tol) {
    EXPECT_NEAR(got.x(), want.x(), tol);
    EXPECT_NEAR(got.y(), want.y(), tol);
    EXPECT_NEAR(got.z(), want.z(), tol);
}

ForceField pointField(float strength, ForceField::Falloff falloff, float radius) {
    ForceField f;
    f.kind = ForceField::Kind::Point;
    f.center = Vec3(1, 2, 3);
    f.strength = strength;
    f.falloff = falloff;
    f.radius = radius;
    return f;
}

} // namespace

TEST(ExternalForces, Uniform) {
    ForceField f;
    f.kind = ForceField::Kind::Uniform;
    f.acceleration = Vec3(1.5f, -2.0f, 0.25f);
    for (const Vec3& x : {Vec3(0, 0, 0), Vec3(100, -3, 7)})
        EXPECT_EQ(fieldAcceleration(f, x, 0.0), f.acceleration);
    // Time window [startTime, endTime).
    f.startTime = 1.0f;
    f.endTime = 2.0f;
    EXPECT_EQ(fieldAcceleration(f, Vec3::Zero(), 0.999), Vec3::Zero());
    EXPECT_EQ(fieldAcceleration(f, Vec3::Zero(), 1.0), f.acceleration);
    EXPECT_EQ(fieldAcceleration(f, Vec3::Zero(), 1.5), f.acceleration);
    EXPECT_EQ(fieldAcceleration(f, Vec3::Zero(), 2.0), Vec3::Zero());
    EXPECT_EQ(fieldAcceleration(f, Vec3::Zero(), 5.0), Vec3::Zero());
    // Region (closed box).
    f.hasRegion = true;
    f.region = Box{Vec3(0, 0, 0), Vec3(1, 1, 1)};
    EXPECT_EQ(fieldAcceleration(f, Vec3(0.5f, 0.5f, 0.5f), 1.5), f.acceleration);
    EXPECT_EQ(fieldAcceleration(f, Vec3(1, 1, 1), 1.5), f.acceleration);
    EXPECT_EQ(fieldAcceleration(f, Vec3(0, 0, 0), 1.5), f.acceleration);
    EXPECT_EQ(fieldAcceleration(f, Vec3(1.01f, 0.5f, 0.5f), 1.5), Vec3::Zero());
    EXPECT_EQ(fieldAcceleration(f, Vec3(0.5f, -0.01f, 0.5f), 1.5), Vec3::Zero());
    EXPECT_EQ(fieldAcceleration(f, Vec3(0.5f, 0.5f, 0.5f), 2.5), Vec3::Zero());
}

TEST(ExternalForces, PointFalloffs) {
    const Vec3 c(1, 2, 3);
    const Vec3 x = c + Vec3(3, 0, 4); // distance 5, direction to the centre (-0.6, 0, -0.8)
    const Vec3 in(-0.6f, 0.0f, -0.8f);
    // None: full strength within the radius, zero beyond.
    ForceField f = pointField(2.0f, ForceField::Falloff::None, 10.0f);
    expectVecNear(fieldAcceleration(f, x, 0.0), 2.0f * in, kTol);
    expectVecNear(fieldAcceleration(f, c + Vec3(0, 10.5f, 0), 0.0), Vec3::Zero(), 0.0f);
    // Negative strength repels.
    f.strength = -3.0f;
    expectVecNear(fieldAcceleration(f, x, 0.0), -3.0f * in, kTol);
    // Linear: strength (1 - d / radius) = 2 * 0.5 at d = 5, radius 10.
    f = pointField(2.0f, ForceField::Falloff::Linear, 10.0f);
    expectVecNear(fieldAcceleration(f, x, 0.0), 1.0f * in, kTol);
    expectVecNear(fieldAcceleration(f, c + Vec3(0, 0, 9), 0.0), Vec3(0, 0, -0.2f), kTol);
    expectVecNear(fieldAcceleration(f, c + Vec3(0, 0, 11), 0.0), Vec3::Zero(), 0.0f);
    // Inverse square: strength c^2 / (c^2 + d^2), c = 0.5 at d = 5: 2 * 0.25 / 25.25.
    f = pointField(2.0f, ForceField::Falloff::InverseSquare,
                   std::numeric_limits<float>::infinity());
    f.coreRadius = 0.5f;
    expectVecNear(fieldAcceleration(f, x, 0.0), (2.0f * 0.25f / 25.25f) * in, kTol);
    // Full strength near the centre, ~ strength (c/d)^2 far away.
    expectVecNear(fieldAcceleration(f, c + Vec3(1e-3f, 0, 0), 0.0),
                  Vec3(-2.0f * 0.25f / (0.25f + 1e-6f), 0, 0), 1e-5f);
    const Vec3 far = fieldAcceleration(f, c + Vec3(0, 100, 0), 0.0);
    EXPECT_NEAR(far.y(), -2.0f * 0.25f / 10000.25f, 1e-9f);
    // At the centre there is no direction: zero.
    EXPECT_EQ(fieldAcceleration(f, c, 0.0), Vec3::Zero());
    // Time window and region.
    f.startTime = 0.5f;
    EXPECT_EQ(fieldAcceleration(f, x, 0.25), Vec3::Zero());
    EXPECT_NE(fieldAcceleration(f, x, 0.75), Vec3::Zero());
    f.hasRegion = true;
    f.region = Box{c, c + Vec3(3, 3, 3)}; // x is at z = c.z + 4: outside
    EXPECT_EQ(fieldAcceleration(f, x, 0.75), Vec3::Zero());
    EXPECT_NE(fieldAcceleration(f, c + Vec3(1, 1, 1), 0.75), Vec3::Zero());
}

TEST(ExternalForces, Vortex) {
    ForceField f;
    f.kind = ForceField::Kind::Vortex;
    f.center = Vec3(0.5f, 0.0f, 0.5f);
    f.axis = Vec3(0, 1, 0);
    f.strength = 4.0f;
    // At x = centre + (0.3, 7, 0): radial (0.3, 0, 0), axis x radial = (0, 0, -0.3):
    // counter-clockwise about +y, magnitude `strength` with no falloff.
    expectVecNear(fieldAcceleration(f, f.center + Vec3(0.3f, 7, 0), 0.0), Vec3(0, 0, -4), kTol);
    expectVecNear(fieldAcceleration(f, f.center + Vec3(0, -2, 0.2f), 0.0), Vec3(4, 0, 0), kTol);
    // On the axis: zero.
    EXPECT_EQ(fieldAcceleration(f, f.center + Vec3(0, 3, 0), 0.0), Vec3::Zero());
    // Linear falloff within radius 1 at distance 0.25: 4 * 0.75.
    f.falloff = ForceField::Falloff::Linear;
    f.radius = 1.0f;
    expectVecNear(fieldAcceleration(f, f.center + Vec3(0, 0.1f, 0.25f), 0.0), Vec3(3, 0, 0), kTol);
    EXPECT_EQ(fieldAcceleration(f, f.center + Vec3(0, 0.1f, 1.25f), 0.0), Vec3::Zero());
    // A tilted axis: the acceleration is perpendicular to the axis and to the radius, of
    // magnitude strength * falloff(distance to the axis).
    f.axis = Vec3(1, 2, -2) / 3.0f;
    f.falloff = ForceField::Falloff::InverseSquare;
    f.coreRadius = 0.2f;
    f.radius = std::numeric_limits<float>::infinity();
    for (const Vec3& off : {Vec3(0.3f, -0.1f, 0.2f), Vec3(-1, 0.5f, 0.25f), Vec3(0, 0, 2)}) {
        const Vec3 x = f.center + off;
        const Vec3 a = fieldAcceleration(f, x, 0.0);
        const Vec3 radial = off - f.axis * f.axis.dot(off);
        const float d = radial.norm();
        EXPECT_NEAR(a.dot(f.axis), 0.0f, 1e-5f * a.norm());
        EXPECT_NEAR(a.dot(radial), 0.0f, 1e-5f * a.norm() * d);
        EXPECT_NEAR(a.norm(), 4.0f * 0.04f / (0.04f + d * d), 1e-5f);
        // Right-handed about the axis.
        EXPECT_GT(f.axis.dot(radial.cross(a)), 0.0f);
    }
    // Time window: active for startTime <= t < endTime.
    f.startTime = 1.0f;
    f.endTime = 1.5f;
    const Vec3 x = f.center + Vec3(0.3f, -0.1f, 0.2f);
    EXPECT_EQ(fieldAcceleration(f, x, 0.5), Vec3::Zero());
    EXPECT_NE(fieldAcceleration(f, x, 1.2), Vec3::Zero());
    EXPECT_EQ(fieldAcceleration(f, x, 1.5), Vec3::Zero());
}

TEST(ExternalForces, RegistryOrder) {
    Scene s;
    s.fluid.viscosity = 0.0f;
    s.fluid.boundaryViscosity = 0.0f;
    s.fluid.adhesion = 0.0f;
    s.fluid.surfaceTensionModel = SurfaceTensionModel::None;
    std::vector<std::string> names;
    for (const ForcePtr& f : makeForces(s)) names.push_back(f->name());
    ASSERT_FALSE(names.empty());
    EXPECT_EQ(names.front(), "external/fields"); // gravity and fields are always there
    EXPECT_EQ(std::count(names.begin(), names.end(), "viscosity/mueller2003"), 0);
    s.fluid.viscosity = 0.01f;
    s.fluid.surfaceTensionModel = SurfaceTensionModel::Akinci2013;
    s.fluid.surfaceTension = 0.5f;
    s.fluid.adhesion = 1.0f;
    names.clear();
    for (const ForcePtr& f : makeForces(s)) names.push_back(f->name());
    // In the documented order: external fields, viscosity, surface tension, adhesion.
    const std::vector<std::string> order = {"external/fields", "viscosity/mueller2003",
                                            "surfaceTension/akinci2013", "adhesion/akinci2013"};
    std::size_t last = 0;
    for (const std::string& name : order) {
        const auto it = std::find(names.begin(), names.end(), name);
        ASSERT_NE(it, names.end()) << name;
        EXPECT_GE(std::size_t(it - names.begin()), last) << name;
        last = std::size_t(it - names.begin());
    }
}

TEST(TaitEquation, Pressure) {
    FluidSettings s;
    s.restDensity = 1000.0f;
    s.speedOfSound = 20.0f;
    const TaitEquation eos(s);
    const double b = 1000.0 * 20.0 * 20.0 / 7.0; // B = rho0 c^2 / gamma
    EXPECT_NEAR(eos.stiffness(), b, 1e-6 * b);
    EXPECT_EQ(eos.pressure(1000.0f), 0.0f);
    const double want = b * (std::pow(1.01, 7.0) - 1.0);
    EXPECT_NEAR(eos.pressure(1010.0f), want, 2e-5 * want);
    const double want2 = b * (std::pow(1.3, 7.0) - 1.0);
    EXPECT_NEAR(eos.pressure(1300.0f), want2, 1e-5 * want2);
    // Monotone above rest.
    EXPECT_LT(eos.pressure(1001.0f), eos.pressure(1002.0f));
}

TEST(TaitEquation, BelowRestDensity) {
    FluidSettings s;
    s.restDensity = 1000.0f;
    s.speedOfSound = 20.0f;
    const double b = 1000.0 * 20.0 * 20.0 / 7.0;
    const double raw = b * (std::pow(0.95, 7.0) - 1.0); // < 0
    s.negativePressure = NegativePressure::Clamp;
    EXPECT_EQ(TaitEquation(s).pressure(950.0f), 0.0f);
    EXPECT_EQ(TaitEquation(s).pressure(0.0f), 0.0f);
    s.negativePressure = NegativePressure::Allow;
    EXPECT_NEAR(TaitEquation(s).pressure(950.0f), raw, 1e-5 * std::abs(raw));
    EXPECT_NEAR(TaitEquation(s).pressure(0.0f), -b, 1e-5 * b);
    s.negativePressure = NegativePressure::Scale;
    s.negativePressureScale = 0.25f;
    EXPECT_NEAR(TaitEquation(s).pressure(950.0f), 0.25 * raw, 1e-5 * std::abs(raw));
    // Above rest density the mode does not matter.
    const float above = TaitEquation(s).pressure(1010.0f);
    s.negativePressure = NegativePressure::Clamp;
    EXPECT_EQ(TaitEquation(s).pressure(1010.0f), above);
    s.negativePressure = NegativePressure::Allow;
    EXPECT_EQ(TaitEquation(s).pressure(1010.0f), above);
}
