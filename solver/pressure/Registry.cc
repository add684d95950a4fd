/// @file Registry.cc
/// The one place that maps a scene to its pressure solver. Today there is one, the seed's
/// weakly compressible model; an incompressible one (DFSPH, issue 13) plugs in here.
#include "Wcsph.h"

#include "../Scene.h"

namespace sph {

PressureSolverPtr makePressureSolver(const Scene& scene, FluidParticles& fluid) {
    return std::make_unique<Wcsph>(scene, fluid);
}

} // namespace sph
