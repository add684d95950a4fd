// Box, sphere and cylinder solids: signed distances, closest points and normals against their
// closed forms, and the one inside rule (distance < 0; the surface is outside).
#include <geometry/PosedSolid.h>
#include <geometry/Solid.h>
#include <geometry/TriangleMesh.h>

#include <cmath>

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

// A box carried by a quarter turn about z through (1, 0, 0) and a shift: every answer is the
// body's at the point taken back, with the point and normal carried forward.
TEST(PosedSolid, AnswersAreTheBodysCarriedByThePose) {
    const auto body = std::make_shared<BoxSolid>(Box{Vec3(0, 0, 0), Vec3(2, 1, 1)});
    Pose pose;
    pose.rotation = Eigen::Quaternionf(Eigen::AngleAxisf(float(M_PI / 2), Vec3::UnitZ()));
    pose.pivot = Vec3(1, 0, 0);
    pose.offset = Vec3(0, 0, 3);
    const PosedSolid s(body, pose);
    // The body's x in [0, 2] turns into y in [-1, 1] about x = 1; its y in [0, 1] into x in
    // [0, 1]; z shifts by 3.
    const Box b = s.bounds();
    EXPECT_TRUE(b.min.isApprox(Vec3(0, -1, 3), 1e-6f)) << b.min.transpose();
    EXPECT_TRUE(b.max.isApprox(Vec3(1, 1, 4), 1e-6f)) << b.max.transpose();
    EXPECT_TRUE(s.inside(Vec3(0.5f, 0.5f, 3.5f)));
    EXPECT_FALSE(s.inside(Vec3(0.5f, 0.5f, 0.5f)));
    EXPECT_NEAR(s.signedDistance(Vec3(0.5f, 0.5f, 3.5f)), -0.5f, 1e-6f);
    EXPECT_NEAR(s.signedDistance(Vec3(3, 0, 3.5f)), 2.0f, 1e-6f);
    EXPECT_NEAR(s.bandedDistance(Vec3(3, 0, 3.5f), 0.5f), 0.5f, 1e-6f);
    const SurfacePoint c = s.closest(Vec3(0.5f, 1.5f, 3.5f));
    EXPECT_TRUE(c.point.isApprox(Vec3(0.5f, 1, 3.5f), 1e-6f)) << c.point.transpose();
    EXPECT_TRUE(c.normal.isApprox(Vec3(0, 1, 0), 1e-6f)) << c.normal.transpose();
    EXPECT_NEAR(c.distance, 0.5f, 1e-6f);
}

// Every solid's surface mesh is closed, wound outwards (positive volume) and close to the
// solid: its volume near the analytic one and its vertices on the surface.
TEST(SurfaceMesh, ClosedOutwardAndOnTheSurface) {
    const float pi = float(M_PI);
    struct Case {
        std::shared_ptr<const Solid> solid;
        double volume, tolerance;
    };
    const Case cases[] = {
        {std::make_shared<BoxSolid>(Box{Vec3(0, 1, 2), Vec3(0.5f, 1.2f, 2.3f)}), 0.5 * 0.2 * 0.3,
         1e-6},
        {std::make_shared<SphereSolid>(Vec3(1, 0, 0), 0.5f), 4.0 / 3.0 * pi * 0.125, 0.02},
        {std::make_shared<CylinderSolid>(Vec3(0, 0, 0), Vec3(1, 1, 0), 0.2f, 0.6f),
         pi * 0.04 * 0.6, 0.02},
    };
    for (const Case& c : cases) {
        const TriangleMesh m = c.solid->surfaceMesh(0.05f);
        EXPECT_TRUE(analyse(m).closed());
        EXPECT_TRUE(analyse(m).consistentlyOriented());
        EXPECT_NEAR(signedVolume(m), c.volume, c.tolerance * c.volume);
        for (const Vec3& v : m.vertices)
            EXPECT_NEAR(c.solid->signedDistance(v), 0.0f, 2e-6f);
        // A posed solid's mesh is the body's, carried along.
        Pose pose;
        pose.rotation = Eigen::Quaternionf(Eigen::AngleAxisf(0.7f, Vec3(1, 2, 3).normalized()));
        pose.offset = Vec3(0.3f, -0.2f, 0.1f);
        const TriangleMesh moved = PosedSolid(c.solid, pose).surfaceMesh(0.05f);
        ASSERT_EQ(moved.vertices.size(), m.vertices.size());
        EXPECT_NEAR(signedVolume(moved), signedVolume(m), 1e-5 * c.volume);
        // Within a few float roundings: the library and this test are compiled with different
        // optimisation (tests/CMakeLists.txt), so the same inline pose may round differently.
        for (std::size_t k = 0; k < m.vertices.size(); ++k)
            EXPECT_LT((moved.vertices[k] - pose.apply(m.vertices[k])).norm(),
                      1e-6f * (1.0f + m.vertices[k].norm()))
                << k;
    }
    // Finer edges, finer sphere and cylinder.
    EXPECT_GT(SphereSolid(Vec3::Zero(), 1).surfaceMesh(0.02f).triangles.size(),
              SphereSolid(Vec3::Zero(), 1).surfaceMesh(0.2f).triangles.size());
}
