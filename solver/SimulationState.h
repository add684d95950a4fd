#pragma once
/// @file SimulationState.h
/// Everything a Simulation needs to continue bit-identically from the end of a frame: the
/// fluid's positions, velocities and ids in their current (cell-sorted) order, the time, the
/// frame, the next particle id (sources emit particles, sinks remove them) and the fields
/// the models carry across sub-steps (a pressure solver's warm start). Densities, pressures,
/// neighbours and normals are recomputed from these; the boundary is sampled again.

#include "ParticleFields.h"
#include "Scene.h"

#include <cstdint>
#include <vector>

namespace sph {

struct SimulationState {
    int frame = 0;                 ///< frames completed
    double time = 0.0;             ///< simulated time, s
    std::vector<Vec3> x;           ///< positions, m, in the solver's current order
    std::vector<Vec3> v;           ///< velocities, m/s
    std::vector<std::uint32_t> id; ///< stable ids, unique, each below nextId
    std::uint32_t nextId = 0;      ///< the id of the next emitted particle (>= size)
    /// The fluid's carried fields (ParticleFields.h) by name, in the same order as x.
    std::vector<NamedField> fields;
};

} // namespace sph
