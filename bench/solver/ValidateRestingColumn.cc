/// validate_resting_column: the resting column of docs/validation.md (hydrostatics, near-wall
/// density, residual motion); prints the numbers and a per-layer table. The scene and the
/// measurement are solver/validation/RestingColumn.h (TestPhysics uses the same).
///   validate_resting_column [FRAMES=90] [ARTIFICIAL_VISCOSITY=0.05] [zero|hydrostatic]
///                           [mueller2003|cubicSpline|wendlandC2] [DELTA]
/// `zero` starts from the uncompressed lattice (fluid.initialPressure = zero); then
/// kernel.type; a DELTA >= 0 selects the continuity density with that density diffusion.
#include "solver/validation/RestingColumn.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <exception>

int main(int argc, char** argv) {
    using namespace sph;
    try {
        const int frames = argc > 1 ? std::atoi(argv[1]) : 90;
        Scene s = validation::restingColumnScene();
        if (argc > 2) s.fluid.artificialViscosity = static_cast<float>(std::atof(argv[2]));
        if (argc > 3 && std::strcmp(argv[3], "zero") == 0)
            s.fluid.initialPressure = InitialPressure::Zero;
        const bool kernelKnown = argc <= 4 || kernelNamed(argv[4], s.kernelType);
        if (argc > 5) {
            s.fluid.densityEquation = DensityEquation::Continuity;
            s.fluid.densityDiffusion = static_cast<float>(std::atof(argv[5]));
        }
        if (frames < 31 || s.fluid.artificialViscosity < 0.0f || !kernelKnown ||
            s.fluid.densityDiffusion < 0.0f) {
            std::fprintf(stderr, "usage: validate_resting_column [FRAMES>30] [ALPHA>=0] "
                                 "[zero|hydrostatic] [mueller2003|cubicSpline|wendlandC2] [DELTA]\n");
            return 2;
        }
        Simulation sim(s);
        const validation::RestingColumnResult r = validation::measureRestingColumn(sim, frames, 30);
        const double d = s.particleSpacing, rhoG = s.fluid.restDensity * -s.gravity.y();
        char density[64] = "summation density";
        if (s.fluid.densityEquation == DensityEquation::Continuity)
            std::snprintf(density, sizeof density, "continuity density, delta %g",
                          s.fluid.densityDiffusion);
        std::printf("%zu particles, kernels %s, %s, c_s = %g m/s, artificial viscosity %g, "
                    "initial pressure %s, %d frames (%d sub-steps), averages over the last 30\n",
                    sim.fluid().size(), kernelName(s.kernelType), density,
                    s.fluid.speedOfSound, s.fluid.artificialViscosity,
                    s.fluid.initialPressure == InitialPressure::Zero ? "zero" : "hydrostatic",
                    frames, r.substeps);
        std::printf("rms speed / sqrt(2 g H): %.4f\nmean compression: %.4f\n"
                    "pressure slope (layers 2-15) / (rho0 g): %.4f\n"
                    "gradient factor M_yy (interior, end): %.4f\n"
                    "slope * M_yy: %.4f\nlowest 100 particles: %.3f d\ntop: %.3f d\n\n",
                    r.rmsSpeed / r.freeFallSpeed, r.meanCompression, r.slope, r.gradientFactor,
                    r.slope * r.gradientFactor, r.lowest, r.top);
        std::printf("| layer | mean height / d | mean p / (rho0 g d) |\n|---|---|---|\n");
        for (std::size_t k = 0; k < r.layerPressure.size(); ++k)
            std::printf("| %zu | %.3f | %.3f |\n", k, r.layerHeight[k] / d,
                        r.layerPressure[k] / (rhoG * d));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "validate_resting_column: %s\n", e.what());
        return 1;
    }
}
