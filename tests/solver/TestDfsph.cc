// Divergence-free SPH (solver/pressure/Dfsph.h, `pressure.solver: "dfsph"`): a resting pool
// holds the hydrostatic pressure with sub-steps bound by the flow rather than the speed of
// sound, the sub-step follows the CFL condition exactly, the solves meet their tolerance in a
// dam break, and the solver's counters reach the frame statistics.

#include "solver/Simulation.h"
#include "solver/pressure/Dfsph.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

using namespace sph;

namespace {

/// Water 0.3 m deep in a 0.2 x 0.4 x 0.2 m tank, d = 0.02 m: 10 x 15 x 10 = 1500 particles.
Scene pool() {
    Scene s;
    s.particleSpacing = 0.02f;
    s.kernelType = KernelType::CubicSpline;
    s.pressure.solver = PressureSolverKind::Dfsph;
    s.container = Box{Vec3(0, 0, 0), Vec3(0.2f, 0.4f, 0.2f)};
    FluidBlock b;
    b.shape.box = Box{Vec3(0, 0, 0), Vec3(0.2f, 0.3f, 0.2f)};
    s.fluidBlocks.push_back(b);
    s.time.fps = 30.0;
    return s;
}

/// A 12^3 block released in the corner of a 0.5 x 0.4 x 0.4 m tank with a sideways push.
Scene damBreak() {
    Scene s;
    s.particleSpacing = 0.025f;
    s.kernelType = KernelType::CubicSpline;
    s.pressure.solver = PressureSolverKind::Dfsph;
    s.container = Box{Vec3(0, 0, 0), Vec3(0.5f, 0.4f, 0.4f)};
    FluidBlock b;
    b.shape.box = Box{Vec3(0, 0, 0), Vec3(0.3f, 0.3f, 0.3f)};
    b.velocity = Vec3(0.5f, 0.0f, 0.0f);
    s.fluidBlocks.push_back(b);
    return s;
}

} // namespace

TEST(Dfsph, RestingPoolHoldsTheHydrostaticPressure) {
    const Scene s = pool();
    Simulation sim(s);
    ASSERT_EQ(sim.pressureSolverName(), "pressure/dfsph");
    ASSERT_EQ(sim.fluid().size(), 1500u);
    // The fluid starts on the uncompressed lattice (the weakly compressible solver's
    // hydrostatic start compresses it along gravity).
    for (std::size_t i = 0; i < sim.fluid().size(); ++i) {
        const float y = sim.fluid().x[i].y(), j = std::round(y / 0.02f - 0.5f);
        EXPECT_EQ(y, 0.02f * (j + 0.5f)) << "particle " << i;
    }
    const float d = s.particleSpacing, rho0 = s.fluid.restDensity, g = 9.81f;
    const int layers = 15, frames = 20, averaged = 10;
    std::vector<double> pressure(layers, 0.0), height(layers, 0.0), count(layers, 0.0);
    double meanCompression = 0.0;
    for (int f = 0; f < frames; ++f) {
        const FrameStats st = sim.advanceFrame();
        // The sub-step is time.maxTimeStep (1/240 s): 8 per frame, where the speed of sound
        // would allow 0.4 h / c_s = 0.53 ms (63 per frame).
        EXPECT_EQ(st.substeps, 8) << "frame " << f + 1;
        EXPECT_EQ(st.pressureSolves, 8u);
        EXPECT_EQ(st.unconvergedSolves, 0u);
        if (f < frames - averaged) continue;
        meanCompression += st.meanDensityError / averaged;
        const FluidParticles& p = sim.fluid();
        for (std::size_t i = 0; i < p.size(); ++i) {
            // Away from the side walls (more than a support).
            const Vec3& x = p.x[i];
            if (std::min({x.x(), 0.2f - x.x(), x.z(), 0.2f - x.z()}) < s.supportRadius()) continue;
            const int k = std::min(layers - 1, static_cast<int>(x.y() / d));
            pressure[k] += p.p[i];
            height[k] += p.x[i].y();
            count[k] += 1.0;
        }
    }
    // Layers 2 to 11 (away from the floor and the free surface): each layer's time-averaged
    // pressure is within rho0 g d of the hydrostatic pressure of its depth below the surface
    // (0.3 m) (with Akinci's one-sided walls the even layers carried 16.9 down to 1.6 rho0 g d
    // and the odd ones 0.3 to 0.6 after one sub-step, docs/physics.md), and so is the slope.
    double sy = 0, sp = 0, syy = 0, syp = 0, n = 0;
    for (int k = 2; k < 12; ++k) {
        const double y = height[k] / count[k], pk = pressure[k] / count[k];
        EXPECT_NEAR(pk, rho0 * g * (0.3 - y), rho0 * g * d) << "layer " << k;
        sy += y;
        sp += pk;
        syy += y * y;
        syp += y * pk;
        n += 1.0;
    }
    const double slope = -(n * syp - sy * sp) / (n * syy - sy * sy);
    // Hydrostatic within 5%: the lattice's gradient factor M_yy = -sum_j V (y_i - y_j)^2
    // (1/r) dW/dr is 1.02 for the cubic spline with h = 2d, and the solves only push
    // (pressures >= 0, compression counted, expansion not), measured 1.027 here.
    EXPECT_NEAR(slope / (rho0 * g), 1.0, 0.05);
    // The mean compression of the summed densities: a tenth of WCSPH's usual 1%.
    EXPECT_LT(meanCompression, 1e-3);
}

TEST(Dfsph, SubStepFollowsTheCflCondition) {
    // No gravity, a block moving at 2 m/s: dt = 0.4 d / |v| = 4 ms, below time.maxTimeStep.
    Scene s = damBreak();
    s.gravity = Vec3::Zero();
    s.fluid.viscosity = 0.0f;
    s.fluidBlocks[0].shape.box = Box{Vec3(0.1f, 0.1f, 0.1f), Vec3(0.2f, 0.2f, 0.2f)};
    s.fluidBlocks[0].velocity = Vec3(0.0f, 2.0f, 0.0f);
    s.particleSpacing = 0.02f;
    Simulation sim(s);
    EXPECT_NEAR(sim.step(1.0), 0.4 * 0.02 / 2.0, 1e-9);
    // A larger CFL number allows a longer step, up to time.maxTimeStep.
    s.pressure.cflNumber = 0.8f;
    Simulation longer(s);
    EXPECT_NEAR(longer.step(1.0), s.time.maxTimeStep, 1e-9);
}

TEST(Dfsph, DamBreakSolvesMeetTheirTolerance) {
    const Scene s = damBreak();
    Simulation sim(s);
    std::uint64_t solves = 0, iterations = 0, divergence = 0;
    int substeps = 0;
    for (int f = 0; f < 24; ++f) { // 0.4 s: the front hits the far wall
        const FrameStats st = sim.advanceFrame();
        EXPECT_EQ(st.unconvergedSolves, 0u) << "frame " << f + 1;
        EXPECT_LT(st.maxDensityError, 0.2f) << "frame " << f + 1;
        solves += st.pressureSolves;
        iterations += st.pressureIterations;
        divergence += st.divergenceIterations;
        substeps += st.substeps;
    }
    EXPECT_EQ(solves, static_cast<std::uint64_t>(substeps));
    EXPECT_GT(iterations, solves); // at least one iteration a solve (most need several)
    EXPECT_GE(divergence, solves); // the divergence solve takes at least one
    // The weakly compressible rule (0.4 h / c_s = 0.67 ms) would take 600 sub-steps.
    EXPECT_LT(substeps, 200);
}

TEST(Dfsph, WithoutTheDivergenceSolveNoneIsCounted) {
    Scene s = damBreak();
    s.pressure.maxDivergenceIterations = 0;
    Simulation sim(s);
    const FrameStats st = sim.advanceFrame();
    EXPECT_GT(st.pressureIterations, 0u);
    EXPECT_EQ(st.divergenceIterations, 0u);
}

TEST(Dfsph, JacobiRelaxationIsHalfUnlessTheSupportMakesThatUnstable) {
    // docs/physics.md, "DFSPH: the Jacobi relaxation and the kernel's support": the lattice's
    // largest |S(k)|^2 / D is below 4 for every kernel at the default support of 2 d, so 1/2;
    // 4.38 (cubic spline, 2.5 d), 7.47 (3 d) and 6.24 (Wendland C2, 3 d) ask for
    // 0.8 x 2 / ratio.
    for (KernelType type : {KernelType::Mueller2003, KernelType::CubicSpline, KernelType::WendlandC2})
        EXPECT_EQ(jacobiRelaxation(Kernels(0.04f, type), 0.02f), 0.5f);
    EXPECT_NEAR(jacobiRelaxation(Kernels(0.05f, KernelType::CubicSpline), 0.02f), 0.8 * 2 / 4.38, 0.005);
    EXPECT_NEAR(jacobiRelaxation(Kernels(0.06f, KernelType::CubicSpline), 0.02f), 0.8 * 2 / 7.47, 0.005);
    EXPECT_NEAR(jacobiRelaxation(Kernels(0.06f, KernelType::WendlandC2), 0.02f), 0.8 * 2 / 6.24, 0.005);
    // A ratio of spacings: the same at another spacing.
    EXPECT_NEAR(jacobiRelaxation(Kernels(0.025f, KernelType::CubicSpline), 0.01f),
                jacobiRelaxation(Kernels(0.05f, KernelType::CubicSpline), 0.02f), 1e-5);
}

TEST(Dfsph, WideSupportsRunTheDamBreak) {
    // With the relaxation of 1/2 these diverged in the first frame (density errors of 94%,
    // speeds of 1e13 m/s, or every particle through the walls); now the density holds.
    for (auto [type, factor] : {std::pair{KernelType::CubicSpline, 2.5f},
                                std::pair{KernelType::CubicSpline, 3.0f},
                                std::pair{KernelType::WendlandC2, 3.0f}}) {
        // The column of scenes/dam_break.json at half its width, 20 x 40 x 10 particles:
        // deep enough that the conjugate gradients stop at their share of the iterations and
        // leave the projected Jacobi iteration work to do.
        Scene s = damBreak();
        s.particleSpacing = 0.0075f;
        s.container = Box{Vec3(0, 0, 0), Vec3(0.6f, 0.4f, 0.075f)};
        s.fluidBlocks[0].shape.box = Box{Vec3(0, 0, 0), Vec3(0.15f, 0.3f, 0.075f)};
        s.fluidBlocks[0].velocity = Vec3::Zero();
        s.time.fps = 60.0;
        s.kernelType = type;
        s.kernelRadiusFactor = factor;
        Simulation sim(s);
        FrameStats st;
        ASSERT_NO_THROW(st = sim.advanceFrame()) << kernelName(type) << " " << factor;
        // The smaller relaxation converges more slowly (at 3 d, 1 or 2 of the frame's 4
        // solves stop at their limit), but the fluid stays incompressible (measured: largest
        // error 0.3 to 0.6%, mean 0.01 to 0.02%) and moves as the collapse does (0.31 to
        // 0.33 m/s after 1/60 s).
        EXPECT_LT(st.maxDensityError, 0.05f) << kernelName(type) << " " << factor;
        EXPECT_LT(st.meanDensityError, 0.002f) << kernelName(type) << " " << factor;
        EXPECT_LT(st.maxSpeed, 1.0f) << kernelName(type) << " " << factor;
    }
}

namespace {

/// The kinetic plus potential energy per unit mass summed over the fluid, J/kg.
double mechanicalEnergy(const Simulation& sim, const Scene& s) {
    double e = 0.0;
    const FluidParticles& f = sim.fluid();
    for (std::size_t i = 0; i < f.size(); ++i)
        e += 0.5 * f.v[i].squaredNorm() - s.gravity.dot(f.x[i]);
    return e;
}

double rmsSpeed(const Simulation& sim) {
    double s = 0.0;
    for (const Vec3& v : sim.fluid().v)
        s += v.squaredNorm();
    return std::sqrt(s / sim.fluid().size());
}

} // namespace

TEST(Dfsph, PositionCorrectionDoesNotFeedTheDensityErrorIntoTheMotion) {
    // A closed tank full of water (no free surface), 10 x 15 x 10 particles from the lattice.
    // With the velocity form the density error that each constant-density solve corrects
    // stays in the particles' velocities; with `pressure.densityCorrection: "position"` it
    // only moves them, and the tank stays far calmer. Since the walls are free-slip for the
    // solves (docs/physics.md, "Free-slip walls"), the velocity form loses energy from 0.5 s
    // to 1.5 s and the position form gains none; before, the velocity form gained 13.2 J/kg
    // there (rms speed 0.074 -> 0.148 m/s).
    std::vector<double> meanSpeed;
    for (DensityCorrection form : {DensityCorrection::Velocity, DensityCorrection::Position}) {
        Scene s = pool();
        s.container = Box{Vec3(0, 0, 0), Vec3(0.2f, 0.3f, 0.2f)};
        s.pressure.densityCorrection = form;
        Simulation sim(s);
        ASSERT_EQ(sim.fluid().size(), 1500u);
        std::vector<double> energy, speed;
        for (int f = 0; f < 45; ++f) {
            sim.advanceFrame();
            energy.push_back(mechanicalEnergy(sim, s));
            speed.push_back(rmsSpeed(sim));
        }
        // Measured (J/kg summed over the particles, and the rms speed, at 0.5 s and 1.5 s):
        // velocity 2260.3 -> 2217.3, 0.266 -> 0.117 m/s; position 2209.4 -> 2208.3,
        // 0.037 -> 0.033 m/s (under the sanitizers' build, whose rounding differs, 0.034 ->
        // 0.047: the position form's tank is about level, not steadily calming).
        const char* name = form == DensityCorrection::Position ? "position" : "velocity";
        if (form == DensityCorrection::Position) {
            EXPECT_LT(energy[44], energy[14] + 5.0) << name; // gains nothing
            EXPECT_LT(speed[44], 0.08) << name;
        } else {
            EXPECT_LT(energy[44], energy[14]) << name;
            EXPECT_LT(speed[44], speed[14]) << name;
        }
        double sum = 0.0;
        for (int f = 14; f < 45; ++f)
            sum += speed[f];
        meanSpeed.push_back(sum / 31.0);
    }
    // The position form keeps the density error's correction out of the motion: over the
    // last second its tank moves at under half the velocity form's rms speed.
    EXPECT_LT(meanSpeed[1], 0.5 * meanSpeed[0]);
}
