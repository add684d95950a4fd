// Triangle meshes: measures, topology, welding and orientation on hand-built meshes with
// exact answers.
#include "Meshes.h"

#include <geometry/Solid.h>

#include <gtest/gtest.h>

using namespace sph;
using namespace sph::geometry;
using sph::geometry::test::cube;
using sph::geometry::test::unshared;

TEST(TriangleMesh, CubeMeasures) {
    const TriangleMesh m = cube(Vec3(1, 2, 3), Vec3(2, 4, 6));
    EXPECT_DOUBLE_EQ(surfaceArea(m), 2 * (2 + 3 + 6));
    EXPECT_DOUBLE_EQ(signedVolume(m), 6.0);
    const Box b = bounds(m);
    EXPECT_EQ(b.min, Vec3(1, 2, 3));
    EXPECT_EQ(b.max, Vec3(2, 4, 6));
}

TEST(TriangleMesh, ClosedCubeTopology) {
    const MeshTopology t = analyse(cube());
    EXPECT_EQ(t.edges, 18u);
    EXPECT_EQ(t.boundaryEdges, 0u);
    EXPECT_EQ(t.nonManifoldEdges, 0u);
    EXPECT_EQ(t.flippedEdges, 0u);
    EXPECT_TRUE(t.closed());
    EXPECT_TRUE(t.consistentlyOriented());
}

TEST(TriangleMesh, DuplicatedVerticesAreWelded) {
    const TriangleMesh soup = unshared(cube());
    ASSERT_EQ(soup.vertices.size(), 36u);
    EXPECT_TRUE(analyse(soup).closed());
    const TriangleMesh w = welded(soup);
    EXPECT_EQ(w.vertices.size(), 8u);
    EXPECT_EQ(w.triangles.size(), 12u);
}

TEST(TriangleMesh, AHoleAndAFlippedFaceAreCounted) {
    TriangleMesh m = cube();
    m.triangles.pop_back();
    MeshTopology t = analyse(m);
    EXPECT_EQ(t.boundaryEdges, 3u);
    EXPECT_FALSE(t.closed());
    m = cube();
    std::swap(m.triangles[0][1], m.triangles[0][2]);
    t = analyse(m);
    EXPECT_TRUE(t.closed());
    EXPECT_EQ(t.flippedEdges, 3u);
}

TEST(TriangleMesh, OrientedTurnsMixedAndInvertedFacesOutward) {
    TriangleMesh mixed = cube();
    for (std::size_t t = 0; t < mixed.triangles.size(); t += 3)
        std::swap(mixed.triangles[t][1], mixed.triangles[t][2]);
    std::size_t flipped = 0;
    TriangleMesh o = oriented(mixed, &flipped);
    EXPECT_EQ(flipped, 4u);
    EXPECT_DOUBLE_EQ(signedVolume(o), 1.0);
    EXPECT_TRUE(analyse(o).consistentlyOriented());

    TriangleMesh inverted = cube();
    for (Triangle& t : inverted.triangles)
        std::swap(t[1], t[2]);
    EXPECT_DOUBLE_EQ(signedVolume(inverted), -1.0);
    o = oriented(inverted, &flipped);
    EXPECT_EQ(flipped, 12u);
    EXPECT_DOUBLE_EQ(signedVolume(o), 1.0);
}

TEST(TriangleMesh, DegenerateTrianglesAreDroppedByWelding) {
    TriangleMesh m = cube();
    m.vertices.push_back(m.vertices[0]); // a copy of vertex 0
    m.triangles.push_back({0, 8, 1});    // zero area once welded
    EXPECT_EQ(analyse(m).degenerateTriangles, 1u);
    EXPECT_EQ(welded(m).triangles.size(), 12u);
}

// Drawing normals: a box's corners split into one vertex per face (normals along the axes), a
// sphere stays one vertex per position with nearly radial normals.
TEST(TriangleMesh, CreaseNormalsSplitEdgesAndSmoothCurves) {
    const TriangleMesh box = BoxSolid(Box{Vec3(0, 0, 0), Vec3(1, 2, 3)}).surfaceMesh(1.0f);
    const TriangleMesh drawn = withCreaseNormals(box);
    EXPECT_EQ(drawn.vertices.size(), 24u);
    ASSERT_EQ(drawn.normals.size(), drawn.vertices.size());
    EXPECT_EQ(drawn.triangles.size(), 12u);
    for (const Triangle& t : drawn.triangles) {
        const Vec3 face = (drawn.vertices[t[1]] - drawn.vertices[t[0]])
                              .cross(drawn.vertices[t[2]] - drawn.vertices[t[0]])
                              .normalized();
        for (std::uint32_t v : t)
            EXPECT_TRUE(drawn.normals[v].isApprox(face, 1e-6f)) << drawn.normals[v].transpose();
    }
    const TriangleMesh ball = icosphere(3, Vec3(1, 0, 0), 2.0f);
    const TriangleMesh smooth = withCreaseNormals(ball);
    EXPECT_EQ(smooth.vertices.size(), ball.vertices.size());
    for (std::size_t v = 0; v < smooth.vertices.size(); ++v)
        EXPECT_GT(smooth.normals[v].dot((smooth.vertices[v] - Vec3(1, 0, 0)).normalized()), 0.999f);
    EXPECT_NEAR(signedVolume(smooth), signedVolume(ball), 1e-9);
}
