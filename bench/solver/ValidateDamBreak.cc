/// validate_dam_break: the dam-break surge front against Koshizuka and Oka 1996 at a given
/// resolution; prints a Markdown table for docs/validation.md.
///   validate_dam_break [PARTICLES_PER_COLUMN_WIDTH=20] [SPEED_OF_SOUND=30]
#include "solver/Simulation.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
    using namespace sph;
    const int per = argc > 1 ? std::atoi(argv[1]) : 20;
    const float cs = argc > 2 ? static_cast<float>(std::atof(argv[2])) : 30.0f;
    const float a = 0.146f;
    Scene s;
    s.particleSpacing = a / per;
    s.container = {Vec3(0, 0, 0), Vec3(4 * a, 3 * a, a)};
    FluidBlock b;
    b.shape.box = {Vec3(0, 0, 0), Vec3(a, 2 * a, a)};
    s.fluidBlocks.push_back(b);
    s.fluid.speedOfSound = cs;
    s.time.fps = 400.0;
    // Koshizuka and Oka 1996 (tests/data/validation/koshizuka_oka_1996_front.csv).
    const double T[] = {0.381, 0.769, 1.153, 1.537, 1.935, 2.323, 2.719};
    const double Z[] = {1.111, 1.252, 1.505, 1.892, 2.241, 2.615, 3.003};
    const auto start = std::chrono::steady_clock::now();
    Simulation sim(s);
    const double scale = std::sqrt(2.0 * 9.81 / a);
    auto front = [&] {
        float xmax = 0.0f;
        for (const Vec3& x : sim.fluid().x) xmax = std::max(xmax, x[0]);
        return (xmax + 0.5 * s.particleSpacing) / a;
    };
    std::printf("%zu fluid particles (d = a/%d), c_s = %g m/s, viscosity %g Pa s, artificial "
                "viscosity %g\n\n| T | Z experiment | Z sphvdb | difference |\n|---|---|---|---|\n",
                sim.fluid().size(), per, cs, s.fluid.viscosity, s.fluid.artificialViscosity);
    double prevT = 0.0, prevZ = front();
    for (int k = 0; k < 7; ++k) {
        double t = sim.time() * scale, z = front();
        while (t < T[k]) {
            prevT = t, prevZ = z;
            sim.advanceFrame();
            t = sim.time() * scale, z = front();
        }
        const double atT = prevZ + (z - prevZ) * (T[k] - prevT) / (t - prevT);
        std::printf("| %.3f | %.3f | %.3f | %+.1f%% |\n", T[k], Z[k], atT, 100.0 * (atT / Z[k] - 1.0));
    }
    std::printf("\n%.1f s wall\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}
