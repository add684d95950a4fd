// Determinism of the solver (solver/Simulation.h): the same scene run for a few frames with
// one and with two TBB threads gives bit-identical positions, velocities and densities
// (compared per particle id with memcmp), and so do two runs with the same thread count.

#include "solver/Simulation.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>
#include <vector>

using namespace sph;

namespace {

/// A dam break of 12^3 = 1728 particles (more than the parallel grain sizes, so the loops
/// really split) with every model on: gravity, a vortex field, Mueller and boundary
/// viscosity, artificial viscosity, surface tension, adhesion, and a sphere obstacle.
Scene damBreak() {
    Scene s;
    s.particleSpacing = 0.025f;
    s.container = Box{Vec3(0, 0, 0), Vec3(0.5f, 0.4f, 0.4f)};
    FluidBlock b;
    b.shape.box = Box{Vec3(0, 0, 0), Vec3(0.3f, 0.3f, 0.3f)};
    b.velocity = Vec3(0.3f, 0.0f, -0.1f);
    s.fluidBlocks.push_back(b);
    Shape ball;
    ball.kind = Shape::Kind::Sphere;
    ball.center = Vec3(0.42f, 0.05f, 0.2f);
    ball.radius = 0.06f;
    s.obstacles.push_back(ball);
    ForceField vortex;
    vortex.kind = ForceField::Kind::Vortex;
    vortex.center = Vec3(0.25f, 0.0f, 0.2f);
    vortex.strength = 2.0f;
    vortex.falloff = ForceField::Falloff::InverseSquare;
    vortex.coreRadius = 0.1f;
    s.forces.push_back(vortex);
    s.fluid.viscosity = 0.02f;
    s.fluid.boundaryViscosity = 0.01f;
    s.fluid.artificialViscosity = 0.1f;
    s.fluid.surfaceTensionModel = SurfaceTensionModel::Akinci2013;
    s.fluid.surfaceTension = 0.2f;
    s.fluid.adhesion = 0.5f;
    return s;
}

/// The state after `frames` frames with at most `threads` threads, indexed by particle id.
struct State {
    std::vector<Vec3> x, v;
    std::vector<float> rho;
    double time = 0.0;
    int substeps = 0;
};

State runWith(int threads, int frames, const Scene& scene = damBreak()) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    Simulation sim(scene);
    State out;
    for (int f = 0; f < frames; ++f) out.substeps += sim.advanceFrame().substeps;
    const FluidParticles& p = sim.fluid();
    out.x.resize(p.size());
    out.v.resize(p.size());
    out.rho.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        out.x[p.id[i]] = p.x[i];
        out.v[p.id[i]] = p.v[i];
        out.rho[p.id[i]] = p.rho[i];
    }
    out.time = sim.time();
    return out;
}

void expectIdentical(const State& a, const State& b) {
    ASSERT_EQ(a.x.size(), b.x.size());
    EXPECT_EQ(a.substeps, b.substeps);
    EXPECT_EQ(a.time, b.time);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.x.size(); ++i) {
        if (std::memcmp(a.x[i].data(), b.x[i].data(), sizeof(float) * 3) != 0 ||
            std::memcmp(a.v[i].data(), b.v[i].data(), sizeof(float) * 3) != 0 ||
            std::memcmp(&a.rho[i], &b.rho[i], sizeof(float)) != 0) {
            if (differ++ < 5)
                ADD_FAILURE() << "particle id " << i << ": x " << a.x[i].transpose() << " vs "
                              << b.x[i].transpose() << ", v " << a.v[i].transpose() << " vs "
                              << b.v[i].transpose();
        }
    }
    EXPECT_EQ(differ, 0u);
}

} // namespace

TEST(Determinism, OneAndTwoThreadsBitIdentical) {
    const State one = runWith(1, 3);
    const State two = runWith(2, 3);
    ASSERT_EQ(one.x.size(), 1728u);
    EXPECT_GT(one.substeps, 3);
    // The fluid moved (the comparison is not of the initial state).
    std::size_t moved = 0;
    for (const Vec3& v : one.v) moved += v.norm() > 0.05f;
    EXPECT_GT(moved, one.v.size() / 2);
    expectIdentical(one, two);
}

// The continuity density (fluid.densityEquation) with its diffusion and the cubic spline:
// the carried density is permuted with the particles and summed in the same order.
TEST(Determinism, ContinuityDensityOneAndTwoThreadsBitIdentical) {
    Scene s = damBreak();
    s.fluid.densityEquation = DensityEquation::Continuity;
    s.fluid.densityDiffusion = 0.1f;
    s.kernelType = KernelType::CubicSpline;
    const State one = runWith(1, 3, s);
    expectIdentical(one, runWith(2, 3, s));
    // Not the summation density: the two runs differ.
    const State summed = runWith(2, 3);
    EXPECT_NE(std::memcmp(one.rho.data(), summed.rho.data(), one.rho.size() * sizeof(float)), 0);
}

TEST(Determinism, RepeatedRunsBitIdentical) {
    expectIdentical(runWith(2, 2), runWith(2, 2));
}

// DFSPH (pressure.solver): its solves sum in fixed blocks and its warm starts are carried
// fields, so 1 and 2 threads give the same bits with every model of damBreak() on.
TEST(Determinism, DfsphOneAndTwoThreadsBitIdentical) {
    Scene s = damBreak();
    s.pressure.solver = PressureSolverKind::Dfsph;
    s.kernelType = KernelType::CubicSpline;
    const State one = runWith(1, 3, s);
    ASSERT_EQ(one.x.size(), 1728u);
    expectIdentical(one, runWith(2, 3, s));
    // Not the weakly compressible run: fewer sub-steps.
    EXPECT_LT(one.substeps, runWith(2, 3).substeps);
}

// The position correction's second solve and its velocities after the move, the same way.
TEST(Determinism, DfsphPositionCorrectionOneAndTwoThreadsBitIdentical) {
    Scene s = damBreak();
    s.pressure.solver = PressureSolverKind::Dfsph;
    s.pressure.densityCorrection = DensityCorrection::Position;
    s.kernelType = KernelType::CubicSpline;
    const State one = runWith(1, 3, s);
    ASSERT_EQ(one.x.size(), 1728u);
    expectIdentical(one, runWith(2, 3, s));
}
