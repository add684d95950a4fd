#pragma once
/// @file Force.h
/// A non-pressure force model: a named, pluggable piece that adds accelerations
/// (force / m) to every fluid particle. Models are created from the scene in Registry.cc.

#include "../StepContext.h"

#include <memory>
#include <string>
#include <vector>

namespace sph {

class Force {
public:
    virtual ~Force() = default;
    /// "family/model", e.g. "surfaceTension/akinci2013".
    virtual std::string name() const = 0;
    /// Work that must see every particle's density before any acceleration (e.g. normals).
    virtual void prepare(StepContext& ctx) {}
    /// Adds this model's acceleration to ctx.fluid.a.
    virtual void addAccelerations(StepContext& ctx) const = 0;
};

using ForcePtr = std::unique_ptr<Force>;

/// Every model the scene asks for, in a fixed order: external fields (gravity first),
/// viscosity, surface tension, adhesion. Unknown model names never reach here: the scene
/// reader refuses them.
std::vector<ForcePtr> makeForces(const Scene& scene);

} // namespace sph
