// The obstacles' `collision` level set (volume/Collision.h): every voxel within the band holds
// the solids' signed distance, the inside is negative beyond the band, and a frame written with
// it carries the grid.
#include "volume/Collision.h"
#include "volume/Rasterize.h"

#include <geometry/Solid.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace sph;

TEST(Collision, TheBandHoldsTheSignedDistanceOfTheUnion) {
    volume::initializeOpenVdb();
    const float voxel = 0.01f;
    const std::vector<geometry::SolidPtr> solids = {
        std::make_shared<geometry::SphereSolid>(Vec3(0.1f, 0.2f, 0.3f), 0.1f),
        std::make_shared<geometry::BoxSolid>(Box{Vec3(0.15f, 0.15f, 0.25f), Vec3(0.4f, 0.25f, 0.35f)})};
    const openvdb::FloatGrid::Ptr grid = volume::collisionLevelSet(solids, voxel, 3.0f);
    ASSERT_TRUE(grid);
    EXPECT_EQ(grid->getName(), "collision");
    EXPECT_EQ(grid->getGridClass(), openvdb::GRID_LEVEL_SET);
    EXPECT_FLOAT_EQ(grid->background(), 0.03f);
    EXPECT_DOUBLE_EQ(grid->voxelSize()[0], double(voxel));
    std::size_t active = 0;
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        const Vec3 x = voxel * Vec3(c.x(), c.y(), c.z());
        const float d = std::min(solids[0]->signedDistance(x), solids[1]->signedDistance(x));
        EXPECT_NEAR(*it, d, 1e-6f);
        EXPECT_LT(std::abs(*it), 0.03f);
        ++active;
    }
    EXPECT_GT(active, 1000u);
    // Every voxel in the band is active (none missed by the leaf test), and the inside is
    // negative beyond it.
    const auto acc = grid->getConstAccessor();
    for (int i = -5; i <= 45; ++i) {
        const Vec3 x(i * voxel, 0.2f, 0.3f);
        const float d = std::min(solids[0]->signedDistance(x), solids[1]->signedDistance(x));
        const openvdb::Coord c(i, 20, 30);
        EXPECT_EQ(acc.isValueOn(c), std::abs(d) < 0.03f) << "i " << i;
        if (d < -0.03f) {
            EXPECT_FLOAT_EQ(acc.getValue(c), -0.03f) << "i " << i;
        }
        if (d > 0.03f) {
            EXPECT_FLOAT_EQ(acc.getValue(c), 0.03f) << "i " << i;
        }
    }
    EXPECT_EQ(volume::collisionLevelSet({}, voxel), nullptr);
    EXPECT_THROW(volume::collisionLevelSet(solids, 0.0f), volume::RasterError);
}
