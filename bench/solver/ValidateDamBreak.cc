/// validate_dam_break: the dam-break surge front against Koshizuka and Oka 1996 at a given
/// resolution; prints a Markdown table for docs/validation.md. The scene and the measurement
/// are solver/validation/DamBreak.h (the test TestPhysics.DamBreakFrontFollowsKoshizukaOka1996
/// uses the same).
///   validate_dam_break [PARTICLES_PER_COLUMN_WIDTH=20] [SPEED_OF_SOUND=30] [zero]
/// `zero` starts from the uncompressed lattice (fluid.initialPressure = zero).
#include "solver/validation/DamBreak.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>

int main(int argc, char** argv) {
    using namespace sph;
    try {
        const int per = argc > 1 ? std::atoi(argv[1]) : 20;
        const float cs = argc > 2 ? static_cast<float>(std::atof(argv[2])) : 30.0f;
        if (per < 2 || !(cs > 0.0f)) {
            std::fprintf(stderr, "usage: validate_dam_break [PARTICLES_PER_WIDTH>=2] "
                                 "[SPEED_OF_SOUND>0] [zero|hydrostatic] [noslip]\n");
            return 2;
        }
        Scene s = validation::damBreakScene(per, cs);
        if (argc > 3 && std::strcmp(argv[3], "zero") == 0)
            s.fluid.initialPressure = InitialPressure::Zero;
        // noslip: the walls drag with the fluid's own viscosity (fluid.boundaryViscosity).
        if (argc > 4 && std::strcmp(argv[4], "noslip") == 0)
            s.fluid.boundaryViscosity = s.fluid.viscosity;
        const validation::FrontSeries ko =
            validation::readFrontCsv(SPH_VALIDATION_DATA "/koshizuka_oka_1996_front.csv");
        // The first point is the start (Z = 1), the last lies past the far wall's reach.
        const std::vector<double> T(ko.T.begin() + 1, ko.T.end() - 1);
        const auto start = std::chrono::steady_clock::now();
        Simulation sim(s);
        std::printf("%zu fluid particles (d = a/%d), c_s = %g m/s, viscosity %g Pa s, artificial "
                    "viscosity %g, wall viscosity %g, initial pressure %s\n\n| T | Z experiment | Z sphvdb | "
                    "difference |\n|---|---|---|---|\n",
                    sim.fluid().size(), per, cs, s.fluid.viscosity, s.fluid.artificialViscosity,
                    s.fluid.boundaryViscosity,
                    s.fluid.initialPressure == InitialPressure::Zero ? "zero" : "hydrostatic");
        const std::vector<double> z = validation::measureDamBreakFront(sim, T);
        for (std::size_t k = 0; k < T.size(); ++k)
            std::printf("| %.3f | %.3f | %.3f | %+.1f%% |\n", T[k], ko.Z[k + 1], z[k],
                        100.0 * (z[k] / ko.Z[k + 1] - 1.0));
        std::printf("\n%.1f s wall\n",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "validate_dam_break: %s\n", e.what());
        return 1;
    }
}
