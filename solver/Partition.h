#pragma once
/// @file Partition.h
/// What a pass over the particles sees of the run's processes: which particles are this
/// process's own, the halo to refresh after computing a field that neighbours read (Slabs.h),
/// and sums and maxima over the whole fluid. Sums go layer by layer of the neighbour grid
/// (each layer's particles in their sorted order, the layers in order), which is the same
/// arithmetic whether one process holds every layer or each holds a few: the frames do not
/// depend on the number of processes or threads.
/// Default-constructed (tests that build a StepContext by hand): one process, the particles
/// [0, n) as one layer.

#include "Scene.h"

#include <cstdint>
#include <vector>

namespace sph {

class Slabs;

class Partition {
public:
    Partition() = default;

    /// After the sort: this process owns [begin, end), whose layer l (of those it holds,
    /// in order) starts at layerStarts[l]; with @a slabs on several processes. The layers
    /// held are firstLayer, firstLayer + 1, ... of @a layers in all.
    void update(std::size_t begin, std::size_t end, std::vector<std::uint32_t> layerStarts,
                int firstLayer, int layers, const Slabs* slabs);

    /// The owned particles (with n the local count when not updated).
    std::size_t begin() const { return mBegin; }
    std::size_t end(std::size_t n) const { return mUpdated ? mEnd : n; }
    /// The whole fluid's particle count.
    std::size_t count(std::size_t n) const;

    /// The halo's entries of @a field from their owners (nothing alone).
    void refresh(std::vector<float>& field) const;
    void refresh(std::vector<Vec3>& field) const;

    /// sum over the whole fluid of @a values (one per local particle; the owned ones count).
    double sum(const std::vector<float>& values) const;
    /// Over every process.
    float max(float value) const;
    std::uint64_t sum(std::uint64_t value) const;

private:
    bool mUpdated = false;
    std::size_t mBegin = 0, mEnd = 0;
    std::vector<std::uint32_t> mLayerStarts; ///< held layers + 1 entries
    int mFirstLayer = 0, mLayers = 1;
    const Slabs* mSlabs = nullptr;
};

} // namespace sph
