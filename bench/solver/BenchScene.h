#pragma once
/// @file BenchScene.h  The benchmarks' dam break: the SPlisHSPlasH reference geometry, a cube
/// of water of edge L in a 4 L x 3 L x 1.5 L box, viscosity 0.01 Pa s, c_s about 10 x the
/// fastest flow, the sub-step limited by the rule alone.
#include "solver/Scene.h"

#include <cmath>

namespace sph::bench {

/// Where the cube stands in the box.
enum class Placement {
    Corner, ///< in the corner at the origin, against three walls (docs/performance.md's figures)
    Peer,   ///< as in SPlisHSPlasH's DamBreakModel: 0.05 L from the wall at x = 0 and above the
            ///< floor, centred across z (0.25 L from either side wall)
};

inline Scene damBreak(double spacing, float L, Placement placement = Placement::Corner) {
    Scene s;
    s.name = "bench_dam_break";
    s.particleSpacing = static_cast<float>(spacing);
    s.container = {Vec3(0, 0, 0), Vec3(4 * L, 3 * L, 1.5f * L)};
    FluidBlock block;
    const Vec3 corner =
        placement == Placement::Peer ? Vec3(0.05f * L, 0.05f * L, 0.25f * L) : Vec3::Zero();
    block.shape.box = {corner, corner + Vec3(L, L, L)};
    s.fluidBlocks.push_back(block);
    s.fluid.viscosity = 0.01f;
    s.fluid.speedOfSound = 10.0f * std::sqrt(2.0f * 9.81f * L);
    s.time.maxTimeStep = 1.0f;
    return s;
}

} // namespace sph::bench
