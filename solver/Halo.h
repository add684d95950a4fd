#pragma once
/// @file Halo.h
/// What a pass over the particles sees of the split among processes (Slabs.h): after it has
/// computed a field that the particles' neighbours read (a density, a normal), it refreshes the
/// halo, the copies of other processes' particles near this one's slab, with their owners'
/// values. Alone (StepContext::halo null) there is nothing to refresh.

#include "Scene.h"

#include <vector>

namespace sph {

class Halo {
public:
    virtual ~Halo() = default;
    /// Overwrites the halo particles' entries of @a field with their owners' values. Collective:
    /// every process calls it at the same point of the step.
    virtual void refresh(std::vector<float>& field) const = 0;
    virtual void refresh(std::vector<Vec3>& field) const = 0;
};

} // namespace sph
