// Settling before the first frame (time.settle, Simulation::settle()): dynamic relaxation of
// the sampled fluid, which then starts at rest at t = 0.

#include "solver/Simulation.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <vector>

using namespace sph;

namespace {

/// Water 0.1 m deep in a 0.1 x 0.2 x 0.1 m tank, d = 0.02: 5 x 5 x 5 = 125 particles, with
/// the options docs/physics.md recommends for water at rest (the continuity density and the
/// cubic spline).
Scene pool() {
    Scene s;
    s.particleSpacing = 0.02f;
    s.container = Box{Vec3(0, 0, 0), Vec3(0.1f, 0.2f, 0.1f)};
    FluidBlock b;
    b.shape.box = Box{Vec3(0, 0, 0), Vec3(0.1f, 0.1f, 0.1f)};
    s.fluidBlocks.push_back(b);
    s.fluid.speedOfSound = 20.0f;
    s.fluid.densityEquation = DensityEquation::Continuity;
    s.kernelType = KernelType::CubicSpline;
    s.time.fps = 30.0;
    return s;
}

/// Positions and velocities by particle id.
struct State {
    std::vector<Vec3> x, v;
};

State byId(const Simulation& sim) {
    const FluidParticles& p = sim.fluid();
    State out;
    out.x.resize(p.size());
    out.v.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        out.x[p.id[i]] = p.x[i];
        out.v[p.id[i]] = p.v[i];
    }
    return out;
}

bool sameBits(const State& a, const State& b) {
    return a.x.size() == b.x.size() &&
           std::memcmp(a.x.data(), b.x.data(), a.x.size() * sizeof(Vec3)) == 0 &&
           std::memcmp(a.v.data(), b.v.data(), a.v.size() * sizeof(Vec3)) == 0;
}

float fastest(const Simulation& sim) {
    float v2 = 0.0f;
    for (const Vec3& v : sim.fluid().v)
        v2 = std::max(v2, v.squaredNorm());
    return std::sqrt(v2);
}

} // namespace

TEST(Settle, NothingWithoutTheKey) {
    const Scene s = pool();
    Simulation settled(s), fresh(s);
    const Simulation::SettleStats st = settled.settle();
    EXPECT_EQ(0, st.substeps);
    EXPECT_EQ(0.0, settled.time());
    EXPECT_TRUE(sameBits(byId(settled), byId(fresh)));
}

TEST(Settle, StartsAtRestAtTimeZeroFromRelaxedPositions) {
    Scene s = pool();
    const State sampled = byId(Simulation(s));
    s.time.settle = 0.3;
    Simulation sim(s);
    const Simulation::SettleStats st = sim.settle();
    EXPECT_GT(st.substeps, 100); // WCSPH's sub-steps of about 0.4 h / c_s = 0.8 ms
    EXPECT_EQ(0.0, sim.time());
    EXPECT_EQ(0, sim.frame());
    const State relaxed = byId(sim);
    float moved = 0.0f;
    for (std::size_t i = 0; i < relaxed.x.size(); ++i) {
        EXPECT_EQ(Vec3::Zero(), relaxed.v[i]) << "particle id " << i;
        moved = std::max(moved, (relaxed.x[i] - sampled.x[i]).norm());
    }
    // The damping ends in the discrete balance: the particles moved, by a fraction of d.
    EXPECT_GT(moved, 1e-5f);
    EXPECT_LT(moved, 0.5f * s.particleSpacing);
    // Released, the settled pool moves less in its first frame than the sampled one does.
    Simulation unsettled(pool());
    sim.advanceFrame();
    unsettled.advanceFrame();
    EXPECT_LT(fastest(sim), 0.1f * fastest(unsettled))
        << fastest(sim) << " against " << fastest(unsettled);
    EXPECT_NEAR(1.0 / 30.0, sim.time(), 1e-12);
}

// While settling, an obstacle stands where its motion starts: the settled fluid is the same
// bits whatever the motion (a paddle oscillating 1 or 3 cm at 2 Hz).
TEST(Settle, ObstaclesStandStillWhileSettling) {
    Scene s = pool();
    s.container.max.x() = 0.2f;
    s.fluidBlocks[0].shape.box.max.x() = 0.2f; // on both sides of the paddle
    Shape paddle;
    paddle.box = Box{Vec3(0.1f, 0.0f, 0.0f), Vec3(0.12f, 0.2f, 0.1f)};
    paddle.motion.kind = Motion::Kind::Oscillation;
    paddle.motion.direction = Vec3(1, 0, 0);
    paddle.motion.amplitude = 0.01f;
    paddle.motion.frequency = 2.0f;
    s.obstacles.push_back(paddle);
    s.time.settle = 0.2;
    Simulation small(s);
    ASSERT_TRUE(small.obstaclesMove());
    small.settle();
    s.obstacles[0].motion.amplitude = 0.03f;
    Simulation large(s);
    large.settle();
    EXPECT_TRUE(sameBits(byId(small), byId(large)));
    // After it the paddles move, each as far as its amplitude.
    small.advanceFrame();
    large.advanceFrame();
    EXPECT_GT(fastest(large), 2.0f * fastest(small));
    EXPECT_GT(fastest(small), 0.01f); // the paddle's top speed: 2 pi f A = 0.13 m/s
}

TEST(Settle, OneAndTwoThreadsBitIdentical) {
    Scene s = pool();
    s.time.settle = 0.1;
    auto run = [&](int threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        Simulation sim(s);
        sim.settle();
        sim.advanceFrame();
        return byId(sim);
    };
    EXPECT_TRUE(sameBits(run(1), run(2)));
}

TEST(Settle, OnlyBeforeTheFirstFrame) {
    Scene s = pool();
    s.time.settle = 0.1;
    Simulation sim(s);
    sim.advanceFrame();
    EXPECT_THROW(sim.settle(), std::logic_error);
}
