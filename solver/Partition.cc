#include "Partition.h"

#include "Slabs.h"
#include "StepContext.h"

namespace sph {

void Partition::update(std::size_t begin, std::size_t end, std::vector<std::uint32_t> layerStarts,
                       int firstLayer, int layers, const Slabs* slabs) {
    mUpdated = true;
    mBegin = begin;
    mEnd = end;
    mLayerStarts = std::move(layerStarts);
    mFirstLayer = firstLayer;
    mLayers = layers;
    mSlabs = slabs;
}

std::size_t Partition::count(std::size_t n) const {
    return mSlabs ? mSlabs->total() : end(n) - begin();
}

void Partition::refresh(std::vector<float>& field) const {
    if (mSlabs) mSlabs->refresh(field);
}

void Partition::refresh(std::vector<Vec3>& field) const {
    if (mSlabs) mSlabs->refresh(field);
}

double Partition::sum(const std::vector<float>& values) const {
    std::vector<double> partial(static_cast<std::size_t>(mLayers), 0.0);
    if (!mUpdated) {
        double s = 0.0;
        for (float v : values) s += v;
        return s;
    }
    const std::size_t held = mLayerStarts.empty() ? 0 : mLayerStarts.size() - 1;
    forEachParticle(held, [&](std::size_t l) {
        double s = 0.0;
        for (std::size_t i = mLayerStarts[l]; i < mLayerStarts[l + 1]; ++i) s += values[i];
        partial[static_cast<std::size_t>(mFirstLayer) + l] = s;
    });
    // Each layer's sum comes from the one process that holds it; the others add zeros.
    if (mSlabs) partial = mSlabs->processes().sum(partial);
    double total = 0.0;
    for (double s : partial) total += s;
    return total;
}

float Partition::max(float value) const {
    return mSlabs ? mSlabs->processes().max(value) : value;
}

std::uint64_t Partition::sum(std::uint64_t value) const {
    return mSlabs ? mSlabs->processes().sum(value) : value;
}

} // namespace sph
