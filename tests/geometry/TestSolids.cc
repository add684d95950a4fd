// Box, sphere and cylinder solids: signed distances, closest points and normals against their
// closed forms, and the one inside rule (distance < 0; the surface is outside).
#include <geometry/Solid.h>

#include <gtest/gtest.h>

using namespace sph;
using namespace sph::geometry;

TEST(BoxSolid, DistancesInsideAndOutside) {
    const BoxSolid b(Box{Vec3(0, 0, 0), Vec3(2, 4, 6)});
    EXPECT_FLOAT_EQ(b.signedDistance(Vec3(1, 2, 3)), -1.0f);
    EXPECT_FLOAT_EQ(b.signedDistance(Vec3(3, 2, 3)), 1.0f);
    EXPECT_FLOAT_EQ(b.signedDistance(Vec3(5, 8, 3)), 5.0f); // 3-4-5 from the edge (2, 4)
    EXPECT_FLOAT_EQ(b.signedDistance(Vec3(0, 2, 3)), 0.0f);
    EXPECT_TRUE(b.inside(Vec3(1, 2, 3)));
    EXPECT_FALSE(b.inside(Vec3(0, 2, 3))); // on a face
    EXPECT_FALSE(b.inside(Vec3(2.5f, 2, 3)));
}

TEST(BoxSolid, ClosestPointAndOutwardNormal) {
    const BoxSolid b(Box{Vec3(0, 0, 0), Vec3(2, 4, 6)});
    SurfacePoint s = b.closest(Vec3(1.9f, 2, 3)); // inside, nearest the +x face
    EXPECT_EQ(s.point, Vec3(2, 2, 3));
    EXPECT_EQ(s.normal, Vec3(1, 0, 0));
    EXPECT_FLOAT_EQ(s.distance, -0.1f);
    s = b.closest(Vec3(1, -3, 3)); // outside below
    EXPECT_EQ(s.point, Vec3(1, 0, 3));
    EXPECT_EQ(s.normal, Vec3(0, -1, 0));
    EXPECT_FLOAT_EQ(s.distance, 3.0f);
}

TEST(SphereSolid, DistancesAndNormals) {
    const SphereSolid s(Vec3(1, 1, 1), 0.5f);
    EXPECT_FLOAT_EQ(s.signedDistance(Vec3(1, 1, 1)), -0.5f);
    EXPECT_FLOAT_EQ(s.signedDistance(Vec3(1, 3, 1)), 1.5f);
    const SurfacePoint p = s.closest(Vec3(1, 1, 0));
    EXPECT_EQ(p.point, Vec3(1, 1, 0.5f));
    EXPECT_EQ(p.normal, Vec3(0, 0, -1));
    EXPECT_EQ(s.bounds().min, Vec3::Constant(0.5f));
    EXPECT_EQ(s.bounds().max, Vec3::Constant(1.5f));
}

TEST(CylinderSolid, MantleCapsAndRim) {
    // Axis along y through (0, 1, 0): radius 1, from y = 0 to y = 2.
    const CylinderSolid c(Vec3(0, 1, 0), Vec3(0, 3, 0), 1.0f, 2.0f);
    EXPECT_FLOAT_EQ(c.signedDistance(Vec3(0, 1, 0)), -1.0f);
    EXPECT_FLOAT_EQ(c.signedDistance(Vec3(0, 1.8f, 0)), -0.2f);    // under the top cap
    EXPECT_FLOAT_EQ(c.signedDistance(Vec3(0.9f, 1, 0)), -0.1f);    // inside the mantle
    EXPECT_FLOAT_EQ(c.signedDistance(Vec3(3, 1, 0)), 2.0f);        // beside
    EXPECT_FLOAT_EQ(c.signedDistance(Vec3(0, 5, 0)), 3.0f);        // above
    EXPECT_FLOAT_EQ(c.signedDistance(Vec3(4, 6, 0)), 5.0f);        // from the rim: 3-4-5
    SurfacePoint s = c.closest(Vec3(0.9f, 1, 0));
    EXPECT_TRUE(s.point.isApprox(Vec3(1, 1, 0)));
    EXPECT_TRUE(s.normal.isApprox(Vec3(1, 0, 0)));
    s = c.closest(Vec3(0.2f, -1, 0));
    EXPECT_TRUE(s.point.isApprox(Vec3(0.2f, 0, 0)));
    EXPECT_TRUE(s.normal.isApprox(Vec3(0, -1, 0)));
    const Box b = c.bounds();
    EXPECT_TRUE(b.min.isApprox(Vec3(-1, 0, -1)));
    EXPECT_TRUE(b.max.isApprox(Vec3(1, 2, 1)));
}

TEST(CylinderSolid, TiltedAxisBounds) {
    // Along x: the caps are discs in y-z.
    const CylinderSolid c(Vec3::Zero(), Vec3(1, 0, 0), 0.5f, 4.0f);
    EXPECT_TRUE(c.bounds().min.isApprox(Vec3(-2, -0.5f, -0.5f)));
    EXPECT_TRUE(c.bounds().max.isApprox(Vec3(2, 0.5f, 0.5f)));
    EXPECT_FLOAT_EQ(c.signedDistance(Vec3(1.5f, 0, 0.25f)), -0.25f);
}
