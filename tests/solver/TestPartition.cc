// Tests of solver/Partition.h on one process: sums over the fluid go layer by layer over the
// owned particles only, the same bits however the layers are held, and the halo is left out.

#include "solver/Partition.h"

#include <gtest/gtest.h>

#include <vector>

using namespace sph;

TEST(Partition, DefaultSumsEverything) {
    const Partition alone;
    EXPECT_EQ(alone.sum(std::vector<float>{1.0f, 2.5f, -0.5f}), 3.0);
    EXPECT_EQ(alone.begin(), 0u);
    EXPECT_EQ(alone.end(7), 7u);
    EXPECT_EQ(alone.count(7), 7u);
    EXPECT_EQ(alone.max(2.0f), 2.0f);
}

TEST(Partition, SumsTheOwnedLayersInOrderAndLeavesTheHaloOut) {
    // Local particles: 2 of a lower halo, then owned layers 3, 4, 5 of 8 (2, 0 and 3
    // particles), then 1 of an upper halo. The halo's values must not count.
    const std::vector<float> v{100.0f, 100.0f, 1.0f, 1e-8f, 1e8f, -1e8f, 0.25f, 100.0f};
    Partition p;
    p.update(2, 7, {2, 4, 4, 7}, 3, 8, nullptr);
    EXPECT_EQ(p.begin(), 2u);
    EXPECT_EQ(p.end(v.size()), 7u);
    EXPECT_EQ(p.count(v.size()), 5u);
    // Layer sums in double: (1 + 1e-8), 0, (1e8 - 1e8 + 0.25); then the layers in order.
    const double layer3 = double(1.0f) + double(1e-8f), layer5 = (1e8 + -1e8) + 0.25;
    EXPECT_EQ(p.sum(v), (layer3 + 0.0) + layer5);
}

TEST(Partition, SameSumWhateverTheThreadsAndTheLayering) {
    // Many layers summed in parallel: the result is the sequential layer-by-layer sum.
    std::vector<float> v(100000);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = 1.0f / float(1 + i % 977);
    std::vector<std::uint32_t> starts;
    for (std::uint32_t s = 0; s < v.size(); s += 1000) starts.push_back(s);
    starts.push_back(static_cast<std::uint32_t>(v.size()));
    Partition p;
    p.update(0, v.size(), starts, 0, static_cast<int>(starts.size() - 1), nullptr);
    double want = 0.0;
    for (std::size_t l = 0; l + 1 < starts.size(); ++l) {
        double s = 0.0;
        for (std::size_t i = starts[l]; i < starts[l + 1]; ++i) s += v[i];
        want += s;
    }
    EXPECT_EQ(p.sum(v), want);
}
