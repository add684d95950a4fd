/// validate_wavemaker: a piston wavemaker's wave height against linear wavemaker theory,
/// Biesel's H / S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh); prints a Markdown row for
/// docs/validation.md and the per-gauge detail. The scene and the measurement are
/// solver/validation/Wavemaker.h (the test TestPhysics.PistonWavemakerFollowsBiesel uses the
/// same). Also the volume flux through sections from 0.1 h to 4 h against linear theory
/// (where along the flume the wave is made or lost).
///   validate_wavemaker [PARTICLES_PER_DEPTH=10] [KH=1.5] [SPEED_OF_SOUND=0 (10 sqrt(g h))]
///   [H_OVER_DEPTH=0.1] [SLAB_PARTICLES=4] [SERIES.csv, - for none] [DELTA] [ALPHA=0.05]
///   [wcsph|dfsph] [VISCOSITY=0.01 Pa s] [CFL=0.4] [MAX_DENSITY_ERROR=0.01 %]
///   [MAX_TIME_STEP=1/240 s] [MAX_DIVERGENCE_ERROR=0.1 %]
///   [MAX_DIVERGENCE_ITERATIONS=100, 0 turns the divergence solve off]
///   [KERNEL=mueller2003 (cubicSpline with dfsph) | cubicSpline | wendlandC2]
///   [SUPPORT_FACTOR=2 (kernel.supportFactor)] [DENSITY_CORRECTION=velocity|position]
///   [PADDLE_SAMPLING=lattice|surface (the paddle's boundary particles, Shape::Sampling)]
///   [RAMP_PERIODS=0 (the paddle's amplitude rises over that many periods; a longer flume)]
///   [NOISE.csv: per frame, the rms of the velocity across the slab (a two-dimensional flow
///    has none) in bands of the flume, 0-1 h, 1-2 h, 2-4 h and beyond, from the paddle's face]
///   [SETTLE=0 s: time.settle, the fluid relaxed with damped velocities before t = 0 (the
///    paddle still), Simulation::settle()]
/// A DELTA >= 0 selects the continuity density (fluid.densityEquation) with that diffusion;
/// ALPHA is fluid.artificialViscosity; `dfsph` is pressure.solver with the cubic spline (the
/// speed of sound then only bounds the stability check).
#include "solver/validation/Wavemaker.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>

int main(int argc, char** argv) {
    using namespace sph;
    try {
        const int per = argc > 1 ? std::atoi(argv[1]) : 10;
        const double kh = argc > 2 ? std::atof(argv[2]) : 1.5;
        const float cs = argc > 3 ? static_cast<float>(std::atof(argv[3])) : 0.0f;
        const double hOverDepth = argc > 4 ? std::atof(argv[4]) : 0.1;
        const int slab = argc > 5 ? std::atoi(argv[5]) : 4;
        const std::string series = argc > 6 ? argv[6] : "-";
        const double delta = argc > 7 ? std::atof(argv[7]) : -1.0;
        const double alpha = argc > 8 ? std::atof(argv[8]) : 0.05;
        if (per < 4 || !(kh > 0.05) || cs < 0.0f || !(hOverDepth > 0.0) || slab < 1 ||
            delta > 1.0 || !(alpha >= 0.0)) {
            std::fprintf(stderr, "usage: validate_wavemaker [PARTICLES_PER_DEPTH>=4] [KH>0.05] "
                                 "[SPEED_OF_SOUND>=0, 0 = 10 sqrt(g h)] [H_OVER_DEPTH>0] "
                                 "[SLAB_PARTICLES>=1] [SERIES.csv|-] [DELTA in [0, 1]] "
                                 "[ALPHA>=0] [wcsph|dfsph] [VISCOSITY] [CFL] "
                                 "[MAX_DENSITY_ERROR] [MAX_TIME_STEP] [MAX_DIVERGENCE_ERROR] "
                                 "[MAX_DIVERGENCE_ITERATIONS] [KERNEL] [SUPPORT_FACTOR]\n");
            return 2;
        }
        const auto start = std::chrono::steady_clock::now();
        validation::WavemakerSetup setup;
        const double ramp = argc > 20 ? std::atof(argv[20]) : 0.0;
        if (!(ramp >= 0.0))
            throw std::invalid_argument("RAMP_PERIODS must be at least 0");
        Scene scene = validation::wavemakerScene(per, kh, cs, hOverDepth, slab, &setup, ramp);
        if (delta >= 0.0) {
            scene.fluid.densityEquation = DensityEquation::Continuity;
            scene.fluid.densityDiffusion = static_cast<float>(delta);
        }
        scene.fluid.artificialViscosity = static_cast<float>(alpha);
        if (argc > 10) scene.fluid.viscosity = static_cast<float>(std::atof(argv[10]));
        if (argc > 11) scene.pressure.cflNumber = static_cast<float>(std::atof(argv[11]));
        if (argc > 12) scene.pressure.maxDensityError = static_cast<float>(std::atof(argv[12]));
        if (argc > 13) scene.time.maxTimeStep = static_cast<float>(std::atof(argv[13]));
        if (argc > 14) scene.pressure.maxDivergenceError = static_cast<float>(std::atof(argv[14]));
        if (argc > 15) scene.pressure.maxDivergenceIterations = std::atoi(argv[15]);
        if (argc > 9 && std::string(argv[9]) == "dfsph") {
            scene.pressure.solver = PressureSolverKind::Dfsph;
            scene.kernelType = KernelType::CubicSpline;
        }
        if (argc > 16) {
            if (!kernelNamed(argv[16], scene.kernelType))
                throw std::invalid_argument(std::string("KERNEL is none of mueller2003, "
                                                        "cubicSpline, wendlandC2: ") + argv[16]);
        }
        if (argc > 17) {
            scene.kernelRadiusFactor = static_cast<float>(std::atof(argv[17]));
            if (!(scene.kernelRadiusFactor >= 1.5f && scene.kernelRadiusFactor <= 4.0f))
                throw std::invalid_argument("SUPPORT_FACTOR is not in [1.5, 4]");
        }
        if (argc > 18) {
            const std::string form = argv[18];
            if (form == "position") scene.pressure.densityCorrection = DensityCorrection::Position;
            else if (form != "velocity")
                throw std::invalid_argument("DENSITY_CORRECTION is neither velocity nor position: " + form);
        }
        if (argc > 19) {
            const std::string sampling = argv[19];
            if (sampling == "surface") scene.obstacles.at(0).sampling = Shape::Sampling::Surface;
            else if (sampling != "lattice")
                throw std::invalid_argument("PADDLE_SAMPLING is neither lattice nor surface: " + sampling);
        }
        std::printf("kernel %s, support %g d, density correction %s\n", kernelName(scene.kernelType),
                    scene.kernelRadiusFactor,
                    scene.pressure.densityCorrection == DensityCorrection::Position ? "position"
                                                                                    : "velocity");
        std::printf("density: %s, artificial viscosity %g, viscosity %g Pa s, solver %s (CFL %g, "
                    "max density error %g%%, max divergence error %g%% in at most %d iterations, max time step %g s)\n\n",
                    delta >= 0.0 ? ("continuity, delta " + std::to_string(delta)).c_str()
                                 : "summation",
                    alpha, scene.fluid.viscosity,
                    scene.pressure.solver == PressureSolverKind::Dfsph ? "dfsph" : "wcsph",
                    scene.pressure.cflNumber, scene.pressure.maxDensityError,
                    scene.pressure.maxDivergenceError, scene.pressure.maxDivergenceIterations,
                    scene.time.maxTimeStep);
        if (argc > 22) {
            scene.time.settle = std::atof(argv[22]);
            if (!(scene.time.settle >= 0.0))
                throw std::invalid_argument("SETTLE must be at least 0 s");
        }
        Simulation sim(scene);
        if (scene.time.settle > 0.0) {
            const Simulation::SettleStats settled = sim.settle();
            std::printf("settled %g s (%zu sub-steps), fastest particle %.4g m/s when let go\n\n",
                        scene.time.settle, std::size_t(settled.substeps), double(settled.maxSpeed));
        }
        std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(nullptr, std::fclose);
        if (argc > 21) {
            file.reset(std::fopen(argv[21], "w"));
            if (!file)
                throw std::runtime_error(std::string(argv[21]) + ": cannot write");
            std::fprintf(file.get(), "t,vz_0_1h,vz_1_2h,vz_2_4h,vz_beyond\n");
        }
        std::FILE* noise = file.get();
        auto onFrame = [&](const Simulation& now) {
            if (!noise)
                return;
            double sum[4] = {}, count[4] = {};
            const FluidParticles& f = now.fluid();
            for (std::size_t i = 0; i < f.size(); ++i) {
                const double x = (double(f.x[i].x()) - setup.paddleFace) / setup.depth;
                const int band = x < 1.0 ? 0 : x < 2.0 ? 1 : x < 4.0 ? 2 : 3;
                sum[band] += double(f.v[i].z()) * double(f.v[i].z());
                count[band] += 1.0;
            }
            std::fprintf(noise, "%.4f", now.time());
            for (int b = 0; b < 4; ++b)
                std::fprintf(noise, ",%.6e", count[b] > 0.0 ? std::sqrt(sum[b] / count[b]) : 0.0);
            std::fprintf(noise, "\n");
        };
        const validation::WavemakerResult r =
            validation::measureWavemaker(sim, setup, 0.0, onFrame);
        file.reset();
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const validation::WaveGauge& G = r.gauges[validation::kWavemakerMainGauge];
        std::printf("| h/d | particles | c_s | period | stroke | kh | H measured (%g h) | H Biesel | "
                    "difference | window | waves | period measured | wall |\n"
                    "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
                    validation::kWavemakerGauges[validation::kWavemakerMainGauge]);
        std::printf("| %d | %zu | %.2f m/s | %.4f s | %.2f mm | %.3f | %.2f mm | %.2f mm | %+.1f%% | "
                    "%.2f-%.2f s | %zu | %.4f s (%+.2f%%) | %.0f s |\n",
                    per, sim.fluid().size(), scene.fluid.speedOfSound, r.period,
                    1e3 * setup.stroke, setup.kh, 1e3 * G.height, 1e3 * r.bieselHeight,
                    100.0 * (G.height / r.bieselHeight - 1.0), G.windowStart, G.windowEnd,
                    G.heights.size(), G.period, 100.0 * (G.period / r.period - 1.0), wall);
        // Fluid behind the paddle's face at the end (leaked past its edges): there should be none.
        const double face = setup.paddleFace + 0.5 * setup.stroke * std::sin(setup.omega * sim.time());
        std::size_t behind = 0;
        for (const Vec3& x : sim.fluid().x)
            if (double(x.x()) < face)
                ++behind;
        std::printf("\nfluid particles behind the paddle's face at the end: %zu\n", behind);
        std::printf("\nflume: paddle face x = %.3f m, far wall %.3f m beyond it; c_g = %.4f m/s; "
                    "%zu boundary particles; simulated %.3f s; H/S Biesel = %.4f; window "
                    "a = %.3f m, F(ka) = %.4f\n",
                    setup.paddleFace, setup.length, r.groupVelocity, sim.boundary().x.size(),
                    sim.time(), r.bieselRatio, r.windowHalfWidth, r.windowFactor);
        std::printf("| gauge | window | waves | H mean | H min..max | H / Biesel | H of the "
                    "first harmonic | / Biesel | period |\n|---|---|---|---|---|---|---|---|---|\n");
        for (const validation::WaveGauge& g : r.gauges) {
            double lo = 0.0, hi = 0.0;
            if (!g.heights.empty()) {
                lo = *std::min_element(g.heights.begin(), g.heights.end());
                hi = *std::max_element(g.heights.begin(), g.heights.end());
            }
            std::printf("| %.1f h | %.2f-%.2f s | %zu | %.2f mm | %.2f..%.2f mm | %.3f | %.2f mm | "
                        "%.3f | %.4f s |\n",
                        g.distance / setup.depth, g.windowStart, g.windowEnd, g.heights.size(),
                        1e3 * g.height, 1e3 * lo, 1e3 * hi, g.height / r.bieselHeight,
                        1e3 * g.fitHeight, g.fitHeight / r.bieselHeight, g.period);
        }
        std::printf("\nvolume flux Q = int u dz through sections of the flume (first harmonic over "
                    "the paddle's U h = %.3e m^2/s), against linear theory with the evanescent "
                    "modes; and the progressive mode's part, int u cosh(k (z + h)) dz, over theory's (the same at every distance):\n| distance | Q measured | Q theory | measured / theory | progressive mode / theory |\n|---|---|---|---|---|\n",
                    0.5 * setup.stroke * setup.omega * setup.depth);
        for (const validation::FluxSection& F : r.flux)
            std::printf("| %.2f h | %.3f | %.3f | %.3f | %.3f |\n", F.distance / setup.depth,
                        F.amplitude, F.theory, F.amplitude / F.theory, F.progressive);
        std::printf("\nk theory %.3f 1/m, from the phase lag between the gauges %.3f 1/m "
                    "(%+.1f%%); decay of the first harmonic along the flume %.3f 1/m, its height "
                    "extrapolated to the paddle %.2f mm (%+.1f%% of Biesel)\n",
                    r.k, r.measuredK, 100.0 * (r.measuredK / r.k - 1.0), r.decayRate,
                    1e3 * r.extrapolatedHeight, 100.0 * (r.extrapolatedHeight / r.bieselHeight - 1.0));
        if (series != "-") {
            std::FILE* out = std::fopen(series.c_str(), "w");
            if (!out)
                throw std::runtime_error(series + ": cannot write");
            std::fprintf(out, "t");
            for (const validation::WaveGauge& g : r.gauges)
                std::fprintf(out, ",eta_%gh", g.distance / setup.depth);
            std::fprintf(out, "\n");
            for (std::size_t k = 0; k < r.t.size(); ++k) {
                std::fprintf(out, "%.4f", r.t[k]);
                for (const validation::WaveGauge& g : r.gauges)
                    std::fprintf(out, ",%.6e", g.eta[k]);
                std::fprintf(out, "\n");
            }
            std::fclose(out);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "validate_wavemaker: %s\n", e.what());
        return 1;
    }
}
