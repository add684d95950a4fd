// The registry of carried per-particle fields (solver/ParticleFields.h): what the sort, the
// sinks, the sources and the restart state do to every registered field.

#include "solver/ParticleSet.h"

#include <gtest/gtest.h>

#include <limits>

using namespace sph;

TEST(ParticleFields, FollowResizePermuteAndCompaction) {
    FluidParticles f;
    f.resize(2);
    const std::size_t a = f.carried.add("a");
    f.resize(4); // new particles (emitted ones) start at zero
    const std::size_t b = f.carried.add("b");
    EXPECT_EQ(f.carried.count(), 2u);
    EXPECT_EQ(f.carried[a], (std::vector<float>{0, 0, 0, 0}));
    EXPECT_EQ(f.carried[b].size(), 4u);
    f.carried[a] = {10, 11, 12, 13};
    f.carried[b] = {20, 21, 22, 23};
    std::vector<float> scratch;
    f.carried.permute({3, 1, 0, 2}, scratch); // new index -> old index, as the cell sort
    EXPECT_EQ(f.carried[a], (std::vector<float>{13, 11, 10, 12}));
    EXPECT_EQ(f.carried[b], (std::vector<float>{23, 21, 20, 22}));
    f.carried.move(3, 1); // a sink took particle 1; 3 moves down
    f.resize(3);
    EXPECT_EQ(f.carried[a], (std::vector<float>{13, 12, 10}));
    EXPECT_EQ(f.carried[b], (std::vector<float>{23, 22, 20}));
    EXPECT_THROW(f.carried.add("a"), std::logic_error);
    // A field with an initial value gives it to particles that exist and that enter.
    const std::size_t c = f.carried.add("c", 1000.0f);
    f.resize(4);
    EXPECT_EQ(f.carried[c], (std::vector<float>{1000, 1000, 1000, 1000}));
    EXPECT_EQ(f.carried[a][3], 0.0f);
}

TEST(ParticleFields, RestoreTakesExactlyTheRegisteredNames) {
    ParticleFields fields;
    fields.resize(3);
    fields.add("kappa");
    fields.restore({{"kappa", {1, 2, 3}}}, 3);
    EXPECT_EQ(fields[0], (std::vector<float>{1, 2, 3}));
    auto message = [&](const std::vector<NamedField>& stored) {
        try {
            fields.restore(stored, 3);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_NE(message({}).find("lacks the particle field 'kappa'"), std::string::npos);
    EXPECT_NE(message({{"kappa", {1, 2, 3}}, {"other", {0, 0, 0}}}).find("'other'"),
              std::string::npos);
    EXPECT_NE(message({{"kappa", {1, 2}}}).find("2 values for 3 particles"), std::string::npos);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EXPECT_NE(message({{"kappa", {1, nan, 3}}}).find("non-finite"), std::string::npos);
    EXPECT_NE(message({{"kappa", {1, std::numeric_limits<float>::infinity(), 3}}})
                  .find("non-finite"),
              std::string::npos);
    // A failed restore leaves the values as they were.
    EXPECT_EQ(fields[0], (std::vector<float>{1, 2, 3}));
}
