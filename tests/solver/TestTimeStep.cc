// Tests of the sub-step rule and the frame split (solver/TimeStep.h), and of the frame timing
// of Simulation::advanceFrame (time() is exactly k / fps after k frames).

#include "solver/Simulation.h"
#include "solver/TimeStep.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace sph;

namespace {

/// The sub-steps a frame of length `frame` is cut into with a fixed proposed step `dt`,
/// using the loop of Simulation::advanceFrame.
std::vector<double> splitFrame(double frame, double dt, double start = 0.0) {
    std::vector<double> steps;
    const double target = start + frame;
    double t = start;
    while (target - t > 1e-9 * target) {
        const double s = clipToFrame(dt, target - t);
        steps.push_back(s);
        t += s;
        if (steps.size() > 100000) break; // no progress: fail below rather than hang
    }
    return steps;
}

} // namespace

TEST(TimeStep, StableTimeStepBranches) {
    const double h = 0.04, cs = 30.0;
    const double courant = 0.4 * h / cs; // 5.333e-4 s
    // No acceleration: the Courant branch, times the scale.
    EXPECT_DOUBLE_EQ(stableTimeStep(h, cs, 0.0, 1.0, 1.0), courant);
    EXPECT_DOUBLE_EQ(stableTimeStep(h, cs, 0.0, 0.5, 1.0), 0.5 * courant);
    // Small acceleration (force branch 0.25 sqrt(h / a) = 0.0158 s > Courant): still Courant.
    EXPECT_DOUBLE_EQ(stableTimeStep(h, cs, 10.0, 1.0, 1.0), courant);
    // Large acceleration: the force branch, 0.25 sqrt(0.04 / 1e6) = 5e-5 s.
    EXPECT_DOUBLE_EQ(stableTimeStep(h, cs, 1.0e6, 1.0, 1.0), 0.25 * std::sqrt(h / 1.0e6));
    EXPECT_DOUBLE_EQ(stableTimeStep(h, cs, 1.0e6, 0.8, 1.0), 0.8 * 0.25 * std::sqrt(h / 1.0e6));
    // The crossover: 0.25 sqrt(h / a) = 0.4 h / c  <=>  a = h (0.25 c / 0.4 h)^2.
    const double across = h * std::pow(0.25 * cs / (0.4 * h), 2.0);
    EXPECT_NEAR(stableTimeStep(h, cs, 0.99 * across, 1.0, 1.0), courant, 1e-15);
    EXPECT_LT(stableTimeStep(h, cs, 1.01 * across, 1.0, 1.0), courant);
    // The cap applies after the scale.
    EXPECT_DOUBLE_EQ(stableTimeStep(h, cs, 0.0, 1.0, 1e-4), 1e-4);
    EXPECT_DOUBLE_EQ(stableTimeStep(h, cs, 0.0, 0.1, 1e-4), 0.1 * courant);
    EXPECT_DOUBLE_EQ(stableTimeStep(1.0, 1.0, 0.0, 1.0, 1.0 / 240.0), 1.0 / 240.0);
}

TEST(TimeStep, ClipToFrameRules) {
    EXPECT_EQ(clipToFrame(0.01, 0.1), 0.01);   // plenty left
    EXPECT_EQ(clipToFrame(0.01, 0.02), 0.01);  // exactly two steps left
    EXPECT_EQ(clipToFrame(0.01, 0.015), 0.0075); // a sliver would remain: split evenly
    EXPECT_EQ(clipToFrame(0.01, 0.01), 0.01);  // the last step lands on the frame
    EXPECT_EQ(clipToFrame(0.01, 0.004), 0.004);
}

TEST(TimeStep, SubStepsSumToTheFrame) {
    const double frames[] = {1.0 / 60.0, 1.0 / 24.0, 1.0 / 30.0, 0.1, 1.0 / 120.0};
    for (double frame : frames) {
        for (double dt : {1e-3, 1.0 / 240.0, 3.3e-3, 4.9e-3, 0.007, 0.0099, 5.333e-4}) {
            for (double start : {0.0, 7.0 * frame, 1234.0 * frame}) {
                const std::vector<double> steps = splitFrame(frame, dt, start);
                ASSERT_FALSE(steps.empty());
                ASSERT_LT(steps.size(), 100000u);
                double t = start;
                for (double s : steps) t += s;
                EXPECT_NEAR(t, start + frame, 1e-15 * std::max(1.0, start + frame))
                    << "frame " << frame << ", dt " << dt << ", start " << start;
                double sum = 0.0;
                for (double s : steps) sum += s;
                EXPECT_NEAR(sum, frame, 1e-12 * std::max(1.0, start))
                    << "frame " << frame << ", dt " << dt;
                for (std::size_t i = 0; i < steps.size(); ++i) {
                    EXPECT_LE(steps[i], dt);
                    if (frame >= dt) {
                        EXPECT_GE(steps[i], 0.5 * dt * (1.0 - 1e-9))
                            << "step " << i << " of frame " << frame << ", dt " << dt;
                    }
                }
                if (frame < dt) {
                    EXPECT_EQ(steps.size(), 1u);
                }
                // The count is the fewest steps of at most dt.
                EXPECT_LE(steps.size(), std::size_t(std::ceil(frame / dt)) + 1);
            }
        }
    }
}

TEST(Simulation, FrameTimingIsExact) {
    Scene s;
    s.particleSpacing = 0.05f;
    s.container = Box{Vec3(0, 0, 0), Vec3(0.4f, 0.4f, 0.4f)};
    FluidBlock b;
    b.shape.box = Box{Vec3(0, 0, 0), Vec3(0.2f, 0.2f, 0.2f)};
    s.fluidBlocks.push_back(b);
    for (double fps : {60.0, 24.0, 29.97}) {
        s.time.fps = fps;
        Simulation sim(s);
        EXPECT_EQ(sim.fluid().size(), 64u);
        EXPECT_EQ(sim.time(), 0.0);
        EXPECT_EQ(sim.frame(), 0);
        for (int k = 1; k <= 3; ++k) {
            const FrameStats st = sim.advanceFrame();
            EXPECT_EQ(sim.time(), k / fps) << "fps " << fps;
            EXPECT_EQ(sim.frame(), k);
            EXPECT_EQ(st.frame, k);
            EXPECT_EQ(st.time, k / fps);
            EXPECT_GE(st.substeps, 1);
            EXPECT_LE(st.maxTimeStep, double(s.time.maxTimeStep) * (1 + 1e-12));
            EXPECT_GT(st.minTimeStep, 0.0);
            // Sub-steps of at most maxTimeStep, at least half of it except the frame's split.
            EXPECT_GE(st.substeps, int(std::ceil((1.0 / fps) / s.time.maxTimeStep - 1e-9)));
        }
    }
    // An empty scene is refused.
    Scene empty = s;
    empty.fluidBlocks.clear();
    EXPECT_THROW(Simulation{empty}, std::invalid_argument);
}

TEST(Simulation, FluidStaysInsideContainerAndOutOfObstacles) {
    // A block thrown at 4 m/s against a wall, past a sphere and a box obstacle, under gravity:
    // after every frame every particle is inside the container and outside the solids.
    Scene s;
    s.particleSpacing = 0.04f;
    s.container = Box{Vec3(0, 0, 0), Vec3(0.6f, 0.4f, 0.32f)};
    FluidBlock b;
    b.shape.box = Box{Vec3(0.0f, 0.08f, 0.0f), Vec3(0.24f, 0.32f, 0.24f)};
    b.velocity = Vec3(4.0f, -1.0f, 0.5f);
    s.fluidBlocks.push_back(b);
    Shape ball;
    ball.kind = Shape::Kind::Sphere;
    ball.center = Vec3(0.45f, 0.1f, 0.16f);
    ball.radius = 0.08f;
    Shape block;
    block.box = Box{Vec3(0.3f, 0.0f, 0.0f), Vec3(0.38f, 0.12f, 0.1f)};
    s.obstacles = {ball, block};
    s.time.fps = 50.0;
    Simulation sim(s);
    const std::size_t n = sim.fluid().size();
    ASSERT_GT(n, 100u);
    for (int frame = 0; frame < 4; ++frame) {
        sim.advanceFrame();
        ASSERT_EQ(sim.fluid().size(), n);
        std::size_t outside = 0, inBall = 0, inBox = 0;
        for (const Vec3& x : sim.fluid().x) {
            outside += (x.array() < s.container.min.array()).any() ||
                       (x.array() > s.container.max.array()).any();
            inBall += (x - ball.center).norm() < ball.radius * (1.0f - 1e-5f);
            inBox += (x.array() > block.box.min.array() + 1e-6f).all() &&
                     (x.array() < block.box.max.array() - 1e-6f).all();
        }
        EXPECT_EQ(outside, 0u) << "frame " << frame + 1;
        EXPECT_EQ(inBall, 0u) << "frame " << frame + 1;
        EXPECT_EQ(inBox, 0u) << "frame " << frame + 1;
    }
    // The fluid did reach the far wall region (the test is not vacuous).
    float maxX = 0.0f;
    for (const Vec3& x : sim.fluid().x) maxX = std::max(maxX, x.x());
    EXPECT_GT(maxX, 0.5f);
}

TEST(TimeStep, ViscousLimitBindsOnlyForVeryViscousFluids) {
    const double h = 0.0292, cs = 30.0;
    const double courant = 0.4 * h / cs;
    // Water-like (1e-5 m^2/s): the viscous limit 0.125 (h/2)^2 / nu is far above the Courant step.
    EXPECT_DOUBLE_EQ(sph::stableTimeStep(h, cs, 0.0, 1.0, 1.0, 1.0e-5), courant);
    // 1000 Pa s at rho0 = 1000 (nu = 1 m^2/s): the viscous limit decides.
    EXPECT_DOUBLE_EQ(sph::stableTimeStep(h, cs, 0.0, 1.0, 1.0, 1.0), 0.125 * 0.25 * h * h);
}
