/// bench_solver: fluid particle-steps per second of the WCSPH solver on a dam break (the
/// SPlisHSPlasH reference geometry: a cube of water of edge `--cube` metres in a
/// 4 x 3 x 1.5 box scaled to it), with and without surface tension.
///   bench_solver [--spacing D] [--cube L] [--steps N] [--simulate SECONDS] [--surface-tension G]
///                [--solver wcsph|dfsph] [--kernel mueller2003|cubicSpline|wendlandC2]
///                [--max-density-error PERCENT] [--placement corner|peer] [--trace N]
///                [--density-correction velocity|position] [--viscosity PA_S]
/// `--trace N` prints every N-th sub-step's time, length and fastest particle to stderr.
/// `--placement peer` stands the cube where SPlisHSPlasH's DamBreakModel has it (BenchScene.h);
/// the default is the corner of the figures in docs/performance.md before 2026-12-24.
/// DFSPH runs with time.maxTimeStep 0.005 s (SPlisHSPlasH's DamBreakModel's largest step).
/// Prints one JSON line per run. See docs/performance.md.
#include "BenchScene.h"

#include "solver/Simulation.h"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    double spacing = 0.025, cube = 1.0, simulate = 0.0, gamma = 0.0, maxDensityError = 0.0,
           viscosity = -1.0;
    int steps = 50, threads = 0, trace = 0;
    std::string solver = "wcsph", kernel = "mueller2003", placement = "corner",
                correction = "velocity";
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        const double v = std::atof(argv[i + 1]);
        if (a == "--solver") { solver = argv[i + 1]; continue; }
        if (a == "--kernel") { kernel = argv[i + 1]; continue; }
        if (a == "--placement") { placement = argv[i + 1]; continue; }
        if (a == "--density-correction") {
            correction = argv[i + 1];
            continue;
        }
        if (a == "--spacing") spacing = v;
        else if (a == "--cube") cube = v;
        else if (a == "--steps") steps = static_cast<int>(v);
        else if (a == "--simulate") simulate = v;
        else if (a == "--surface-tension") gamma = v;
        else if (a == "--threads") threads = static_cast<int>(v);
        else if (a == "--trace") trace = static_cast<int>(v);
        else if (a == "--max-density-error") maxDensityError = v;
        else if (a == "--viscosity")
            viscosity = v;
        else { std::fprintf(stderr, "bench_solver: unknown option %s\n", argv[i]); return 2; }
    }
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              threads > 0 ? threads : tbb::info::default_concurrency());
    if (placement != "corner" && placement != "peer") { std::fprintf(stderr, "bench_solver: unknown placement %s\n", placement.c_str()); return 2; }
    sph::Scene s = sph::bench::damBreak(spacing, static_cast<float>(cube),
                                        placement == "peer" ? sph::bench::Placement::Peer
                                                            : sph::bench::Placement::Corner);
    if (solver == "dfsph") {
        s.pressure.solver = sph::PressureSolverKind::Dfsph;
        s.time.maxTimeStep = 0.005f; // SPlisHSPlasH's cflMaxTimeStepSize in its DamBreakModel
        if (maxDensityError > 0) s.pressure.maxDensityError = static_cast<float>(maxDensityError);
        if (correction == "position")
            s.pressure.densityCorrection = sph::DensityCorrection::Position;
        else if (correction != "velocity") {
            std::fprintf(stderr, "bench_solver: unknown density correction %s\n",
                         correction.c_str());
            return 2;
        }
    }
    else if (solver != "wcsph") { std::fprintf(stderr, "bench_solver: unknown solver %s\n", solver.c_str()); return 2; }
    if (!sph::kernelNamed(kernel, s.kernelType)) { std::fprintf(stderr, "bench_solver: unknown kernel %s\n", kernel.c_str()); return 2; }
    if (viscosity >= 0)
        s.fluid.viscosity = static_cast<float>(viscosity);
    if (gamma > 0) {
        s.fluid.surfaceTensionModel = sph::SurfaceTensionModel::Akinci2013;
        s.fluid.surfaceTension = static_cast<float>(gamma);
    }

    const auto t0 = std::chrono::steady_clock::now();
    sph::Simulation sim(s);
    const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto t1 = std::chrono::steady_clock::now();
    long taken = 0;
    double simulated = 0.0;
    while (simulate > 0 ? simulated < simulate : taken < steps) {
        const double dt = sim.step(1e9);
        simulated += dt;
        ++taken;
        if (trace > 0 && taken % trace == 0) {
            const std::vector<sph::Vec3>& v = sim.fluid().v;
            std::size_t fastest = 0;
            for (std::size_t i = 1; i < v.size(); ++i)
                if (v[i].squaredNorm() > v[fastest].squaredNorm()) fastest = i;
            const sph::Vec3 x = sim.fluid().x[fastest];
            std::fprintf(stderr, "t %.4f dt %.5f fastest %.3f m/s at (%.3f, %.3f, %.3f), v (%.2f, %.2f, %.2f)\n",
                         simulated, dt, v[fastest].norm(), x.x(), x.y(), x.z(), v[fastest].x(),
                         v[fastest].y(), v[fastest].z());
        }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    const sph::SolverCounters c = sim.pressureCounters();
    std::printf(
        "{\"solver\":\"%s\",\"placement\":\"%s\",\"kernel\":\"%s\",\"densityCorrection\":\"%s\","
        "\"pressureIterations\":%.3g,\"divergenceIterations\":%.3g,",
        solver.c_str(), placement.c_str(), kernel.c_str(), correction.c_str(),
        c.meanPressureIterations(), c.meanDivergenceIterations());
    std::printf("\"fluidParticles\":%zu,\"boundaryParticles\":%zu,\"spacing\":%g,"
                "\"surfaceTension\":%g,\"threads\":%d,\"steps\":%ld,\"simulatedSeconds\":%.6g,"
                "\"wallSeconds\":%.4g,\"setupSeconds\":%.3g,\"particleStepsPerSecond\":%.4g,"
                "\"wallPerSimulatedSecond\":%.4g,\"meanTimeStep\":%.4g}\n",
                sim.fluid().size(), sim.boundary().size(), spacing, gamma,
                tbb::info::default_concurrency(), taken, simulated, wall, setup,
                taken * double(sim.fluid().size()) / wall, wall / simulated, simulated / taken);
    return 0;
}
