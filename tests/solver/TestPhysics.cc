/// Physics of the whole solver against analytic results and experiments: the spiky gradient
/// of a linear field on the lattice, a hydrostatic start, a resting column (hydrostatic
/// pressure, density at the floor), a zero-gravity cube rounding under surface tension, and the
/// dam break surge front against Koshizuka and Oka 1996 and Martin and Moyce 1952, and the first
/// sloshing mode of a tank against linear water-wave theory, and a pool resting in a mesh glass. Resolutions are coarse so the suite
/// stays fast; docs/validation.md has the same checks (bench/solver/validate_*, which share the
/// scenes and measurements of solver/validation/) at finer resolution.
#include "solver/SceneReader.h"
#include "solver/Simulation.h"
#include "solver/validation/DamBreak.h"
#include "solver/validation/RestingColumn.h"
#include "solver/validation/Sloshing.h"
#include "solver/validation/Wavemaker.h"

#include "Vessels.h"

#include <geometry/MeshSolid.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace sph;

TEST(Physics, SpikyGradientOfALinearFieldOnTheLattice) {
    // M = sum_j V_j grad W_spiky(x_i - x_j) (x) (x_j - x_i) with V = m / rho0 and the lattice
    // mass m (Simulation::latticeMass): the SPH gradient of a linear field p = G.x is M G. On
    // the cubic lattice M = c I, and c is not 1 for the thesis's kernels at h = 2d: a fluid at
    // rest needs the pressure slope rho0 g / c (docs/physics.md, "Pressure slope").
    const float d = 0.02f;
    const Kernels k(2.0f * d);
    const float m = Simulation::latticeMass(1000.0f, d, k);
    EXPECT_NEAR(m / (1000.0f * d * d * d), 0.99032, 1e-4);
    double M[3][3] = {};
    for (int z = -2; z <= 2; ++z)
        for (int y = -2; y <= 2; ++y)
            for (int x = -2; x <= 2; ++x) {
                const Vec3 xj = d * Vec3(x, y, z); // x_j - x_i
                const float f = k.spikyGradFactor(xj.norm());
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b) M[a][b] += m / 1000.0 * (-xj[a] * f) * xj[b];
            }
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            EXPECT_NEAR(M[a][b], a == b ? 0.94703 : 0.0, 1e-4) << a << b;
}

TEST(Physics, HydrostaticStartIsInEquilibrium) {
    // With fluid.initialPressure = hydrostatic the column starts compressed to the Tait
    // density of its depth: inside it the pressure force balances gravity to 5% (measured:
    // -0.015 g, the lattice's kernel sums over-compress by 5% and its gradient factor 0.947
    // under-resolves by 5%), where the uncompressed lattice starts in free fall (-1 g).
    for (InitialPressure start : {InitialPressure::Hydrostatic, InitialPressure::Zero}) {
        Scene s = validation::restingColumnScene();
        s.fluid.initialPressure = start;
        Simulation sim(s);
        const double dt = 1e-6;
        sim.step(dt);
        double a = 0.0;
        int n = 0;
        for (std::size_t i = 0; i < sim.fluid().size(); ++i) {
            const Vec3& x = sim.fluid().x[i];
            if (x.x() < 0.06f || x.x() > 0.14f || x.z() < 0.06f || x.z() > 0.14f ||
                x.y() < 0.06f || x.y() > 0.32f)
                continue;
            a += sim.fluid().v[i].y() / dt / 9.81;
            ++n;
        }
        ASSERT_GT(n, 100);
        if (start == InitialPressure::Hydrostatic)
            EXPECT_NEAR(a / n, 0.0, 0.05);
        else
            EXPECT_NEAR(a / n, -1.0, 1e-3);
    }
}

TEST(Physics, RestingColumnStaysAtRestWithHydrostaticPressure) {
    // 0.2 x 0.4 x 0.2 m, 2,000 particles, 1 s from the hydrostatic start; averages over the
    // last 0.5 s. Measured (validate_resting_column 60): rms speed 1.7% of sqrt(2 g H), slope
    // 1.095 rho0 g, M_yy 0.922, slope * M_yy 1.010, lowest 100 particles at 0.49 d.
    const Scene s = validation::restingColumnScene();
    Simulation sim(s);
    ASSERT_EQ(sim.fluid().size(), 10u * 20u * 10u);
    const validation::RestingColumnResult r = validation::measureRestingColumn(sim, 60, 30);
    const float rhoG = s.fluid.restDensity * 9.81f;
    for (const Vec3& x : sim.fluid().x) {
        EXPECT_TRUE((x.array() >= s.container.min.array()).all());
        EXPECT_TRUE((x.array() <= s.container.max.array()).all());
    }
    // At rest: the residual motion (a bulk acoustic mode the artificial viscosity keeps
    // small, docs/physics.md) below 2.5% of the free-fall speed (3.4% before the hydrostatic
    // start and the wall pressure of docs/physics.md, "Boundaries").
    EXPECT_LT(r.rmsSpeed, 0.025 * r.freeFallSpeed);
    EXPECT_LT(r.meanCompression, 0.01); // hydrostatic: 0.49% on average
    // The density is right at the floor: the lowest layer stays at d/2 (it sank to 0.24 d
    // with Akinci's one-sided wall pressure) and its pressure lies on the line through the
    // interior layers (it was twice that).
    EXPECT_NEAR(r.lowest, 0.5, 0.05);
    const double p0 = r.layerPressure[1] + r.slope * rhoG * (r.layerHeight[1] - r.layerHeight[0]);
    EXPECT_NEAR(r.layerPressure[0] / p0, 1.0, 0.1);
    // The free surface sinks by less than one spacing (clamped pressure lets the
    // kernel-deficient top layer settle into the one below).
    EXPECT_GT(r.top, 20.0 - 1.0);
    EXPECT_LT(r.top, 20.0 + 0.5);
    // Pressure grows with depth, layer by layer, with the slope the discrete gradient needs:
    // rho0 g / M_yy, M_yy measured at the particles' positions (0.947 on the lattice).
    for (int k = 1; k < 19; ++k) EXPECT_LT(r.layerPressure[k], r.layerPressure[k - 1]) << k;
    EXPECT_GT(r.gradientFactor, 0.88);
    EXPECT_LT(r.gradientFactor, 0.96);
    EXPECT_NEAR(r.slope * r.gradientFactor, 1.0, 0.05);
    EXPECT_GT(r.slope, 1.0);
    EXPECT_LT(r.slope, 1.15);
}

TEST(Physics, EveryKernelHoldsTheRestingColumn) {
    // The resting column with the cubic spline and Wendland C2 (kernel.type) in WCSPH, 1 s:
    // it stays in the box at the floor, compressed by its hydrostatic 0.5%, the pressure
    // slope balancing gravity through the kernel's own gradient factor to 10%, falling layer by
    // layer above the two the floor's wall particles reach. Measured
    // (validate_resting_column 60 0.05 hydrostatic <kernel>): rms speed 3.3% and 5.6% of
    // sqrt(2 g H), slope * M_yy 0.947 and 0.976, lowest layer 0.51 d; docs/physics.md
    // ("Kernels"). The residual motion is 2 to 4 times the seed pair's, and it makes these
    // figures depend on the rounding: summed in another order (the cell sort by id, the slab
    // axis) slope * M_yy was 0.91 to 0.97 (cubic) and 0.96 to 1.01 (Wendland) over 1 and 2 s,
    // and with Wendland the second layer's pressure exceeded the first's in 3 of 4 orders.
    for (KernelType type : {KernelType::CubicSpline, KernelType::WendlandC2}) {
        Scene s = validation::restingColumnScene();
        s.kernelType = type;
        Simulation sim(s);
        const validation::RestingColumnResult r = validation::measureRestingColumn(sim, 60, 30);
        const int t = static_cast<int>(type);
        for (const Vec3& x : sim.fluid().x) {
            EXPECT_TRUE((x.array() >= s.container.min.array()).all()) << t;
            EXPECT_TRUE((x.array() <= s.container.max.array()).all()) << t;
        }
        EXPECT_LT(r.rmsSpeed, 0.07 * r.freeFallSpeed) << t;
        EXPECT_LT(r.meanCompression, 0.01) << t;
        EXPECT_NEAR(r.lowest, 0.5, 0.05) << t;
        EXPECT_NEAR(r.slope * r.gradientFactor, 1.0, 0.10) << t;
        EXPECT_GT(r.top, 20.0 - 1.0) << t;
        EXPECT_LT(r.top, 20.0 + 0.5) << t;
        for (int k = 2; k < 19; ++k) EXPECT_LT(r.layerPressure[k], r.layerPressure[k - 1]) << t;
    }
}

TEST(Physics, ContinuityDensityCalmsTheRestingColumn) {
    // fluid.densityEquation = continuity with the delta-SPH diffusion (0.1): the free surface
    // keeps rest density instead of the summation's kernel deficit, so the top layer no
    // longer settles into the one below, and the diffusion damps the acoustic noise. Measured
    // (validate_resting_column 60 0.05 hydrostatic mueller2003 0.1): rms speed 0.83% of
    // sqrt(2 g H) (summation: 1.7%), top 19.97 d, slope * M_yy 1.006; after 90 frames 0.53%
    // (summation 1.2%) and a top at 19.97 d (19.57 d).
    Scene s = validation::restingColumnScene();
    s.fluid.densityEquation = DensityEquation::Continuity;
    s.fluid.densityDiffusion = 0.1f;
    Simulation sim(s);
    const validation::RestingColumnResult r = validation::measureRestingColumn(sim, 60, 30);
    EXPECT_LT(r.rmsSpeed, 0.012 * r.freeFallSpeed);
    EXPECT_LT(r.meanCompression, 0.01);
    EXPECT_NEAR(r.lowest, 0.5, 0.05);
    EXPECT_NEAR(r.slope * r.gradientFactor, 1.0, 0.02);
    EXPECT_GT(r.top, 20.0 - 0.15);
    EXPECT_LT(r.top, 20.0 + 0.15);
    for (int k = 1; k < 19; ++k) EXPECT_LT(r.layerPressure[k], r.layerPressure[k - 1]) << k;
    // Without the diffusion the continuity density is noisier (measured 3.3%).
    s.fluid.densityDiffusion = 0.0f;
    Simulation plain(s);
    const validation::RestingColumnResult q = validation::measureRestingColumn(plain, 60, 30);
    EXPECT_GT(q.rmsSpeed, 2.0 * r.rmsSpeed);
}

TEST(Physics, ContinuityDensityCalmsTheThinSlab) {
    // docs/physics.md's thin slab: water 0.2 m deep between walls 4 particles apart
    // (0.4 x 0.4 x 0.02 m, d = 0.005 m, c_s = 20 m/s). With the summed density the edges
    // where the floor meets a side wall squeeze particles out at 1 to 4 m/s (measured 3.1 m/s
    // at 0.08 s); with the continuity density and its diffusion the fastest particle stays
    // below 0.1 m/s over 0.4 s (measured 0.015 to 0.094 m/s; sqrt(2 g H) = 2 m/s).
    auto fastest = [](DensityEquation density) {
        Scene s;
        s.particleSpacing = 0.005f;
        s.container = Box{Vec3(0, 0, 0), Vec3(0.4f, 0.4f, 0.02f)};
        FluidBlock b;
        b.shape.box = Box{Vec3(0, 0, 0), Vec3(0.4f, 0.2f, 0.02f)};
        s.fluidBlocks.push_back(b);
        s.fluid.speedOfSound = 20.0f;
        s.fluid.densityEquation = density;
        s.time.fps = 25.0;
        Simulation sim(s);
        float vmax = 0.0f;
        for (int f = 0; f < 2; ++f) vmax = std::max(vmax, sim.advanceFrame().maxSpeed);
        return vmax;
    };
    EXPECT_LT(fastest(DensityEquation::Continuity), 0.1f);
    EXPECT_GT(fastest(DensityEquation::Summation), 1.0f);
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

/// The dam-break front at d = a/10 up to T = 2.8, simulated once for both experiments.
const validation::FrontSeries& damBreakAtTenth() {
    static const validation::FrontSeries series = [] {
        Simulation sim(validation::damBreakScene(10));
        return validation::recordDamBreakFront(sim, 2.8);
    }();
    return series;
}

TEST(Physics, DamBreakFrontFollowsKoshizukaOka1996) {
    const validation::FrontSeries ko = validation::readFrontCsv(
        std::string(SPH_TEST_DATA) + "/validation/koshizuka_oka_1996_front.csv");
    ASSERT_EQ(ko.T.size(), 9u);
    const validation::FrontSeries& ours = damBreakAtTenth();
    EXPECT_NEAR(ours.Z.front(), 1.0, 1e-6);
    // The last point lies past the far wall's reach.
    const std::vector<double> T(ko.T.begin() + 1, ko.T.end() - 1);
    for (std::size_t k = 0; k < T.size(); ++k) {
        const double zk = validation::frontAt(ours, T[k]);
        // Measured at d = a/10: -4.9% to +10.6% (docs/validation.md); with the one-sided wall
        // pressure of Akinci 2012 it was -3% to +14.3%. Allowed: 8% behind to 13% ahead.
        EXPECT_GT(zk, ko.Z[k + 1] * 0.92) << "T = " << T[k];
        EXPECT_LT(zk, ko.Z[k + 1] * 1.13) << "T = " << T[k];
    }
}

TEST(Physics, DamBreakFrontFollowsMartinMoyce1952) {
    const validation::FrontSeries mm = validation::readFrontCsv(
        std::string(SPH_TEST_DATA) + "/validation/martin_moyce_1952_front.csv");
    ASSERT_EQ(mm.T.size(), 5u);
    const validation::FrontSeries& ours = damBreakAtTenth();
    // The last point lies past the far wall (Z > 4).
    const std::vector<double> T(mm.T.begin(), mm.T.end() - 1);
    for (std::size_t k = 0; k < T.size(); ++k) {
        const double zk = validation::frontAt(ours, T[k]);
        // Measured at d = a/10: +2.0% to +5.6% (docs/validation.md). Allowed: 4% behind to 9%
        // ahead.
        EXPECT_GT(zk, mm.Z[k] * 0.96) << "T = " << T[k];
        EXPECT_LT(zk, mm.Z[k] * 1.09) << "T = " << T[k];
    }
}

TEST(Physics, SloshingTankFollowsLinearTheory) {
    // L = 0.4 m, H = 0.2 m: omega_1 = sqrt(g k tanh(k H)), k = pi / L: T_1 = 0.7475 s.
    EXPECT_NEAR(2.0 * M_PI / validation::sloshingOmega(0.4, 0.2, 9.81), 0.7475, 5e-4);
    Simulation sim(validation::sloshingScene(10));
    const validation::SloshingResult r = validation::measureSloshing(sim, 3.5);
    ASSERT_GE(r.halfCycles, 8);
    // Measured at H/d = 10 over these 3.5 s: +0.88% (docs/validation.md; +0.3% to +0.8% at
    // H/d = 20 to 40). Allowed: 3% either way (a 3% period is a 6% error in g).
    EXPECT_NEAR(r.period / r.theoryPeriod, 1.0, 0.03);
    // A free oscillation: it decays (the artificial viscosity; measured 9.18 -> 1.00 mm over
    // 3.5 periods, a damping ratio of 0.10) but does not vanish or grow.
    EXPECT_LT(r.lastAmplitude, 0.5 * r.firstAmplitude);
    EXPECT_GT(r.lastAmplitude, 0.05 * r.firstAmplitude);
}

TEST(Physics, DfsphSloshingTankKeepsItsPeriodBesideFreeSlipWalls) {
    // The same tank with DFSPH, 8 particles across. Its walls are free-slip for the solves
    // (docs/physics.md, "Free-slip walls"): before, the sum of a wall lattice's kernel
    // gradients along the wall resisted the water sliding past it, and the period was 6.4%
    // long with the wave down to 0.22 of its height in 3.5 periods (9.34 -> 2.07 mm).
    // Measured now: +1.67%, 10.12 -> 6.78 mm (docs/validation.md, "Sloshing tank").
    Scene s = validation::sloshingScene(10, 20.0f, 2.0f, 0.1f, 8);
    s.pressure.solver = PressureSolverKind::Dfsph;
    s.kernelType = KernelType::CubicSpline;
    Simulation sim(s);
    const validation::SloshingResult r = validation::measureSloshing(sim, 3.5);
    ASSERT_GE(r.halfCycles, 8);
    EXPECT_NEAR(r.period / r.theoryPeriod, 1.0, 0.03);
    EXPECT_LT(r.lastAmplitude, r.firstAmplitude);
    EXPECT_GT(r.lastAmplitude, 0.5 * r.firstAmplitude);
}

TEST(Physics, WavemakerTheoryClosedForms) {
    // Newton's k satisfies the dispersion relation and inverts waveOmega.
    for (double kh : {0.3, 0.8, 1.5, 3.0}) {
        const double k = kh / 0.2, omega = validation::waveOmega(k, 0.2, 9.81);
        EXPECT_NEAR(validation::waveNumber(omega, 0.2, 9.81), k, 1e-9 * k);
    }
    // Biesel's piston H / S (Dean and Dalrymple eq. 6.18): 2 in deep water, k h in shallow.
    EXPECT_NEAR(validation::pistonHeightOverStroke(1.5), 1.3931, 1e-4);
    EXPECT_NEAR(validation::pistonHeightOverStroke(0.8), 0.7936, 1e-4);
    EXPECT_NEAR(validation::pistonHeightOverStroke(20.0), 2.0, 1e-6);
    EXPECT_NEAR(validation::pistonHeightOverStroke(1e-3) / 1e-3, 1.0, 1e-3);
    // c_g: half the phase speed in deep water, all of it in shallow water.
    EXPECT_NEAR(validation::groupVelocity(100.0 / 0.2, 0.2, 9.81) /
                    (validation::waveOmega(100.0 / 0.2, 0.2, 9.81) / (100.0 / 0.2)), 0.5, 1e-6);
    EXPECT_NEAR(validation::groupVelocity(0.01 / 0.2, 0.2, 9.81), std::sqrt(9.81 * 0.2), 1e-3);
    // The evanescent wavenumbers solve omega^2 = -g k_n tan(k_n h) in their brackets; the
    // first at k h = 1.5 and 0.8 is k_1 h = 2.67 and 2.96 (docs/validation.md).
    for (double kh : {0.8, 1.5}) {
        const double omega = validation::waveOmega(kh / 0.2, 0.2, 9.81);
        for (int n : {1, 2, 10, 500}) {
            const double kn = validation::evanescentWaveNumber(omega, 0.2, 9.81, n);
            EXPECT_GT(kn * 0.2, (n - 0.5) * M_PI);
            EXPECT_LT(kn * 0.2, n * M_PI);
            // tan is steep near n pi: the residual of a root found to 1e-14 grows like n^2.
            EXPECT_NEAR(9.81 * kn * std::tan(kn * 0.2) / (omega * omega), -1.0, 1e-12 * n * n);
        }
    }
    EXPECT_NEAR(validation::evanescentWaveNumber(validation::waveOmega(7.5, 0.2, 9.81), 0.2,
                                                 9.81, 1) * 0.2, 2.67, 0.005);
    EXPECT_NEAR(validation::evanescentWaveNumber(validation::waveOmega(4.0, 0.2, 9.81), 0.2,
                                                 9.81, 1) * 0.2, 2.96, 0.005);
    // The piston's flux over U h: the uniform velocity at the face (the modal series sums to
    // 1 there), and far away the progressive wave's c H / 2 = (omega / k) (H / S) (S / 2),
    // i.e. Biesel's H / S over k h; in between it falls monotonically at k h = 1.5.
    for (double kh : {0.8, 1.5}) {
        EXPECT_NEAR(validation::pistonFluxAmplitude(kh, 0.0), 1.0, 2e-4);
        EXPECT_NEAR(validation::pistonFluxAmplitude(kh, 5.0 * 0.2),
                    validation::pistonHeightOverStroke(kh) / kh, 1e-6);
    }
    double previous = 1.0;
    for (double x : {0.02, 0.05, 0.1, 0.2}) {
        const double q = validation::pistonFluxAmplitude(1.5, x);
        EXPECT_LT(q, previous) << "at x = " << x;
        previous = q;
    }
}

namespace {

/// The coarse wavemaker case (h/d = 10, k h = 1.5, c_s = 20 m/s, a 4-particle slab), with
/// @a change applied to its scene, run to the end of the 3 h gauge's window.
validation::WavemakerResult runCoarseWavemaker(void (*change)(Scene&)) {
    validation::WavemakerSetup setup;
    Scene scene = validation::wavemakerScene(10, 1.5, 20.0f, 0.1, 4, &setup);
    if (change) change(scene);
    Simulation sim(scene);
    const double T = 2.0 * M_PI / setup.omega;
    const double cg = validation::groupVelocity(setup.kh / setup.depth, setup.depth, 9.81);
    const double x3 = validation::kWavemakerGauges[validation::kWavemakerMainGauge] * setup.depth;
    const validation::WavemakerResult r =
        validation::measureWavemaker(sim, setup, (2.0 * setup.length - x3) / cg - T);
    return r;
}

} // namespace

TEST(Physics, PistonWavemakerFollowsBiesel) {
    // The coarse case of docs/validation.md: h/d = 10, k h = 1.5 (T = 0.770 s), c_s = 20 m/s,
    // a 4-particle slab, the stroke for H = 0.1 h by Biesel (14.4 mm); the flume 2.18 m long,
    // 4,360 particles. Run to the end of the 3 h gauge's window (35 s in a Release build on 2
    // shared cores).
    const validation::WavemakerResult r = runCoarseWavemaker(nullptr);
    const validation::WaveGauge& G = r.gauges[validation::kWavemakerMainGauge];
    ASSERT_GE(G.heights.size(), 2u);
    // The paddle's period, measured -0.66% at the 3 h gauge.
    EXPECT_NEAR(G.period / r.period, 1.0, 0.02);
    // The wavelength from the phase lag between the 2 h and 4 h gauges: measured -6.7%.
    EXPECT_NEAR(r.measuredK / r.k, 1.0, 0.12);
    // The wave height at 3 h from the paddle: measured 8.29 mm, 0.41 of Biesel's 20.0 mm. The
    // 10% criterion is NOT met at this resolution: the wave is damped along the flume
    // (11.6, 8.3, 5.3 mm at 2, 3, 4 h; decay 1.9 /m), the artificial viscosity's alpha h c_s
    // (docs/validation.md, "Piston wavemaker"). This checks that it stays what it is, a
    // regular wave of the right order that decays away from the paddle, not that it is right.
    EXPECT_GT(G.height / r.bieselHeight, 0.30);
    EXPECT_LT(G.height / r.bieselHeight, 0.55);
    EXPECT_GT(r.gauges[0].height, G.height);
    EXPECT_GT(G.height, r.gauges[2].height);
    // Regular waves: each full wave's height within 15% of their mean (measured 7.99..8.70 mm).
    for (double H : G.heights)
        EXPECT_NEAR(H / G.height, 1.0, 0.15);
    // The paddle makes about Biesel's wave and the flume loses it: the progressive mode's part
    // of the velocity profile 0.1 h from the face measured 0.94 of linear theory, the volume
    // flux there 0.96; at 4 h the mode is down to 0.30 (docs/validation.md, "Where the wave is
    // lost").
    ASSERT_EQ(r.flux.size(), std::size(validation::kWavemakerFluxSections));
    EXPECT_NEAR(r.flux.front().progressive, 1.0, 0.12);
    EXPECT_NEAR(r.flux.front().amplitude / r.flux.front().theory, 1.0, 0.1);
    EXPECT_LT(r.flux.back().progressive, 0.6 * r.flux.front().progressive);
}

TEST(Physics, PistonWavemakerWithTheContinuityDensity) {
    // The same flume with fluid.densityEquation = continuity (delta 0.1): the wave is damped
    // three times less along the flume (first harmonic's decay 0.61 /m, 1.92 /m with the
    // summed density) and is 0.70 of Biesel at 3 h (0.41), its extrapolation to the paddle
    // -3.9% of Biesel (validate_wavemaker 10 1.5 20 0.1 4 - 0.1; docs/validation.md). Still
    // not the 10% criterion at the gauge.
    const validation::WavemakerResult r = runCoarseWavemaker([](Scene& scene) {
        scene.fluid.densityEquation = DensityEquation::Continuity;
        scene.fluid.densityDiffusion = 0.1f;
    });
    const validation::WaveGauge& G = r.gauges[validation::kWavemakerMainGauge];
    ASSERT_GE(G.heights.size(), 2u);
    EXPECT_NEAR(G.period / r.period, 1.0, 0.02);
    EXPECT_GT(G.height / r.bieselHeight, 0.62);
    EXPECT_LT(G.height / r.bieselHeight, 0.80);
    EXPECT_LT(r.decayRate, 1.0);
    EXPECT_NEAR(r.extrapolatedHeight / r.bieselHeight, 1.0, 0.12);
    for (double H : G.heights)
        EXPECT_NEAR(H / G.height, 1.0, 0.15);
    // The progressive mode 0.1 h from the face: measured 0.98 of theory; at 4 h 0.69, so
    // less of it is lost than with the summed density (0.30).
    EXPECT_NEAR(r.flux.front().progressive, 1.0, 0.08);
    EXPECT_LT(r.flux.back().progressive, 0.85 * r.flux.front().progressive);
    EXPECT_GT(r.flux.back().progressive, 0.5 * r.flux.front().progressive);
}

namespace {

/// A pool in a glass turned on a lathe (tests/solver/Vessels.h) about the vertical axis
/// through the centre of a container side x 0.2 x side: outer radius R, height H, inner
/// radius r, floor t, its boundary sampled as @a sampling; the water a cylinder of radius r,
/// 0.1 m tall, standing on the floor; hydrostatic start, 20 fps.
struct GlassPool {
    Scene scene;
    float centre, r, t;
};

GlassPool glassPool(float d, float side, float R, float H, float r, float t, int segments,
                    Shape::Sampling sampling) {
    GlassPool g{Scene(), 0.5f * side, r, t};
    Scene& s = g.scene;
    s.particleSpacing = d;
    s.container = {Vec3::Zero(), Vec3(side, 0.2f, side)};
    s.fluid.initialPressure = InitialPressure::Hydrostatic;
    Shape glass;
    glass.kind = Shape::Kind::Mesh;
    glass.solid = std::make_shared<geometry::MeshSolid>(test::cup(g.centre, g.centre, R, H, r, t, segments));
    glass.sampling = sampling;
    s.obstacles.push_back(glass);
    FluidBlock b;
    b.shape.kind = Shape::Kind::Cylinder;
    b.shape.center = Vec3(g.centre, t + 0.05f, g.centre);
    b.shape.radius = r;
    b.shape.height = 0.1f;
    s.fluidBlocks.push_back(b);
    s.time.fps = 20;
    return g;
}

/// The particles more than half a spacing into the glass's wall or floor, or beyond.
std::size_t outsideTheGlass(const GlassPool& g, const Simulation& sim) {
    const float d = g.scene.particleSpacing;
    std::size_t outside = 0;
    for (const Vec3& x : sim.fluid().x) {
        const float radial = std::hypot(x.x() - g.centre, x.z() - g.centre);
        outside += radial > g.r + 0.5f * d || x.y() < g.t - 0.5f * d;
    }
    return outside;
}

} // namespace

// A resting pool in a mesh vessel (a glass turned on a lathe, tests/solver/Vessels.h) stays in
// it for 2 s: no particle outside the glass, none lost, no flow of its own.
TEST(Physics, WaterInAMeshGlassStaysInItAndSettles) {
    // A glass of 2.5 spacings thick walls (inner radius 8 d), water 10 d deep, 2 s.
    const GlassPool g = glassPool(0.01f, 0.22f, 0.105f, 0.16f, 0.08f, 0.02f, 48,
                                  Shape::Sampling::Lattice);
    Simulation sim(g.scene);
    const std::size_t n = sim.fluid().size();
    FrameStats last;
    for (int f = 0; f < 40; ++f) last = sim.advanceFrame();
    ASSERT_EQ(sim.fluid().size(), n);
    EXPECT_EQ(outsideTheGlass(g, sim), 0u);
    std::printf("glass: %zu particles, max speed after 2 s %.3f m/s, max density error %.4f\n",
                n, last.maxSpeed, last.maxDensityError);
    // Measured: 0.04 m/s after 2 s (0.115 m/s in a run whose inside tests differed in a few
    // near-wall decisions: the residual acoustic motion of any pool under WCSPH is chaotic,
    // docs/physics.md "Known weaknesses"). The bound says the glass adds no flow of its own,
    // not that the pool is calm.
    EXPECT_LT(last.maxSpeed, 0.3f);
}

// A thin shell: the same kind of glass with walls and floor one spacing thick, its boundary
// sampled on the surface (`boundary: "surface"`, where both faces' first layers meet in the
// middle of the wall). The resting pool stays in it for 2 s, none lost, no flow of its own.
TEST(Physics, AGlassOneSpacingThickHoldsWaterWithSurfaceSampling) {
    const float d = 0.01f;
    const GlassPool g = glassPool(d, 0.2f, 0.07f + d, 0.14f, 0.07f, d, 64, Shape::Sampling::Surface);
    Simulation sim(g.scene);
    const std::size_t n = sim.fluid().size();
    FrameStats last;
    float worst = 0.0f;
    for (int f = 0; f < 40; ++f) {
        last = sim.advanceFrame();
        worst = std::max(worst, last.maxDensityError);
    }
    ASSERT_EQ(sim.fluid().size(), n);
    EXPECT_EQ(outsideTheGlass(g, sim), 0u);
    std::printf("thin glass: %zu particles, max speed after 2 s %.3f m/s, max density error "
                "%.4f (worst frame %.4f)\n", n, last.maxSpeed, last.maxDensityError, worst);
    EXPECT_LT(last.maxSpeed, 0.3f);
    // Measured: 0.2% in the last frame, 4.2% at worst (the first frames, while the pool
    // settles on the thin floor).
    EXPECT_LT(last.maxDensityError, 0.01f);
}

// DFSPH's position correction (pressure.densityCorrection "position", docs/physics.md "DFSPH")
// in scenes/glass.json: water falling into a mesh glass throws splashes, and a pair of splash
// particles closing in on each other once made the second solve's conjugate gradients leave
// a particle at 100 m/s (the run stopped at 0.38 s). Splashes now stay off that solve.
TEST(Physics, DfsphPositionCorrectionKeepsTheGlassSplashesFinite) {
    const std::vector<std::string> sets = {"pressure.solver=dfsph", "kernel.type=cubicSpline",
                                           "pressure.densityCorrection=position"};
    const Scene s = readScene(std::string(SPH_SOURCE_DIR) + "/scenes/glass.json", sets);
    Simulation sim(s);
    for (int f = 0; f < 24; ++f) { // 0.4 s at 60 fps
        FrameStats st;
        ASSERT_NO_THROW(st = sim.advanceFrame()) << "frame " << f + 1;
        // The impact's fastest particles are at 3.8 to 4.8 m/s (the velocity form's 4.4 to
        // 4.9); free fall from the column's top is 2.3 m/s.
        EXPECT_LT(st.maxSpeed, 8.0f) << "frame " << f + 1;
    }
}
