// Conservation tests of the whole sub-step (solver/Simulation.h): two blocks of fluid collide
// without gravity in the middle of a large container, so no particle comes near a wall.
// Pressure, artificial viscosity, Mueller viscosity and Akinci surface tension are all
// pairwise antisymmetric, so total linear momentum is conserved up to float rounding.
// Pressure and artificial viscosity act along r_ij (central forces), and symplectic Euler
// keeps L = sum m x x v exactly for central forces, so angular momentum is conserved to
// rounding with those alone, and approximately once the non-central viscosity and curvature
// terms are on. Mass (particle count and mass) is constant.

#include "solver/Simulation.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace sph;

namespace {

using Vec3d = Eigen::Vector3d;

struct Totals {
    Vec3d momentum = Vec3d::Zero();        ///< sum m v
    Vec3d angularMomentum = Vec3d::Zero(); ///< sum m x x v about the origin
    double momentumScale = 0.0;            ///< sum m |v|
    double angularScale = 0.0;             ///< sum m |x| |v|
    double mass = 0.0;
};

Totals totals(const Simulation& sim) {
    Totals t;
    const FluidParticles& f = sim.fluid();
    const double m = sim.particleMass();
    for (std::size_t i = 0; i < f.size(); ++i) {
        const Vec3d x = f.x[i].cast<double>(), v = f.v[i].cast<double>();
        t.momentum += m * v;
        t.angularMomentum += m * x.cross(v);
        t.momentumScale += m * v.norm();
        t.angularScale += m * x.norm() * v.norm();
        t.mass += m;
    }
    return t;
}

/// Two 6 x 6 x 6 blocks (d = 0.04) touching at x = 0, offset in y, moving towards each other
/// and sideways, so that they have net linear and angular momentum. Container [-0.6, 0.6]^3.
Scene collidingBlocks() {
    Scene s;
    s.particleSpacing = 0.04f;
    s.kernelRadiusFactor = 2.0f;
    s.gravity = Vec3::Zero();
    s.container = Box{Vec3::Constant(-0.6f), Vec3::Constant(0.6f)};
    FluidBlock a, b;
    a.shape.box = Box{Vec3(-0.24f, -0.12f, -0.12f), Vec3(0.0f, 0.12f, 0.12f)};
    a.velocity = Vec3(1.0f, 0.1f, 0.0f);
    b.shape.box = Box{Vec3(0.0f, -0.04f, -0.08f), Vec3(0.24f, 0.20f, 0.16f)};
    b.velocity = Vec3(-0.6f, 0.0f, 0.2f);
    s.fluidBlocks = {a, b};
    s.fluid.negativePressure = NegativePressure::Clamp;
    return s;
}

/// Smallest distance from any fluid particle to the container walls.
float wallClearance(const Simulation& sim) {
    float best = 1e30f;
    const Box& c = sim.scene().container;
    for (const Vec3& x : sim.fluid().x)
        best = std::min(best, std::min((x - c.min).minCoeff(), (c.max - x).minCoeff()));
    return best;
}

struct RunResult {
    Totals before, after;
    double time = 0.0;
    std::size_t count = 0;
};

RunResult simulate(const Scene& scene, int steps) {
    Simulation sim(scene);
    RunResult r;
    r.count = sim.fluid().size();
    r.before = totals(sim);
    const float mass = sim.particleMass();
    for (int s = 0; s < steps; ++s) sim.step(1.0);
    r.after = totals(sim);
    r.time = sim.time();
    // Mass: the same particles, the same mass, ids still a permutation of 0 .. n-1.
    EXPECT_EQ(sim.fluid().size(), r.count);
    EXPECT_EQ(sim.particleMass(), mass);
    std::vector<std::uint32_t> ids = sim.fluid().id;
    std::sort(ids.begin(), ids.end());
    for (std::size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(ids[i], i);
    // The premise of the test: the boundary stays out of reach (more than h away).
    EXPECT_GT(wallClearance(sim), 2.0f * sim.supportRadius());
    return r;
}

} // namespace

TEST(Conservation, LinearMomentumAllForces) {
    Scene s = collidingBlocks();
    s.fluid.viscosity = 0.05f;
    s.fluid.artificialViscosity = 0.1f;
    s.fluid.surfaceTensionModel = SurfaceTensionModel::Akinci2013;
    s.fluid.surfaceTension = 1.0f;
    s.fluid.negativePressure = NegativePressure::Allow; // tension in the fluid too
    const RunResult r = simulate(s, 80);
    ASSERT_EQ(r.count, 432u);
    EXPECT_GT(r.time, 0.04); // long enough for the collision to happen
    EXPECT_EQ(r.after.mass, r.before.mass);
    const Vec3d dp = r.after.momentum - r.before.momentum;
    // Net momentum is a sizeable fraction of sum m |v|; it changes by less than 2e-6 of it
    // (measured: 1.4e-7 after 80 sub-steps).
    EXPECT_GT(r.before.momentum.norm(), 0.1 * r.before.momentumScale);
    EXPECT_LT(dp.norm(), 2e-6 * r.before.momentumScale)
        << "dp = " << dp.transpose() << ", p = " << r.before.momentum.transpose();
    // The collision really redistributed momentum between the particles: kinetic-energy
    // scale sum m |v| changed by much more than the tolerance above.
    EXPECT_GT(std::abs(r.after.momentumScale - r.before.momentumScale),
              1e-2 * r.before.momentumScale);
}

TEST(Conservation, AngularMomentumCentralForces) {
    // Pressure and artificial viscosity only: central pair forces, L conserved to rounding.
    Scene s = collidingBlocks();
    s.fluid.viscosity = 0.0f;
    s.fluid.artificialViscosity = 0.1f;
    const RunResult r = simulate(s, 80);
    const Vec3d dl = r.after.angularMomentum - r.before.angularMomentum;
    EXPECT_GT(r.before.angularMomentum.norm(), 0.05 * r.before.angularScale);
    // Measured: 1e-8 of sum m |x| |v| after 80 sub-steps.
    EXPECT_LT(dl.norm(), 1e-6 * r.before.angularScale)
        << "dL = " << dl.transpose() << ", L = " << r.before.angularMomentum.transpose();
    const Vec3d dp = r.after.momentum - r.before.momentum;
    EXPECT_LT(dp.norm(), 2e-6 * r.before.momentumScale);
}

TEST(Conservation, AngularMomentumAllForcesApproximately) {
    // With Mueller viscosity and the curvature term (not central) L drifts, but only a little
    // (measured: 7e-4 of |L| after 80 sub-steps).
    Scene s = collidingBlocks();
    s.fluid.viscosity = 0.05f;
    s.fluid.artificialViscosity = 0.1f;
    s.fluid.surfaceTensionModel = SurfaceTensionModel::Akinci2013;
    s.fluid.surfaceTension = 1.0f;
    const RunResult r = simulate(s, 80);
    const Vec3d dl = r.after.angularMomentum - r.before.angularMomentum;
    EXPECT_LT(dl.norm(), 1e-2 * r.before.angularMomentum.norm())
        << "dL = " << dl.transpose() << ", L = " << r.before.angularMomentum.transpose();
}

TEST(Conservation, RestingBlockWithoutGravityStaysAtRest) {
    // A block on the lattice, touching the floor and two walls, no gravity: the walls
    // complete the lattice, every density is rho0 or below (free surface, clamped to p = 0),
    // so nothing moves beyond rounding noise.
    Scene s;
    s.particleSpacing = 0.04f;
    s.gravity = Vec3::Zero();
    s.container = Box{Vec3::Zero(), Vec3(0.4f, 0.4f, 0.4f)};
    FluidBlock b;
    b.shape.box = Box{Vec3::Zero(), Vec3(0.24f, 0.2f, 0.24f)};
    s.fluidBlocks = {b};
    Simulation sim(s);
    const std::vector<Vec3> start = sim.fluid().x;
    double speed = 0.0;
    for (int f = 0; f < 3; ++f) speed = std::max(speed, double(sim.advanceFrame().maxSpeed));
    EXPECT_LT(speed, 1e-3);
}

TEST(Conservation, HydrostaticColumnStaysBounded) {
    // A 0.4 m column under gravity started from the uncompressed lattice: it oscillates while
    // pressure builds up (hydrostatic rho g H / (gamma B) ~ 0.44% at the bottom) and its top
    // corner particles bounce (measured over 0.2 s: up to 0.9 m/s, top at most 0.417 m), but
    // it must neither blow up nor collapse nor leak. Loose bounds, stated here:
    Scene s;
    s.particleSpacing = 0.04f;
    s.container = Box{Vec3::Zero(), Vec3(0.24f, 0.6f, 0.24f)};
    FluidBlock b;
    b.shape.box = Box{Vec3::Zero(), Vec3(0.24f, 0.4f, 0.24f)};
    s.fluidBlocks = {b};
    s.fluid.initialPressure = InitialPressure::Zero; // the harder start, as described above
    Simulation sim(s);
    ASSERT_EQ(sim.fluid().size(), 360u);
    for (int f = 0; f < 12; ++f) {
        const FrameStats st = sim.advanceFrame();
        EXPECT_LT(st.maxSpeed, 1.5f) << "frame " << f + 1;          // free fall from 0.1 m
        EXPECT_LT(st.maxDensityError, 0.05f) << "frame " << f + 1;  // 5%
        EXPECT_LT(st.meanDensityError, 0.01f) << "frame " << f + 1; // 1%
        float top = 0.0f;
        for (const Vec3& x : sim.fluid().x) {
            top = std::max(top, x.y());
            EXPECT_TRUE((x.array() >= s.container.min.array()).all() &&
                        (x.array() <= s.container.max.array()).all());
        }
        EXPECT_GT(top, 0.33f) << "frame " << f + 1; // started at 0.38
        EXPECT_LT(top, 0.45f) << "frame " << f + 1;
    }
}
