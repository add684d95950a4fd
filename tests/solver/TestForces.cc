// Tests of the external force fields (solver/forces/ExternalForces.h: exact accelerations of
// uniform, point and vortex fields with every falloff, time window and region), of the Tait
// equation of state (solver/EquationOfState.h) and of the force registry's model order.

#include "solver/EquationOfState.h"
#include "solver/Simulation.h"
#include "solver/forces/ExternalForces.h"
#include "solver/forces/SurfaceTension.h"
#include "solver/forces/Viscosity.h"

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

/// A hand-built sub-step context: fluid and boundary particles sorted by a neighbour grid of
/// cell size h over [0, 1]^3, their neighbour lists, and the kernels.
struct Context {
    explicit Context(float h) : kernels(h) {}

    /// Sorts the particles, builds the lists; positions change order, so look them up with
    /// indexOf(). Velocities and densities are given per input position.
    void build(const std::vector<Vec3>& x, const std::vector<Vec3>& v,
               const std::vector<float>& rho, const std::vector<Vec3>& boundaryX,
               float psi) {
        const Box domain{Vec3::Zero(), Vec3::Ones()};
        NeighborGrid grid(domain, kernels.h()), boundaryGrid(domain, kernels.h());
        std::vector<std::uint32_t> order;
        grid.sort(x, order);
        fluid.resize(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) {
            fluid.x[i] = x[order[i]];
            fluid.v[i] = v[order[i]];
            fluid.rho[i] = rho[order[i]];
            fluid.a[i] = Vec3::Zero();
            fluid.n[i] = Vec3::Zero();
            fluid.id[i] = order[i];
        }
        boundaryGrid.sort(boundaryX, order);
        boundary.x.clear();
        for (std::uint32_t o : order) boundary.x.push_back(boundaryX[o]);
        boundary.psi.assign(boundary.x.size(), psi);
        boundary.v.assign(boundary.x.size(), Vec3::Zero());
        boundary.a.assign(boundary.x.size(), Vec3::Zero());
        grid.buildLists(fluid.x, fluid.x, kernels.h(), fluidNeighbors);
        boundaryGrid.buildLists(fluid.x, boundary.x, kernels.h(), boundaryNeighbors);
    }
    /// Sorted index of the particle given as input number `id`.
    std::size_t indexOf(std::uint32_t id) const {
        return std::size_t(std::find(fluid.id.begin(), fluid.id.end(), id) - fluid.id.begin());
    }
    StepContext context(double time = 0.0) {
        return StepContext{fluid,   boundary, fluidNeighbors, boundaryNeighbors,
                           kernels, mass,     restDensity,    time};
    }

    Kernels kernels;
    float mass = 0.001f;
    float restDensity = 1000.0f;
    FluidParticles fluid;
    BoundaryParticles boundary;
    NeighborLists fluidNeighbors, boundaryNeighbors;
};

using Vec3d = Eigen::Vector3d;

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

TEST(ExternalForces, AddsGravityAndFieldsAtTheStepTime) {
    Context c(0.1f);
    c.build({Vec3(0.2f, 0.2f, 0.2f), Vec3(0.8f, 0.5f, 0.5f)}, {Vec3::Zero(), Vec3::Zero()},
            {1000.0f, 1000.0f}, {}, 0.0f);
    ForceField wind;
    wind.acceleration = Vec3(2, 0, 0);
    wind.hasRegion = true;
    wind.region = Box{Vec3(0.5f, 0, 0), Vec3(1, 1, 1)};
    wind.startTime = 1.0f;
    const ExternalForces ext(Vec3(0, -9.81f, 0), {wind});
    c.fluid.a[0] = Vec3(0, 0, 1); // forces add to what is there
    StepContext early = c.context(0.5);
    ext.addAccelerations(early);
    const std::size_t inside = c.indexOf(1), outside = c.indexOf(0);
    EXPECT_EQ(c.fluid.a[inside], Vec3(0, -9.81f, 0) + (inside == 0 ? Vec3(0, 0, 1) : Vec3::Zero()));
    std::fill(c.fluid.a.begin(), c.fluid.a.end(), Vec3::Zero());
    StepContext late = c.context(1.5);
    ext.addAccelerations(late);
    EXPECT_EQ(c.fluid.a[inside], Vec3(2, -9.81f, 0));
    EXPECT_EQ(c.fluid.a[outside], Vec3(0, -9.81f, 0));
}

TEST(ViscosityMueller2003, TwoParticlesExact) {
    // a_i = (mu / rho_i) m (v_j - v_i) / rho_j lap W(r), r = 0.5 h; the forces m a_i cancel.
    const float h = 0.1f, mu = 0.3f;
    Context c(h);
    const Vec3 x0(0.5f, 0.5f, 0.5f), x1 = x0 + Vec3(0.3f * h, 0.4f * h, 0.0f);
    const Vec3 v0(0.1f, 0.0f, 0.0f), v1(1.0f, -2.0f, 0.5f);
    c.build({x0, x1}, {v0, v1}, {1000.0f, 1100.0f}, {}, 0.0f);
    StepContext ctx = c.context();
    ViscosityMueller2003(mu, 0.0f).addAccelerations(ctx);
    const double lap = 45.0 / (3.14159265358979 * std::pow(0.1, 6.0)) * (0.1 - 0.05);
    const Vec3d want0 = (v1 - v0).cast<double>() * (mu / 1000.0 * c.mass / 1100.0 * lap);
    const Vec3d want1 = (v0 - v1).cast<double>() * (mu / 1100.0 * c.mass / 1000.0 * lap);
    const Vec3d got0 = c.fluid.a[c.indexOf(0)].cast<double>();
    const Vec3d got1 = c.fluid.a[c.indexOf(1)].cast<double>();
    EXPECT_LT((got0 - want0).norm(), 1e-5 * want0.norm()) << got0.transpose();
    EXPECT_LT((got1 - want1).norm(), 1e-5 * want1.norm()) << got1.transpose();
    EXPECT_LT((got0 + got1).norm(), 1e-6 * got0.norm());
    // Beyond h nothing happens.
    c.build({x0, x0 + Vec3(1.01f * h, 0, 0)}, {v0, v1}, {1000.0f, 1000.0f}, {}, 0.0f);
    StepContext far = c.context();
    ViscosityMueller2003(mu, 0.0f).addAccelerations(far);
    EXPECT_EQ(c.fluid.a[0], Vec3::Zero());
    EXPECT_EQ(c.fluid.a[1], Vec3::Zero());
}

TEST(ViscosityMueller2003, WallsAreFluidAtRest) {
    // One particle moving along a wall particle 0.25 h away: a = -(mu_b / rho) v psi / rho lap W.
    const float h = 0.1f, muB = 0.2f, psi = 0.002f;
    Context c(h);
    const Vec3 x0(0.5f, 0.5f, 0.5f), v0(0.5f, 0.0f, -0.25f);
    c.build({x0}, {v0}, {1050.0f}, {x0 - Vec3(0, 0.25f * h, 0)}, psi);
    StepContext ctx = c.context();
    ViscosityMueller2003(0.0f, muB).addAccelerations(ctx);
    const double lap = 45.0 / (3.14159265358979 * std::pow(0.1, 6.0)) * (0.1 - 0.025);
    const Vec3d want = -v0.cast<double>() * (muB / 1050.0 * psi / 1050.0 * lap);
    EXPECT_LT((c.fluid.a[0].cast<double>() - want).norm(), 1e-5 * want.norm());
    // Free slip without boundary viscosity.
    c.fluid.a[0] = Vec3::Zero();
    ViscosityMueller2003(0.3f, 0.0f).addAccelerations(ctx);
    EXPECT_EQ(c.fluid.a[0], Vec3::Zero());
}

namespace {

/// The cohesion part of the Akinci acceleration of sorted particle i (eq. 16 with K_ij),
/// per unit gamma, from the context's positions and densities.
Vec3d cohesionPart(const Context& c, std::size_t i) {
    Vec3d acc = Vec3d::Zero();
    const std::uint32_t* nb = c.fluidNeighbors.data(i);
    for (std::uint32_t n = 0; n < c.fluidNeighbors.count(i); ++n) {
        const std::uint32_t j = nb[n];
        if (j == i) continue;
        const Vec3d r = (c.fluid.x[i] - c.fluid.x[j]).cast<double>();
        const double k = 2.0 * c.restDensity / (double(c.fluid.rho[i]) + c.fluid.rho[j]);
        acc -= k * c.mass * c.kernels.cohesion(float(r.norm())) * r / r.norm();
    }
    return acc;
}

} // namespace

TEST(SurfaceTensionAkinci2013, TwoParticlesExact) {
    // Eq. (18): n_i = h m sum_j grad W(r_ij) / rho_j, so |n_i| = h m |gradFactor(r^2)| r / rho_j
    // along r_ij; eqs. (16, 19 to 21): a_i = gamma K_ij (-(n_i - n_j) - m C(r) r_ij / r),
    // K_ij = 2 rho0 / (rho_i + rho_j); the pair's accelerations cancel (equal masses).
    const float h = 0.1f, gamma = 0.7f;
    for (float q : {0.3f, 0.45f, 0.6f, 0.85f}) {
        Context c(h);
        const Vec3 x0(0.5f, 0.5f, 0.5f), x1 = x0 + q * h * Vec3(0.6f, 0.0f, 0.8f);
        const float rho0 = 980.0f, rho1 = 1030.0f;
        c.build({x0, x1}, {Vec3::Zero(), Vec3::Zero()}, {rho0, rho1}, {}, 0.0f);
        SurfaceTensionAkinci2013 st(gamma);
        StepContext ctx = c.context();
        st.prepare(ctx);
        st.addAccelerations(ctx);
        const std::size_t i0 = c.indexOf(0), i1 = c.indexOf(1);
        const Vec3d r01 = (x0 - x1).cast<double>();
        const double r = r01.norm();
        const double g = std::abs(c.kernels.poly6GradFactor(float(r * r)));
        const Vec3d n0 = c.fluid.n[i0].cast<double>(), n1 = c.fluid.n[i1].cast<double>();
        EXPECT_NEAR(n0.norm(), double(h) * c.mass * g * r / rho1, 1e-5 * n0.norm()) << q;
        EXPECT_NEAR(n1.norm(), double(h) * c.mass * g * r / rho0, 1e-5 * n1.norm()) << q;
        EXPECT_NEAR(std::abs(n0.dot(r01)), n0.norm() * r, 1e-5 * n0.norm() * r) << q;
        const double k = 2.0 * c.restDensity / (rho0 + rho1);
        const double coh = c.kernels.cohesion(float(r));
        const Vec3d a0 = gamma * k * (-(n0 - n1) - c.mass * coh * r01 / r);
        const Vec3d got0 = c.fluid.a[i0].cast<double>(), got1 = c.fluid.a[i1].cast<double>();
        EXPECT_LT((got0 - a0).norm(), 1e-5 * a0.norm()) << q << ": " << got0.transpose();
        EXPECT_LT((got0 + got1).norm(), 1e-6 * got0.norm()) << q;
        // The paper's sign (as in SPlisHSPlasH): the normal is the colour-field gradient,
        // pointing into the fluid, i.e. from particle 0 towards particle 1.
        EXPECT_LT(n0.dot(r01), 0.0) << q;
        // With it the curvature term alone pushes the pair apart (measured; cohesion is what
        // pulls a drop together, see DropIsPulledIn).
        const Vec3d curvature = got0 - gamma * cohesionPart(c, i0);
        EXPECT_GT(curvature.dot(r01), 0.0) << q;
        if (q > 0.5f) {
            EXPECT_LT(got0.dot(r01), 0.0) << q;
        }
    }
}

TEST(SurfaceTensionAkinci2013, DropIsPulledIn) {
    // A drop of radius 4.5 d on the lattice (d = h / 2). Surface tension must compress a
    // convex drop (Laplace pressure): on the outer layer the total acceleration points inward
    // on average. The normals of eq. (18) point into the fluid (the paper's sign). Measured
    // for the record, gamma = 1: the mean radial acceleration of the outer layer is -68.9
    // m/s^2 from cohesion and +9.2 (outward) from the curvature term, which with this sign
    // pushes a convex surface out; cohesion dominates.
    const float h = 0.1f, d = 0.05f;
    Context c(h);
    c.mass = 1000.0f * d * d * d;
    const Vec3 centre(0.5f, 0.5f, 0.5f);
    std::vector<Vec3> x;
    for (int k = -5; k <= 5; ++k)
        for (int j = -5; j <= 5; ++j)
            for (int i = -5; i <= 5; ++i) {
                const Vec3 p = centre + d * Vec3(i + 0.5f, j + 0.5f, k + 0.5f);
                if ((p - centre).norm() < 4.5f * d) x.push_back(p);
            }
    c.build(x, std::vector<Vec3>(x.size(), Vec3::Zero()), std::vector<float>(x.size(), 0.0f),
            {}, 0.0f);
    for (std::size_t i = 0; i < x.size(); ++i) { // densities by eq. (8)
        float rho = 0.0f;
        for (std::uint32_t n = 0; n < c.fluidNeighbors.count(i); ++n) {
            const std::uint32_t j = c.fluidNeighbors.data(i)[n];
            rho += c.mass * c.kernels.poly6((c.fluid.x[i] - c.fluid.x[j]).squaredNorm());
        }
        c.fluid.rho[i] = rho;
    }
    const float gamma = 1.0f;
    SurfaceTensionAkinci2013 st(gamma);
    StepContext ctx = c.context();
    st.prepare(ctx);
    st.addAccelerations(ctx);
    double radial = 0.0, curvature = 0.0, cohesion = 0.0;
    int surface = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const Vec3d out = (c.fluid.x[i] - centre).cast<double>().normalized();
        if ((c.fluid.x[i] - centre).norm() < 3.5f * d) continue;
        ++surface;
        const Vec3d a = c.fluid.a[i].cast<double>();
        radial += a.dot(out);
        cohesion += gamma * cohesionPart(c, i).dot(out);
        curvature += (a - gamma * cohesionPart(c, i)).dot(out);
        // Into the fluid (the lattice drop has flat facets, so only the hemisphere).
        EXPECT_LT(c.fluid.n[i].cast<double>().dot(out), 0.0) << "particle " << i;
    }
    ASSERT_GT(surface, 100);
    EXPECT_LT(radial / surface, 0.0) << "surface tension pushes the drop's surface out";
    EXPECT_LT(cohesion / surface, -50.0);
    EXPECT_LT(std::abs(curvature / surface), 0.25 * std::abs(cohesion / surface));
    // Normals vanish where the neighbourhood is complete (the centre) and not at the surface.
    const std::size_t middle = std::size_t(std::min_element(c.fluid.x.begin(), c.fluid.x.end(),
        [&](const Vec3& p, const Vec3& q) {
            return (p - centre).norm() < (q - centre).norm();
        }) - c.fluid.x.begin());
    EXPECT_LT(c.fluid.n[middle].norm(), 1e-3f);
    // And the net force on the drop is zero.
    Vec3d total = Vec3d::Zero();
    double scale = 0.0;
    for (const Vec3& a : c.fluid.a) {
        total += a.cast<double>();
        scale += a.norm();
    }
    EXPECT_LT(total.norm(), 1e-6 * scale);
}

TEST(AdhesionAkinci2013, PullsTowardsWalls) {
    // a_i = -beta psi A(|r|) r / |r|, r = x_i - x_b: towards the wall particle, for h/2 < r < h.
    const float h = 0.1f, beta = 2.0f, psi = 0.003f;
    Context c(h);
    const Vec3 x0(0.5f, 0.5f, 0.5f);
    c.build({x0}, {Vec3::Zero()}, {1000.0f}, {x0 + Vec3(0.75f * h, 0, 0)}, psi);
    StepContext ctx = c.context();
    AdhesionAkinci2013(beta).addAccelerations(ctx);
    const double want = beta * psi * c.kernels.adhesion(0.75f * h);
    EXPECT_GT(want, 0.0);
    EXPECT_NEAR(c.fluid.a[0].x(), want, 1e-5 * want);
    EXPECT_EQ(c.fluid.a[0].y(), 0.0f);
    EXPECT_EQ(c.fluid.a[0].z(), 0.0f);
    // Closer than h/2: no adhesion.
    c.build({x0}, {Vec3::Zero()}, {1000.0f}, {x0 + Vec3(0, 0, -0.3f * h)}, psi);
    StepContext near = c.context();
    AdhesionAkinci2013(beta).addAccelerations(near);
    EXPECT_EQ(c.fluid.a[0], Vec3::Zero());
}
