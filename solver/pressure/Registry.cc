/// @file Registry.cc
/// The one place that maps a scene to its pressure solver (`pressure.solver`): the seed's
/// weakly compressible model or divergence-free SPH.
#include "Dfsph.h"
#include "Wcsph.h"

#include "../Scene.h"

namespace sph {

PressureSolverPtr makePressureSolver(const Scene& scene, FluidParticles& fluid) {
    switch (scene.pressure.solver) {
    case PressureSolverKind::Dfsph: return std::make_unique<Dfsph>(scene, fluid);
    case PressureSolverKind::Wcsph: break;
    }
    return std::make_unique<Wcsph>(scene, fluid);
}

} // namespace sph
