/// Physics of the whole solver against analytic results and experiments: a resting column
/// (hydrostatic pressure), a zero-gravity cube rounding under surface tension, and the dam
/// break surge front against Koshizuka and Oka 1996. Resolutions are coarse so the suite
/// stays fast; docs/validation.md has the same checks at the scenes' resolution.
#include "solver/Simulation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

using namespace sph;

namespace {

Scene restingColumn() {
    Scene s;
    s.particleSpacing = 0.02f;
    s.container = {Vec3(0, 0, 0), Vec3(0.2f, 0.6f, 0.2f)};
    FluidBlock b;
    b.shape.box = {Vec3(0, 0, 0), Vec3(0.2f, 0.4f, 0.2f)};
    s.fluidBlocks.push_back(b);
    s.fluid.speedOfSound = 20.0f;
    return s;
}

} // namespace

TEST(Physics, RestingColumnStaysAtRestWithHydrostaticPressure) {
    const Scene s = restingColumn();
    Simulation sim(s);
    const float d = s.particleSpacing, H0 = 0.4f, g = 9.81f, rho0 = s.fluid.restDensity;
    ASSERT_EQ(sim.fluid().size(), 10u * 20u * 10u);

    // 1.5 s: the column settles from its lattice start; average the last 0.5 s.
    constexpr int kFrames = 90, kAveraged = 30;
    constexpr int kLayers = 9;
    std::vector<double> pSum(kLayers, 0.0);
    std::vector<int> pCount(kLayers, 0);
    double keSum = 0.0, meanErrSum = 0.0;
    for (int f = 0; f < kFrames; ++f) {
        const FrameStats st = sim.advanceFrame();
        if (f < kFrames - kAveraged) continue;
        keSum += st.kineticEnergy;
        meanErrSum += st.meanDensityError;
        const FluidParticles& fl = sim.fluid();
        for (std::size_t i = 0; i < fl.size(); ++i) {
            const int k = static_cast<int>(fl.x[i][1] / 0.04f);
            if (k >= 0 && k < kLayers) {
                pSum[k] += fl.p[i];
                ++pCount[k];
            }
        }
    }
    const FluidParticles& fl = sim.fluid();
    // Nothing leaves the container.
    for (const Vec3& x : fl.x) {
        EXPECT_TRUE((x.array() >= s.container.min.array()).all());
        EXPECT_TRUE((x.array() <= s.container.max.array()).all());
    }
    // At rest: the residual speed (rms over particles and the last 0.5 s) is below 5% of the
    // free-fall speed sqrt(2 g H).
    const double vrms = std::sqrt(2.0 * keSum / kAveraged / (fl.size() * sim.particleMass()));
    EXPECT_LT(vrms, 0.05 * std::sqrt(2.0 * g * H0));
    // Small density error: mean compression below 1.5%.
    EXPECT_LT(meanErrSum / kAveraged, 0.015);
    // Neither lifting off the floor nor sinking into it: the lowest layer stays between 0.2 d
    // and d above the floor; the free surface sinks by less than 1.5 d (clamped pressure lets
    // the kernel-deficient top layers pack closer, see docs/physics.md).
    std::vector<float> ys;
    for (const Vec3& x : fl.x) ys.push_back(x[1]);
    std::sort(ys.begin(), ys.end());
    double lowest = 0.0;
    for (int i = 0; i < 100; ++i) lowest += ys[i] / 100.0;
    EXPECT_GT(lowest, 0.2 * d);
    EXPECT_LT(lowest, 1.0 * d);
    EXPECT_GT(ys.back() + 0.5f * d, H0 - 1.5f * d);
    EXPECT_LT(ys.back() + 0.5f * d, H0 + 0.5f * d);
    // Pressure grows with depth as rho0 g h: layer means decrease upwards, and the slope over
    // the interior layers is rho0 g within 40%. Measured: 1.34 rho0 g. The column is not fully
    // at rest after 1.5 s: a bulk oscillation that the thesis's small viscosity and the
    // artificial viscosity damp only slowly biases the pressure up (docs/physics.md, open).
    for (int k = 1; k < kLayers; ++k) EXPECT_LT(pSum[k] / pCount[k], pSum[k - 1] / pCount[k - 1]);
    const double slope = (pSum[1] / pCount[1] - pSum[8] / pCount[8]) / (7 * 0.04);
    EXPECT_NEAR(slope / (rho0 * g), 1.0, 0.40);
}

TEST(Physics, ZeroGravityCubeBecomesRound) {
    Scene s;
    s.particleSpacing = 0.01f;
    s.gravity = Vec3::Zero();
    s.container = {Vec3::Constant(-0.15f), Vec3::Constant(0.15f)};
    FluidBlock b;
    b.shape.box = {Vec3::Constant(-0.05f), Vec3::Constant(0.05f)};
    s.fluidBlocks.push_back(b);
    s.fluid.speedOfSound = 10.0f;
    s.fluid.surfaceTensionModel = SurfaceTensionModel::Akinci2013;
    s.fluid.surfaceTension = 2.0f;
    Simulation sim(s);
    const double rEq = std::cbrt(3.0 * sim.fluid().size() / (4.0 * M_PI)) * s.particleSpacing;
    // Roundness: the fraction of particles outside the sphere of equal volume (a cube has
    // its corners there), and the farthest particle relative to that sphere's radius.
    auto measure = [&](double& outside, double& farthest) {
        const FluidParticles& f = sim.fluid();
        Vec3 c = Vec3::Zero();
        for (const Vec3& x : f.x) c += x;
        c /= static_cast<float>(f.size());
        int out = 0;
        farthest = 0.0;
        for (const Vec3& x : f.x) {
            const double r = (x - c).norm();
            out += r > rEq;
            farthest = std::max(farthest, (r + 0.5 * s.particleSpacing) / rEq);
        }
        outside = static_cast<double>(out) / f.size();
    };
    double outside0, far0, outside1, far1;
    measure(outside0, far0);
    EXPECT_GT(outside0, 0.15); // the cube's corners
    EXPECT_GT(far0, 1.3);      // sqrt(3) / 2 / (3 / (4 pi))^(1/3) = 1.396 minus the half spacing
    for (int f = 0; f < 60; ++f) sim.advanceFrame();
    measure(outside1, far1);
    EXPECT_LT(outside1, 0.01);
    EXPECT_LT(far1, 1.1);
    // It stays a blob: no particle flies off.
    EXPECT_LT(far1, 1.0 + 2.0 * s.particleSpacing / rEq);
}

TEST(Physics, DamBreakFrontFollowsKoshizukaOka1996) {
    std::ifstream in(std::string(SPH_TEST_DATA) + "/validation/koshizuka_oka_1996_front.csv");
    ASSERT_TRUE(in) << "missing validation data";
    std::vector<double> T, Z;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line[0] == 'T') continue;
        std::istringstream row(line);
        double t, z;
        char comma;
        row >> t >> comma >> z;
        T.push_back(t);
        Z.push_back(z);
    }
    ASSERT_EQ(T.size(), 9u);

    const float a = 0.146f;
    Scene s;
    s.particleSpacing = a / 10.0f;
    s.container = {Vec3(0, 0, 0), Vec3(4 * a, 3 * a, a)};
    FluidBlock b;
    b.shape.box = {Vec3(0, 0, 0), Vec3(a, 2 * a, a)};
    s.fluidBlocks.push_back(b);
    s.fluid.speedOfSound = 30.0f;
    s.time.fps = 400.0;
    Simulation sim(s);
    const double scale = std::sqrt(2.0 * 9.81 / a);
    auto front = [&] {
        float xmax = 0.0f;
        for (const Vec3& x : sim.fluid().x) xmax = std::max(xmax, x[0]);
        return (xmax + 0.5 * s.particleSpacing) / a;
    };
    double prevT = 0.0, prevZ = front();
    EXPECT_NEAR(prevZ, 1.0, 1e-6);
    for (std::size_t k = 1; k < T.size() - 1; ++k) { // the last point is past the far wall's reach
        double t = sim.time() * scale, z = front();
        while (t < T[k]) {
            prevT = t, prevZ = z;
            sim.advanceFrame();
            t = sim.time() * scale, z = front();
        }
        const double atT = prevZ + (z - prevZ) * (T[k] - prevT) / (t - prevT);
        // SPH and MPS fronts run ahead of this experiment (its gate takes time to lift);
        // measured here: 0 to 17% ahead. Allowed: 5% behind to 20% ahead.
        EXPECT_GT(atT, Z[k] * 0.95) << "T = " << T[k];
        EXPECT_LT(atT, Z[k] * 1.20) << "T = " << T[k];
    }
}
