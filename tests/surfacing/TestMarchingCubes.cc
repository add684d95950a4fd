// Our marching cubes on tiny hand-built grids: exact answers, all 256 cases, random grids,
// leaf borders, thread-count independence.
#include "TestHelpers.h"

#include <surfacing/AnalyticGrids.h>
#include <surfacing/Errors.h>
#include <surfacing/MarchingCubes.h>
#include <surfacing/McTables.h>

#include <tbb/global_control.h>

#include <cmath>
#include <random>
#include <set>

using namespace sph::surfacing;
using sph::surfacing::test::emptyFog;
using sph::surfacing::test::isCleanClosedMesh;

namespace {

TriangleMesh mesh(const openvdb::FloatGrid& grid, float iso = 0.5f) {
    MarchingCubesSettings s;
    s.isoValue = iso;
    return marchingCubes(grid, s);
}

} // namespace

TEST(MarchingCubes, SingleVoxelGivesAnOctahedron) {
    auto grid = emptyFog(1.0);
    grid->tree().setValue(openvdb::Coord(3, 4, 5), 1.0f);
    const TriangleMesh m = mesh(*grid);
    ASSERT_EQ(6u, m.points.size());
    ASSERT_EQ(8u, m.triangles.size());
    EXPECT_TRUE(isCleanClosedMesh(m));
    // Vertices halfway to the six neighbours: an octahedron of "radius" 0.5, volume 4/3 r^3.
    EXPECT_NEAR(1.0 / 6.0, enclosedVolume(m), 1e-6);
    for (std::size_t i = 0; i < m.points.size(); ++i) {
        const double dx = m.points[i][0] - 3, dy = m.points[i][1] - 4, dz = m.points[i][2] - 5;
        EXPECT_NEAR(0.5, std::sqrt(dx * dx + dy * dy + dz * dz), 1e-6);
        // Outward: along the offset from the voxel centre.
        EXPECT_NEAR(1.0, (dx * m.normals[i][0] + dy * m.normals[i][1] + dz * m.normals[i][2]) / 0.5,
                    1e-6);
    }
}

TEST(MarchingCubes, VertexSitsAtTheLinearCrossing) {
    auto grid = emptyFog(0.5);
    grid->tree().setValue(openvdb::Coord(0, 0, 0), 1.0f);
    grid->tree().setValue(openvdb::Coord(1, 0, 0), 0.2f);
    const TriangleMesh m = mesh(*grid);
    EXPECT_TRUE(isCleanClosedMesh(m));
    // Along +x from (0,0,0): 1 -> 0.2 crosses 0.5 at t = 0.625; then 0.2 -> 0 never does.
    bool found = false;
    for (const Vec3f& p : m.points) {
        if (std::abs(p[1]) < 1e-6 && std::abs(p[2]) < 1e-6 && p[0] > 0) {
            EXPECT_NEAR(0.625 * 0.5, p[0], 1e-6);
            found = true;
        }
    }
    EXPECT_TRUE(found);
}

TEST(MarchingCubes, NoInsideVoxelGivesAnEmptyMesh) {
    auto grid = emptyFog(1.0);
    grid->tree().setValue(openvdb::Coord(0, 0, 0), 0.4f);
    EXPECT_TRUE(mesh(*grid).empty());
    EXPECT_TRUE(mesh(*emptyFog()).empty());
}

TEST(MarchingCubes, RejectsIsoValuesThatCannotCloseAFogSurface) {
    auto grid = emptyFog(1.0);
    grid->tree().setValue(openvdb::Coord(0, 0, 0), 1.0f);
    EXPECT_THROW(mesh(*grid, 0.0f), SettingsError);
    EXPECT_THROW(mesh(*grid, -1.0f), SettingsError);
    EXPECT_THROW(mesh(*grid, std::nanf("")), SettingsError);
}

// Every cube configuration as one 2x2x2 block of voxels in a background of inactive zeros,
// once inside a leaf and once straddling a leaf corner.
TEST(MarchingCubes, AllCubeCasesGiveClosedOutwardMeshes) {
    namespace mcT = sph::surfacing::mc;
    for (const openvdb::Coord base : {openvdb::Coord(2, 2, 2), openvdb::Coord(7, 7, 7)}) {
        for (int cube = 0; cube < 256; ++cube) {
            auto grid = emptyFog(1.0);
            for (int c = 0; c < 8; ++c) {
                const int* o = mcT::kCornerOffset[c];
                grid->tree().setValue(base.offsetBy(o[0], o[1], o[2]),
                                      ((cube >> c) & 1) ? 0.9f : 0.2f);
            }
            const TriangleMesh m = mesh(*grid);
            EXPECT_EQ(cube == 0, m.empty()) << "case " << cube;
            EXPECT_TRUE(isCleanClosedMesh(m)) << "case " << cube;
            if (cube != 0) {
                EXPECT_GT(enclosedVolume(m), 0.0) << "case " << cube;
            }
        }
    }
}

TEST(MarchingCubes, RandomGridsGiveClosedOutwardMeshes) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    std::uniform_int_distribution<int> offset(-10, 10);
    for (int trial = 0; trial < 400; ++trial) {
        auto grid = emptyFog(0.1);
        const openvdb::Coord base(offset(rng), offset(rng), offset(rng));
        const int n = 2 + trial % 9;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                for (int k = 0; k < n; ++k) {
                    const float v = value(rng);
                    if (value(rng) < 0.8f)
                        grid->tree().setValue(base.offsetBy(i, j, k), v);
                }
        const TriangleMesh m = mesh(*grid, 0.3f + 0.4f * value(rng));
        EXPECT_TRUE(isCleanClosedMesh(m)) << "trial " << trial;
        if (!m.empty()) {
            EXPECT_GT(enclosedVolume(m), 0.0) << "trial " << trial;
        }
    }
}

TEST(MarchingCubes, SurfaceClosesWhereTheActiveRegionEnds) {
    // A block of full density cut off sharply: the surface runs halfway to the background.
    auto grid = emptyFog(1.0);
    grid->tree().fill(openvdb::CoordBBox(openvdb::Coord(-5), openvdb::Coord(4)), 1.0f, true);
    const TriangleMesh m = mesh(*grid);
    EXPECT_TRUE(isCleanClosedMesh(m));
    // A 10^3 box (from -5.5 to 4.5) minus the chamfers along its 12 edges and 8 corners.
    const double v = enclosedVolume(m);
    EXPECT_LT(v, 1000.0);
    EXPECT_GT(v, 1000.0 - 12 * 10 * 0.125 - 8 * 0.1);
    for (const Vec3f& p : m.points) {
        for (float c : p)
            EXPECT_LE(std::abs(c + 0.5f), 5.0f + 1e-5f);
    }
}

TEST(MarchingCubes, ActiveTilesAreMeshedLikeVoxels) {
    auto tiled = emptyFog(1.0);
    // Exactly one leaf-sized active tile (8^3 at the origin).
    tiled->tree().addTile(1, openvdb::Coord(0), 1.0f, true);
    ASSERT_TRUE(tiled->tree().hasActiveTiles());
    auto voxels = emptyFog(1.0);
    voxels->tree().fill(openvdb::CoordBBox(openvdb::Coord(0), openvdb::Coord(7)), 1.0f, true);
    voxels->tree().voxelizeActiveTiles();
    const TriangleMesh a = mesh(*tiled), b = mesh(*voxels);
    EXPECT_TRUE(isCleanClosedMesh(a));
    EXPECT_EQ(b.points, a.points);
    EXPECT_EQ(b.triangles, a.triangles);
}

TEST(MarchingCubes, SphereAcrossManyLeavesHasNoCracks) {
    analytic::FogSettings fs;
    fs.voxelSize = 0.05;
    // Radius 0.9 = 18 voxels: the surface crosses several hundred leaves.
    auto grid = analytic::makeFogSphere(openvdb::Vec3d(0.013, -0.021, 0.037), 0.9, fs);
    const TriangleMesh m = mesh(*grid);
    std::set<openvdb::Coord> leaves;
    for (const Vec3f& p : m.points) {
        leaves.insert(grid->transform().worldToIndexCellCentered(openvdb::Vec3d(p[0], p[1], p[2])) &
                      ~7);
    }
    EXPECT_GE(leaves.size(), 100u);
    EXPECT_TRUE(isCleanClosedMesh(m));
    // Euler characteristic of a sphere.
    const long chi = long(m.points.size()) - long(edgeReport(m).edges) + long(m.triangles.size());
    EXPECT_EQ(2, chi);
}

TEST(MarchingCubes, OutputDoesNotDependOnTheThreadCount) {
    analytic::FogSettings fs;
    fs.voxelSize = 0.05;
    auto grid = analytic::makeFogTorus(openvdb::Vec3d(0.1, 0, 0), 0.8, 0.3, fs);
    TriangleMesh serial;
    {
        tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
        serial = mesh(*grid);
    }
    const TriangleMesh parallel = mesh(*grid);
    ASSERT_FALSE(serial.empty());
    EXPECT_EQ(serial.points, parallel.points);
    EXPECT_EQ(serial.normals, parallel.normals);
    EXPECT_EQ(serial.triangles, parallel.triangles);
}

TEST(MarchingCubes, LevelSetsMeshTheNegativeSide) {
    openvdb::initialize();
    const double h = 0.1, r = 1.0;
    auto grid = openvdb::FloatGrid::create(float(3 * h));
    grid->setTransform(openvdb::math::Transform::createLinearTransform(h));
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    auto acc = grid->getAccessor();
    for (int i = -14; i <= 14; ++i)
        for (int j = -14; j <= 14; ++j)
            for (int k = -14; k <= 14; ++k) {
                const double d = std::sqrt(double(i * i + j * j + k * k)) * h - r;
                acc.setValue(openvdb::Coord(i, j, k), float(std::min(d, 3 * h)));
            }
    const TriangleMesh m = marchingCubes(*grid, settingsFor(*grid, 0.0f));
    EXPECT_TRUE(isCleanClosedMesh(m));
    EXPECT_NEAR(4.0 / 3.0 * M_PI, enclosedVolume(m), 0.02 * 4.0 / 3.0 * M_PI);
}

TEST(MarchingCubes, FollowsTheGridTransform) {
    analytic::FogSettings fs;
    fs.voxelSize = 0.05;
    auto grid = analytic::makeFogSphere(openvdb::Vec3d(0.0), 0.5, fs);
    const TriangleMesh plain = mesh(*grid);
    // Mirror x and move: the mesh moves with it and stays outward-facing.
    auto mirrored = grid->deepCopy();
    openvdb::math::Mat4d m = openvdb::math::Mat4d::identity();
    m.preScale(openvdb::Vec3d(-0.05, 0.05, 0.05));
    m.postTranslate(openvdb::Vec3d(1.0, 2.0, 3.0));
    mirrored->setTransform(openvdb::math::Transform::createLinearTransform(m));
    const TriangleMesh moved = mesh(*mirrored);
    ASSERT_EQ(plain.points.size(), moved.points.size());
    EXPECT_TRUE(isCleanClosedMesh(moved));
    EXPECT_NEAR(enclosedVolume(plain), enclosedVolume(moved), 1e-6);
    EXPECT_GT(enclosedVolume(moved), 0.0);
    for (std::size_t i = 0; i < plain.points.size(); ++i) {
        EXPECT_NEAR(-plain.points[i][0] + 1.0f, moved.points[i][0], 1e-5f);
        EXPECT_NEAR(plain.points[i][1] + 2.0f, moved.points[i][1], 1e-5f);
        EXPECT_NEAR(-plain.normals[i][0], moved.normals[i][0], 1e-5f);
        EXPECT_NEAR(plain.normals[i][2], moved.normals[i][2], 1e-5f);
    }
}
