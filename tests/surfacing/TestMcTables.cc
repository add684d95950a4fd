// The generated tables against the rules they were generated from.
#include <surfacing/McTables.h>

#include <gtest/gtest.h>

#include <map>
#include <utility>

namespace mc = sph::surfacing::mc;

TEST(McTables, EdgeTableMarksExactlyTheEdgesWithOneInsideCorner) {
    for (int cube = 0; cube < 256; ++cube) {
        int expected = 0;
        for (int e = 0; e < 12; ++e) {
            const bool a = (cube >> mc::kEdgeCorners[e][0]) & 1;
            const bool b = (cube >> mc::kEdgeCorners[e][1]) & 1;
            if (a != b)
                expected |= 1 << e;
        }
        EXPECT_EQ(expected, mc::kEdgeTable[cube]) << "case " << cube;
    }
}

TEST(McTables, TrianglesUseEveryCrossedEdgeAndNoOther) {
    for (int cube = 0; cube < 256; ++cube) {
        int used = 0;
        for (int t = 0; t < 16 && mc::kTriTable[cube][t] >= 0; ++t) {
            used |= 1 << mc::kTriTable[cube][t];
        }
        EXPECT_EQ(mc::kEdgeTable[cube], used) << "case " << cube;
        EXPECT_EQ(-1, mc::kTriTable[cube][3 * mc::triangleCount(cube)]) << "case " << cube;
    }
    EXPECT_EQ(0, mc::triangleCount(0));
    EXPECT_EQ(0, mc::triangleCount(255));
    EXPECT_EQ(1, mc::triangleCount(1));
    EXPECT_EQ(2, mc::triangleCount(3));
    // Four separated inside corners (0, 2, 5, 7): four corner triangles.
    EXPECT_EQ(4, mc::triangleCount(0xa5));
}

TEST(McTables, EdgeStartsAgreeWithCorners) {
    for (int e = 0; e < 12; ++e) {
        const int* a = mc::kCornerOffset[mc::kEdgeCorners[e][0]];
        const int* b = mc::kCornerOffset[mc::kEdgeCorners[e][1]];
        int axis = -1, diff = 0;
        for (int d = 0; d < 3; ++d) {
            if (a[d] != b[d]) {
                axis = d;
                ++diff;
            }
            EXPECT_EQ(std::min(a[d], b[d]), mc::kEdgeStart[e][d]) << "edge " << e;
        }
        EXPECT_EQ(1, diff);
        EXPECT_EQ(axis, mc::kEdgeStart[e][3]);
    }
}

// Within one cell every triangle edge is used once per direction; an edge without its reverse
// (the patch's boundary) joins two crossing points on one face of the cube, and an interior
// edge never does.
TEST(McTables, EachCaseIsADiscWithItsBoundaryOnTheCubeFaces) {
    auto faceOf = [](int e) {
        int faces = 0; // bit per face plane the edge lies in: x0 x1 y0 y1 z0 z1
        const int* s = mc::kEdgeStart[e];
        for (int d = 0; d < 3; ++d) {
            if (d == s[3])
                continue;
            faces |= 1 << (2 * d + s[d]);
        }
        return faces;
    };
    for (int cube = 1; cube < 255; ++cube) {
        std::map<std::pair<int, int>, int> directed;
        for (int t = 0; t < 15 && mc::kTriTable[cube][t] >= 0; t += 3) {
            for (int c = 0; c < 3; ++c) {
                ++directed[{mc::kTriTable[cube][t + c], mc::kTriTable[cube][t + (c + 1) % 3]}];
            }
        }
        for (const auto& [edge, count] : directed) {
            EXPECT_EQ(1, count) << "case " << cube;
            const bool onFace = (faceOf(edge.first) & faceOf(edge.second)) != 0;
            const bool hasReverse = directed.count({edge.second, edge.first}) > 0;
            EXPECT_TRUE(onFace || hasReverse)
                << "case " << cube << " edge " << edge.first << "-" << edge.second;
            // An interior edge lying in a face could be used by the neighbour cell too.
            EXPECT_FALSE(onFace && hasReverse)
                << "case " << cube << " edge " << edge.first << "-" << edge.second;
        }
    }
}
