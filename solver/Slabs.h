#pragma once
/// @file Slabs.h
/// The fluid split among processes (mpirun) into slabs: ranges of layers of neighbour-grid
/// cells across the grid's slab axis (NeighborGrid.h), chosen from the particle count per layer
/// at every sub-step. Each process owns the particles of its layers and holds a halo: copies
/// of the particles in the one layer below and the one above its range (the neighbour search
/// reaches one cell), refreshed after each pass that its owned particles' sums read
/// (Partition.h, which the passes see). docs/parallel.md has the design and why the frames do not depend on the number of
/// processes:
/// - the fluid is sorted by cell and, within a cell, by particle id, so the order of a cell's
///   particles is the same wherever it is sorted;
/// - a layer is a contiguous range of that order, so a process's owned particles are the same
///   range of the order the whole fluid would have alone, and its halo layers come whole;
/// - hence every neighbour list, and every sum over one, is the same list and the same sum.
///
/// Local arrays are [lower halo | owned | upper halo], in that sorted order.

#include "NeighborGrid.h"
#include "ParticleSet.h"

#include <cluster/Processes.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace sph {

class Slabs {
public:
    /// For a grid of @a layers layers across its slab axis.
    Slabs(const cluster::Processes& processes, int layers);

    const cluster::Processes& processes() const { return mProcesses; }

    /// The owned particles are [ownBegin(), ownEnd()) of the local arrays.
    std::size_t ownBegin() const { return mOwnBegin; }
    std::size_t ownEnd() const { return mOwnEnd; }

    /// Says that every process holds the whole fluid (after sampling or a restored state):
    /// the next distribute() keeps each process's own slabs of it.
    void replicated() { mReplicated = true; }

    /// Before the neighbour search of new positions: drops the halo, splits the layers anew by
    /// the particle counts, sends the particles that left this process's slab to their new
    /// owners, sorts the owned ones by cell and id (with @a grid, whose cell ranges are then
    /// those of the owned particles alone) and adds the halo from the neighbouring slabs. The
    /// arrays are then in sorted order: sorting them again with the ids leaves them as they are.
    void distribute(FluidParticles& fluid, NeighborGrid& grid);

    /// Overwrites the halo's entries of @a field with their owners' values (collective).
    void refresh(std::vector<float>& field) const;
    /// Before particles are removed or added: keeps the owned particles alone (the next
    /// distribute() fetches the halo again).
    void dropHalo(FluidParticles& fluid);
    /// After that: every particle held is this process's own (some may have to move on).
    void ownAll(const FluidParticles& fluid) {
        mOwnBegin = 0;
        mOwnEnd = fluid.size();
    }
    void refresh(std::vector<Vec3>& field) const;

    /// The owned particles of every process, on the first one, in the order the whole fluid
    /// has alone (x, v, rho, id and the carried fields; empty elsewhere).
    FluidParticles gather(const FluidParticles& fluid) const;

    /// Collective: to each process r, the owned particles of every process whose coordinate
    /// along @a axis lies in [from[r], to[r]), in the order the whole fluid has alone (x, v,
    /// rho, id and the carried fields): a process's slab and as much halo as it asks for.
    FluidParticles window(const FluidParticles& fluid, int axis, const std::vector<double>& from,
                          const std::vector<double>& to) const;

    /// The number of particles owned by all processes.
    std::size_t total() const { return mTotal; }
    /// The first layer of each process's slab, and the grid's layer count at the end.
    const std::vector<int>& split() const { return mFirst; }
    /// This process's layers [firstLayer(), endLayer()).
    int firstLayer() const { return mFirst[static_cast<std::size_t>(mProcesses.rank())]; }
    int endLayer() const { return mFirst[static_cast<std::size_t>(mProcesses.rank()) + 1]; }

private:
    using Clock = std::chrono::steady_clock;
    static constexpr int kWeighEvery = 4; ///< sub-steps between two new weights
    int ownerOf(int layer) const;
    /// Measures this process since the last call and, every kWeighEvery calls, sets each
    /// process's share of the particles (mWeight, sums to 1, even at first) from every
    /// process's speed (owned particles over busy seconds: wall time less the waits for the
    /// others; collective): a process that also writes the frames, or shares its cores, gets
    /// fewer. The split never changes the results, only who computes them.
    void weigh();
    template <typename T>
    void refreshField(std::vector<T>& field) const;

    const cluster::Processes& mProcesses;
    int mLayers;
    bool mReplicated = true;
    std::vector<int> mFirst; ///< per process, its first layer; mFirst[size] = layers
    std::vector<double> mWeight;
    bool mMeasuring = false;
    int mCalls = 0;
    Clock::time_point mSince;
    double mWaitedSince = 0.0, mBusy = 0.0, mSteps = 0.0;
    std::size_t mOwnBegin = 0, mOwnEnd = 0, mTotal = 0;
    /// Per process, the local index ranges sent to it as its halo, in order.
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> mSendTo;
    /// Per process, the local index ranges of the halo it sends, in order.
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> mReceiveFrom;
};

} // namespace sph
