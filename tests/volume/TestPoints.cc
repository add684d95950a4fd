/// @file TestPoints.cc
/// The `points` grid holds every particle once with its position, velocity, density and id.

#include "volume/Points.h"

#include <openvdb/points/AttributeArray.h>
#include <openvdb/points/PointCount.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <random>
#include <vector>

using namespace sph::volume;

TEST(Points, EveryParticleIsStoredOnceWithItsAttributes) {
    const std::size_t n = 500;
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-0.2f, 0.2f), r(900.0f, 1100.0f);
    std::vector<float> pos(3 * n), vel(3 * n), rho(n);
    std::vector<std::uint32_t> ids(n);
    for (std::size_t i = 0; i < n; ++i) {
        for (int a = 0; a < 3; ++a) {
            pos[3 * i + a] = u(rng);
            vel[3 * i + a] = u(rng) * 10.0f;
        }
        rho[i] = r(rng);
        ids[i] = std::uint32_t(1000 + 7 * i);
    }
    ParticleView view;
    view.count = n;
    view.positions = pos.data();
    view.velocities = vel.data();
    view.densities = rho.data();
    view.ids = ids.data();

    const auto grid = pointsFromParticles(view, 0.04f);
    EXPECT_EQ("points", grid->getName());
    EXPECT_EQ(n, openvdb::points::pointCount(grid->tree()));

    std::map<std::int32_t, std::size_t> seen; // id -> particle index
    for (auto leaf = grid->tree().cbeginLeaf(); leaf; ++leaf) {
        openvdb::points::AttributeHandle<openvdb::Vec3f> p(leaf->constAttributeArray("P"));
        openvdb::points::AttributeHandle<openvdb::Vec3f> v(leaf->constAttributeArray("v"));
        openvdb::points::AttributeHandle<float> d(leaf->constAttributeArray("density"));
        openvdb::points::AttributeHandle<std::int32_t> id(leaf->constAttributeArray("id"));
        for (auto idx = leaf->beginIndexOn(); idx; ++idx) {
            const std::int32_t key = id.get(*idx);
            ASSERT_EQ(0, (key - 1000) % 7);
            const std::size_t i = std::size_t((key - 1000) / 7);
            ASSERT_LT(i, n);
            ASSERT_TRUE(seen.emplace(key, i).second) << "id " << key << " twice";
            const openvdb::Vec3d world = grid->indexToWorld(p.get(*idx) + idx.getCoord().asVec3d());
            for (int a = 0; a < 3; ++a) {
                EXPECT_NEAR(pos[3 * i + a], world[a], 1e-6);
                EXPECT_EQ(vel[3 * i + a], v.get(*idx)[a]);
            }
            EXPECT_EQ(rho[i], d.get(*idx));
        }
    }
    EXPECT_EQ(n, seen.size());
}

TEST(Points, WithoutOptionalArraysOnlyPositionAndIndexIds) {
    const std::vector<float> pos = {0.0f, 0.0f, 0.0f, 0.1f, 0.2f, 0.3f};
    ParticleView view;
    view.count = 2;
    view.positions = pos.data();
    const auto grid = pointsFromParticles(view, 0.04f);
    auto leaf = grid->tree().cbeginLeaf();
    ASSERT_TRUE(leaf);
    const auto& descriptor = leaf->attributeSet().descriptor();
    EXPECT_NE(openvdb::points::AttributeSet::INVALID_POS, descriptor.find("id"));
    EXPECT_EQ(openvdb::points::AttributeSet::INVALID_POS, descriptor.find("v"));
    EXPECT_EQ(openvdb::points::AttributeSet::INVALID_POS, descriptor.find("density"));
    std::vector<std::int32_t> found;
    for (; leaf; ++leaf) {
        openvdb::points::AttributeHandle<std::int32_t> id(leaf->constAttributeArray("id"));
        for (auto idx = leaf->beginIndexOn(); idx; ++idx)
            found.push_back(id.get(*idx));
    }
    std::sort(found.begin(), found.end());
    EXPECT_EQ((std::vector<std::int32_t>{0, 1}), found);
    EXPECT_THROW(pointsFromParticles(view, 0.0f), RasterError);
}
