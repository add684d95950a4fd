#include <render/Camera.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace sph::render;

TEST(Camera, EyeFollowsAzimuthAndElevation) {
    Camera camera;
    camera.target = Eigen::Vector3f(1, 2, 3);
    camera.distance = 2.0f;
    camera.azimuth = 0.0f;
    camera.elevation = 0.0f;
    EXPECT_TRUE(camera.eye().isApprox(Eigen::Vector3f(1, 2, 5), 1e-6f));
    camera.azimuth = 90.0f;
    EXPECT_TRUE(camera.eye().isApprox(Eigen::Vector3f(3, 2, 3), 1e-6f));
    camera.elevation = 30.0f;
    EXPECT_NEAR(2.0f + 1.0f, camera.eye().y(), 1e-5f); // 2 * sin(30 deg) above the target
}

TEST(Camera, LookAtInvertsEye) {
    Camera camera;
    camera.lookAt(Eigen::Vector3f(4, 3, -2), Eigen::Vector3f(1, 1, 1));
    EXPECT_TRUE(camera.eye().isApprox(Eigen::Vector3f(4, 3, -2), 1e-5f));
    EXPECT_TRUE(camera.target.isApprox(Eigen::Vector3f(1, 1, 1)));
}

TEST(Camera, TargetProjectsToTheCentreAndUpIsUp) {
    Camera camera;
    camera.target = Eigen::Vector3f(0.5f, -1.0f, 2.0f);
    camera.azimuth = 37.0f;
    camera.elevation = 20.0f;
    const Eigen::Vector2f c = camera.project(camera.target, 640, 480);
    EXPECT_NEAR(320.0f, c.x(), 1e-3f);
    EXPECT_NEAR(240.0f, c.y(), 1e-3f);
    const Eigen::Vector2f above =
        camera.project(camera.target + Eigen::Vector3f(0, 0.1f, 0), 640, 480);
    EXPECT_LT(above.y(), c.y()); // image y grows downwards
}

TEST(Camera, FrameFitsEveryCornerOfTheBounds) {
    Bounds bounds;
    bounds.add(Eigen::Vector3f(-1, 0, -0.5f));
    bounds.add(Eigen::Vector3f(3, 1, 0.5f));
    for (const float aspect : {0.5f, 1.0f, 16.0f / 9.0f}) {
        Camera camera;
        camera.frame(bounds, aspect);
        const int height = 400, width = int(aspect * float(height));
        float lowest = 1e9f, highest = -1e9f;
        for (int k = 0; k < 8; ++k) {
            const Eigen::Vector3f corner((k & 1) ? 3 : -1, (k & 2) ? 1 : 0, (k & 4) ? 0.5f : -0.5f);
            const Eigen::Vector2f p = camera.project(corner, width, height);
            EXPECT_GE(p.x(), 0.0f);
            EXPECT_LE(p.x(), float(width));
            EXPECT_GE(p.y(), 0.0f);
            EXPECT_LE(p.y(), float(height));
            lowest = std::min(lowest, std::min(p.x() / float(width), p.y() / float(height)));
            highest = std::max(highest, std::max(p.x() / float(width), p.y() / float(height)));
        }
        // Framed, not lost in the distance: the box spans a good part of the picture.
        EXPECT_GT(highest - lowest, 0.4f);
    }
}

TEST(Camera, OrbitKeepsElevationOffThePoles) {
    Camera camera;
    camera.orbit(0.0f, 500.0f);
    EXPECT_FLOAT_EQ(89.0f, camera.elevation);
    camera.orbit(0.0f, -1000.0f);
    EXPECT_FLOAT_EQ(-89.0f, camera.elevation);
}
