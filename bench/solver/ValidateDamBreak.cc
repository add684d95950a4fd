/// validate_dam_break: the dam-break surge front at a given resolution against the experiments
/// of Koshizuka and Oka 1996 and Martin and Moyce 1952 and against Koshizuka and Oka's MPS
/// computation; prints Markdown tables for docs/validation.md. The scene and the measurement
/// are solver/validation/DamBreak.h (the test TestPhysics.DamBreakFrontFollowsKoshizukaOka1996
/// uses the same).
///   validate_dam_break [PARTICLES_PER_COLUMN_WIDTH=20] [SPEED_OF_SOUND=30] [zero|hydrostatic]
///                      [noslip|slip] [summation|continuity] [wcsph|dfsph] [velocity|position]
/// `zero` starts from the uncompressed lattice (fluid.initialPressure = zero); `continuity`
/// is fluid.densityEquation with its default diffusion; `dfsph` is pressure.solver (with the
/// cubic spline kernel, its recommended one; SPEED_OF_SOUND then only bounds the stability check).
#include "solver/validation/DamBreak.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <utility>

int main(int argc, char** argv) {
    using namespace sph;
    try {
        const int per = argc > 1 ? std::atoi(argv[1]) : 20;
        const float cs = argc > 2 ? static_cast<float>(std::atof(argv[2])) : 30.0f;
        if (per < 2 || !(cs > 0.0f)) {
            std::fprintf(stderr, "usage: validate_dam_break [PARTICLES_PER_WIDTH>=2] "
                                 "[SPEED_OF_SOUND>0] [zero|hydrostatic] [noslip|slip] "
                                 "[summation|continuity] [wcsph|dfsph]\n");
            return 2;
        }
        Scene s = validation::damBreakScene(per, cs);
        if (argc > 3 && std::strcmp(argv[3], "zero") == 0)
            s.fluid.initialPressure = InitialPressure::Zero;
        // noslip: the walls drag with the fluid's own viscosity (fluid.boundaryViscosity).
        if (argc > 4 && std::strcmp(argv[4], "noslip") == 0)
            s.fluid.boundaryViscosity = s.fluid.viscosity;
        if (argc > 5 && std::strcmp(argv[5], "continuity") == 0)
            s.fluid.densityEquation = DensityEquation::Continuity;
        if (argc > 6 && std::strcmp(argv[6], "dfsph") == 0) {
            s.pressure.solver = PressureSolverKind::Dfsph;
            s.kernelType = KernelType::CubicSpline;
            if (argc > 7 && std::strcmp(argv[7], "position") == 0)
                s.pressure.densityCorrection = DensityCorrection::Position;
        }
        const std::string data = SPH_VALIDATION_DATA;
        const validation::FrontSeries ko =
            validation::readFrontCsv(data + "/koshizuka_oka_1996_front.csv");
        const validation::FrontSeries mm =
            validation::readFrontCsv(data + "/martin_moyce_1952_front.csv");
        const validation::FrontSeries mps =
            validation::readFrontCsv(data + "/koshizuka_oka_1996_mps.csv");
        const auto start = std::chrono::steady_clock::now();
        Simulation sim(s);
        std::printf("%zu fluid particles (d = a/%d), c_s = %g m/s, viscosity %g Pa s, artificial "
                    "viscosity %g, wall viscosity %g, initial pressure %s, %s density\n",
                    sim.fluid().size(), per, cs, s.fluid.viscosity, s.fluid.artificialViscosity,
                    s.fluid.boundaryViscosity,
                    s.fluid.initialPressure == InitialPressure::Zero ? "zero" : "hydrostatic",
                    s.fluid.densityEquation == DensityEquation::Continuity ? "continuity"
                                                                           : "summation");
        std::printf("pressure solver %s, kernels %s\n", sim.pressureSolverName().c_str(),
                    kernelName(s.kernelType));
        // Up to the far wall (Z = 4): the last Koshizuka-Oka point lies past our front's reach.
        const validation::FrontSeries ours = validation::recordDamBreakFront(sim, 3.0);
        auto compare = [&](const char* title, const validation::FrontSeries& ref) {
            std::printf("\n%s\n\n| T | Z reference | Z sphvdb | difference |\n|---|---|---|---|\n",
                        title);
            for (std::size_t k = 0; k < ref.T.size(); ++k) {
                if (ref.T[k] <= 0.0 || ref.T[k] > ours.T.back() || ref.Z[k] > 4.0)
                    continue;
                const double z = validation::frontAt(ours, ref.T[k]);
                std::printf("| %.3f | %.3f | %.3f | %+.1f%% |\n", ref.T[k], ref.Z[k], z,
                            100.0 * (z / ref.Z[k] - 1.0));
            }
        };
        compare("Koshizuka and Oka 1996, experiment", ko);
        compare("Martin and Moyce 1952, experiment (n^2 = 2, a = 2.25 in)", mm);
        compare("Koshizuka and Oka 1996, their MPS computation", mps);
        std::printf("\nT at which the front reaches Z = 2 and Z = 3:\n\n| | Z = 2 | Z = 3 "
                    "|\n|---|---|---|\n");
        for (const auto& [name, series] :
             {std::pair<const char*, const validation::FrontSeries*>{"sphvdb", &ours},
              {"Koshizuka-Oka experiment", &ko},
              {"Martin-Moyce experiment", &mm},
              {"Koshizuka-Oka MPS", &mps}})
            std::printf("| %s | %.3f | %.3f |\n", name, validation::timeToReach(*series, 2.0),
                        validation::timeToReach(*series, 3.0));
        std::printf("\n%.1f s wall\n",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "validate_dam_break: %s\n", e.what());
        return 1;
    }
}
