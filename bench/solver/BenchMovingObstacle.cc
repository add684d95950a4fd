/// bench_moving_obstacle: what moving obstacles cost per sub-step. The same dam break (a cube
/// of water of edge `--cube` in a 4 x 3 x 1.5 box scaled to it) with a paddle (a box 0.6 L
/// long standing in the flow) that stays still or turns about the vertical at 90 degrees/s,
/// run alternately `--rounds` times for `--steps` sub-steps each from the same start, one JSON
/// line per run and the ratio of the medians at the end. See docs/performance.md.
///   bench_moving_obstacle [--spacing D] [--cube L] [--steps N] [--rounds R] [--threads T]
#include "BenchScene.h"

#include "solver/Simulation.h"

#include <tbb/global_control.h>
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

sph::Scene scene(double spacing, float L, bool moving) {
    sph::Scene s = sph::bench::damBreak(spacing, L);
    s.name = moving ? "moving" : "still";
    sph::Shape paddle;
    paddle.box = {sph::Vec3(1.7f * L, 0.05f * L, 0.7f * L), sph::Vec3(2.3f * L, 0.8f * L, 0.8f * L)};
    if (moving) {
        paddle.motion.kind = sph::Motion::Kind::Rotation;
        paddle.motion.axis = sph::Vec3(0, 1, 0);
        paddle.motion.pivot = sph::Vec3(2.0f * L, 0.4f * L, 0.75f * L);
        paddle.motion.degreesPerSecond = 90.0f;
    }
    s.obstacles.push_back(paddle);
    return s;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
    double spacing = 0.02, cube = 0.5;
    int steps = 200, rounds = 3, threads = 0;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        const double v = std::atof(argv[i + 1]);
        if (a == "--spacing") spacing = v;
        else if (a == "--cube") cube = v;
        else if (a == "--steps") steps = static_cast<int>(v);
        else if (a == "--rounds") rounds = static_cast<int>(v);
        else if (a == "--threads") threads = static_cast<int>(v);
        else { std::fprintf(stderr, "bench_moving_obstacle: unknown option %s\n", argv[i]); return 2; }
    }
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              threads > 0 ? threads : tbb::info::default_concurrency());
    std::vector<double> perStep[2];
    for (int r = 0; r < rounds; ++r)
        for (int moving = 0; moving < 2; ++moving) {
            sph::Simulation sim(scene(spacing, float(cube), moving != 0));
            const auto t0 = std::chrono::steady_clock::now();
            double simulated = 0;
            for (int k = 0; k < steps; ++k)
                simulated += sim.step(1e9);
            const double wall =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            perStep[moving].push_back(wall / steps);
            std::printf("{\"obstacle\":\"%s\",\"round\":%d,\"fluidParticles\":%zu,"
                        "\"boundaryParticles\":%zu,\"steps\":%d,\"simulatedSeconds\":%.5g,"
                        "\"wallSeconds\":%.4g,\"msPerStep\":%.4g}\n",
                        moving ? "moving" : "still", r, sim.fluid().size(), sim.boundary().size(),
                        steps, simulated, wall, 1e3 * wall / steps);
            std::fflush(stdout);
        }
    std::printf("{\"medianMsPerStepStill\":%.4g,\"medianMsPerStepMoving\":%.4g,"
                "\"movingOverStill\":%.4f}\n",
                1e3 * median(perStep[0]), 1e3 * median(perStep[1]),
                median(perStep[1]) / median(perStep[0]));
    return 0;
}
