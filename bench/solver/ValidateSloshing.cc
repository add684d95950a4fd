/// validate_sloshing: the first sloshing mode of a rectangular tank against linear water-wave
/// theory, omega_1^2 = g k tanh(k H), k = pi / L; prints a Markdown row for docs/validation.md.
/// The scene and the measurement are solver/validation/Sloshing.h (the test
/// TestPhysics.SloshingTankFollowsLinearTheory uses the same).
///   validate_sloshing [PARTICLES_PER_DEPTH=20] [SPEED_OF_SOUND=20] [PUSH=2] [SECONDS=3.5]
///   [SLAB_PARTICLES=4] [SERIES.csv, - for none] [KEY=VALUE ...]
/// Each KEY=VALUE sets a scene key as `sph_sim --set` does (e.g. pressure.solver=dfsph
/// kernel.type=cubicSpline): the scene goes through the scene format and back.
#include "solver/SceneReader.h"
#include "solver/validation/Sloshing.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    using namespace sph;
    try {
        const int per = argc > 1 ? std::atoi(argv[1]) : 20;
        const float cs = argc > 2 ? static_cast<float>(std::atof(argv[2])) : 20.0f;
        const float push = argc > 3 ? static_cast<float>(std::atof(argv[3])) : 2.0f;
        const double seconds = argc > 4 ? std::atof(argv[4]) : 3.5;
        const int slab = argc > 5 ? std::atoi(argv[5]) : 4;
        if (per < 2 || !(cs > 0.0f) || !(push > 0.0f) || !(seconds > 0.5) || slab < 1) {
            std::fprintf(stderr, "usage: validate_sloshing [PARTICLES_PER_DEPTH>=2] "
                                 "[SPEED_OF_SOUND>0] [PUSH>0 m/s^2] [SECONDS>0.5] "
                                 "[SLAB_PARTICLES>=1] [SERIES.csv]\n");
            return 2;
        }
        const auto start = std::chrono::steady_clock::now();
        Scene scene = validation::sloshingScene(per, cs, push, 0.1f, slab);
        const std::vector<std::string> sets(argv + std::min(argc, 7), argv + argc);
        if (!sets.empty())
            scene = readSceneText(sceneToJsonText(scene), "sloshing.json", sets);
        Simulation sim(scene);
        const validation::SloshingResult r = validation::measureSloshing(sim, seconds);
        if (r.halfCycles < 2) {
            std::fprintf(stderr, "validate_sloshing: fewer than two half periods in %g s\n",
                         seconds);
            return 1;
        }
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf(
            "| H/d | slab | particles | c_s | push | half periods | period | theory | difference | "
            "amplitude first -> last half period | wall "
            "|\n|---|---|---|---|---|---|---|---|---|---|\n");
        std::printf("| %d | %d d | %zu | %g m/s | %g m/s^2 | %d | %.4f s | %.4f s | %+.2f%% | %.2f "
                    "-> %.2f mm | "
                    "%.1f s |\n",
                    per, slab, sim.fluid().size(), cs, push, r.halfCycles, r.period, r.theoryPeriod,
                    100.0 * (r.period / r.theoryPeriod - 1.0), 1e3 * r.firstAmplitude,
                    1e3 * r.lastAmplitude, wall);
        if (argc > 6 && std::string(argv[6]) != "-") {
            std::FILE* out = std::fopen(argv[6], "w");
            if (!out)
                throw std::runtime_error(std::string(argv[6]) + ": cannot write");
            std::fprintf(out, "t,x\n");
            for (std::size_t k = 0; k < r.t.size(); ++k)
                std::fprintf(out, "%.5f,%.6e\n", r.t[k], r.x[k]);
            std::fclose(out);
        }
        std::printf("\ncrossings (s):");
        for (double t : r.crossings)
            std::printf(" %.4f", t);
        std::printf("\n");
    } catch (const std::exception& e) {
        std::fprintf(stderr, "validate_sloshing: %s\n", e.what());
        return 1;
    }
}
