/// Headless renders through EGL of meshes with known geometry, checked against what the camera
/// and the thesis's Phong model predict.

#include "TestMeshes.h"

#include <render/Offscreen.h>
#include <render/Renderer.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>

using namespace sph::render;

namespace {

class OffscreenRender : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        sContext = std::make_unique<OffscreenContext>();
        sRenderer = std::make_unique<Renderer>();
    }
    static void TearDownTestSuite() {
        sRenderer.reset();
        sContext.reset();
    }

    static Image render(const Mesh& mesh, const Camera& camera, const RenderSettings& look,
                        int width, int height, int samples = 0) {
        Framebuffer target(width, height, samples);
        sRenderer->setMesh(mesh);
        sRenderer->setFloor(mesh.bounds);
        target.bind();
        sRenderer->draw(camera, width, height, look);
        return target.read();
    }

    /// A black background, no floor, white light, grey object: values easy to predict.
    static RenderSettings plainLook() {
        RenderSettings look;
        look.background = Eigen::Vector3f::Zero();
        look.floor = false;
        look.color = Eigen::Vector3f::Constant(0.5f);
        look.lightColor = Eigen::Vector3f::Ones();
        return look;
    }

    static std::unique_ptr<OffscreenContext> sContext;
    static std::unique_ptr<Renderer> sRenderer;
};

std::unique_ptr<OffscreenContext> OffscreenRender::sContext;
std::unique_ptr<Renderer> OffscreenRender::sRenderer;

size_t countDifferent(const Image& image, const uint8_t* background) {
    size_t n = 0;
    for (size_t i = 0; i < image.pixels.size(); i += 4) {
        if (image.pixels[i] != background[0] || image.pixels[i + 1] != background[1] ||
            image.pixels[i + 2] != background[2]) {
            ++n;
        }
    }
    return n;
}

/// Mean of channel @a c over a square window around (x, y).
double meanAround(const Image& image, const Eigen::Vector2f& at, int half, int c) {
    double sum = 0.0;
    int n = 0;
    for (int y = int(at.y()) - half; y <= int(at.y()) + half; ++y) {
        for (int x = int(at.x()) - half; x <= int(at.x()) + half; ++x) {
            sum += image.at(x, y)[c];
            ++n;
        }
    }
    return sum / n;
}

} // namespace

TEST_F(OffscreenRender, ContextIsCoreProfile) {
    GLint major = 0, minor = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    EXPECT_GE(major * 10 + minor, 33) << sContext->description();
}

TEST_F(OffscreenRender, SphereIsNotBlankAndCoversItsProjectedDisc) {
    const float r = 1.0f, d = 5.0f;
    const Mesh sphere = test::makeSphere(Eigen::Vector3f::Zero(), r, 192, 96);
    Camera camera;
    camera.azimuth = 0.0f;
    camera.elevation = 0.0f;
    camera.distance = d;
    camera.fovY = 40.0f;
    camera.sceneRadius = r;
    const int size = 400;
    const Image image = render(sphere, camera, plainLook(), size, size);

    const uint8_t black[3] = {0, 0, 0};
    const size_t covered = countDifferent(image, black);
    // The silhouette of a sphere seen from distance d is a disc of angular radius asin(r/d).
    const double pi = 3.14159265358979;
    const double halfFov = 20.0 * pi / 180.0;
    const double radiusPx = std::tan(std::asin(r / d)) / std::tan(halfFov) * (size / 2.0);
    const double expected = pi * radiusPx * radiusPx;
    EXPECT_NEAR(1.0, double(covered) / expected, 0.02)
        << covered << " pixels covered, " << expected << " expected";

    // Centred, and shaded rather than flat: many distinct grey levels.
    double sx = 0, sy = 0;
    std::set<int> levels;
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const uint8_t* p = image.at(x, y);
            if (p[0] || p[1] || p[2]) {
                sx += x + 0.5;
                sy += y + 0.5;
                levels.insert(p[0]);
            }
        }
    }
    EXPECT_NEAR(size / 2.0, sx / double(covered), 1.0);
    EXPECT_NEAR(size / 2.0, sy / double(covered), 1.0);
    EXPECT_GT(levels.size(), 50u);
}

TEST_F(OffscreenRender, PhongTermsMatchTheThesisConstants) {
    // Light from the eye: at the centre of the sphere n = l = v, so the colour is
    // (ambient 0.1 + diffuse 1 + specular 0.5) * 0.5 = 0.8.
    const Mesh sphere = test::makeSphere(Eigen::Vector3f::Zero(), 1.0f, 192, 96);
    Camera camera;
    camera.azimuth = 0.0f;
    camera.elevation = 0.0f;
    camera.distance = 5.0f;
    RenderSettings look = plainLook();
    look.lightDirection = Eigen::Vector3f(0, 0, 1);
    const Image image = render(sphere, camera, look, 200, 200);
    const uint8_t* centre = image.at(100, 100);
    EXPECT_NEAR(0.8 * 255.0, centre[0], 3.0);
    EXPECT_EQ(centre[0], centre[1]);
    EXPECT_EQ(centre[0], centre[2]);
}

TEST_F(OffscreenRender, FaceTurnedToTheLightIsBrighterThanOneTurnedAway) {
    const Mesh box =
        test::makeBox(Eigen::Vector3f(-0.5f, -0.5f, -0.5f), Eigen::Vector3f(0.5f, 0.5f, 0.5f));
    Camera camera;
    camera.azimuth = 45.0f; // sees the +x, +z and +y faces
    camera.elevation = 30.0f;
    camera.distance = 4.0f;
    RenderSettings look = plainLook();
    const Eigen::Vector3f light = Eigen::Vector3f(1.0f, 0.0f, -0.5f).normalized();
    look.lightDirection = light;
    const int size = 300;
    const Image image = render(box, camera, look, size, size);

    const Eigen::Vector2f towards = camera.project(Eigen::Vector3f(0.5f, 0, 0), size, size);
    const Eigen::Vector2f away = camera.project(Eigen::Vector3f(0, 0, 0.5f), size, size);
    const double lit = meanAround(image, towards, 4, 0);
    const double unlit = meanAround(image, away, 4, 0);
    EXPECT_GT(lit, unlit + 50.0);
    // +x: (0.1 + n.l) * 0.5 (the highlight is far away); +z has n.l < 0: ambient only.
    EXPECT_NEAR((0.1 + light.x()) * 0.5 * 255.0, lit, 3.0);
    EXPECT_NEAR(0.1 * 0.5 * 255.0, unlit, 1.5);
}

TEST_F(OffscreenRender, AlphaBlendsOverTheBackground) {
    const Mesh quad = test::makeQuad(10.0f, 0.0f); // fills the view
    Camera camera;
    camera.azimuth = 0.0f;
    camera.elevation = 0.0f;
    camera.distance = 2.0f;
    RenderSettings look = plainLook();
    look.background = Eigen::Vector3f(0.0f, 0.0f, 1.0f);
    look.color = Eigen::Vector3f(1.0f, 0.0f, 0.0f);
    look.lightDirection = Eigen::Vector3f(0, 0, 1);
    look.alpha = 0.5f;
    const Image image = render(quad, camera, look, 64, 64);
    // Lit red (specular included, clamped to 1) half over blue.
    const uint8_t* p = image.at(32, 32);
    EXPECT_NEAR(0.5 * 255.0, p[0], 2.0);
    EXPECT_EQ(0, p[1]);
    EXPECT_NEAR(0.5 * 255.0, p[2], 2.0);
}

TEST_F(OffscreenRender, FloorShowsUnderTheMeshAndWireframeCoversLess) {
    const Mesh sphere = test::makeSphere(Eigen::Vector3f(0, 1, 0), 0.5f, 48, 24);
    Camera camera;
    camera.frame(sphere.bounds, 1.0f);
    RenderSettings look = plainLook();
    const uint8_t black[3] = {0, 0, 0};

    const size_t withoutFloor = countDifferent(render(sphere, camera, look, 128, 128), black);
    look.floor = true;
    const Image floorImage = render(sphere, camera, look, 128, 128);
    const size_t withFloor = countDifferent(floorImage, black);
    EXPECT_GT(withFloor, withoutFloor + 1000);
    // The bottom row lies on the floor, below the sphere.
    EXPECT_GT(floorImage.at(64, 127)[0], 20);

    // A box drawn as lines: its edges and face diagonals, a small part of its filled area.
    const Mesh box =
        test::makeBox(Eigen::Vector3f(-0.5f, 0.5f, -0.5f), Eigen::Vector3f(0.5f, 1.5f, 0.5f));
    look.floor = false;
    const size_t filled = countDifferent(render(box, camera, look, 128, 128), black);
    look.wireframe = true;
    const size_t wire = countDifferent(render(box, camera, look, 128, 128), black);
    EXPECT_GT(wire, 100u);
    EXPECT_LT(wire, filled / 2);
}

TEST_F(OffscreenRender, MultisamplingSoftensEdgesOnly) {
    const Mesh sphere = test::makeSphere(Eigen::Vector3f::Zero(), 1.0f, 96, 48);
    Camera camera;
    camera.azimuth = 0.0f;
    camera.elevation = 0.0f;
    camera.distance = 5.0f;
    RenderSettings look = plainLook();
    look.lightDirection = Eigen::Vector3f(0, 0, 1);
    const Image sharp = render(sphere, camera, look, 128, 128, 0);
    const Image smooth = render(sphere, camera, look, 128, 128, 4);
    EXPECT_NEAR(sharp.at(64, 64)[0], smooth.at(64, 64)[0], 1);
    // Somewhere on the rim a pixel is partly covered: neither background nor surface alone.
    const uint8_t black[3] = {0, 0, 0};
    EXPECT_NE(countDifferent(sharp, black), countDifferent(smooth, black));
}
