#pragma once
/// @file StepContext.h
/// What a force model sees during one sub-step, and the parallel loop they all use.

#include "Kernels.h"
#include "NeighborGrid.h"
#include "ParticleSet.h"
#include "Partition.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace sph {

struct StepContext {
    FluidParticles& fluid;                 ///< forces add to fluid.a
    const BoundaryParticles& boundary;
    const NeighborLists& fluidNeighbors;   ///< fluid-fluid, the particle itself included
    const NeighborLists& boundaryNeighbors;///< fluid-boundary
    const Kernels& kernels;
    float mass;                            ///< fluid particle mass m, kg
    float restDensity;                     ///< rho0, kg/m^3
    double time;                           ///< simulated time at the start of the sub-step, s
    bool boundaryMoves = false;            ///< whether boundary particles have velocities
    /// Which particles are this process's own, the halo of other processes' particles next
    /// to them (Slabs.h), and sums over the whole fluid; null: one process, all of them.
    const Partition* partition = nullptr;
};

/// After a pass that computed @a field for every particle, where the neighbours' sums read it:
/// the halo's entries from their owners (nothing alone).
template <typename T>
void refreshHalo(const StepContext& ctx, std::vector<T>& field) {
    if (ctx.partition)
        ctx.partition->refresh(field);
}

/// Runs body(i) for every i in [0, n) in parallel. Each i is written by exactly one task and
/// reads only shared inputs, so results do not depend on the number of threads.
template <typename Body>
void forEachParticle(std::size_t n, const Body& body) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                      });
}

/// Runs body(i), in parallel, for this process's own particles (all of them alone): for a
/// pass whose results for the halo are not needed or are refreshed from their owners.
template <typename Body>
void forEachOwned(const StepContext& ctx, const Body& body) {
    const std::size_t n = ctx.fluid.size();
    const std::size_t begin = ctx.partition ? ctx.partition->begin() : 0;
    const std::size_t end = ctx.partition ? ctx.partition->end(n) : n;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, 512),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                      });
}

} // namespace sph
