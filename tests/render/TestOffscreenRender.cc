/// Headless renders through EGL of meshes with known geometry, checked against what the camera
/// and the thesis's Phong model predict.

#include "TestMeshes.h"

#include <render/Errors.h>
#include <render/Offscreen.h>
#include <render/Renderer.h>

#include <gtest/gtest.h>

#include <algorithm>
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

    /// render() with @a obstacles drawn beside @a mesh (the renderer has none afterwards).
    static Image renderWithObstacles(const Mesh& mesh, const Mesh& obstacles, const Camera& camera,
                                     const RenderSettings& look, int width, int height) {
        sRenderer->setObstacles(obstacles);
        const Image image = render(mesh, camera, look, width, height);
        sRenderer->setObstacles(Mesh());
        return image;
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

namespace {

/// A pixel of a lit surface of colour (4, 2, 1) x k under white light: R = 2 G = 4 B, to the
/// rounding of 8 bits (ambient light alone gives R = 15 to the colour (0.6, 0.3, 0.15)).
bool hasObstacleHue(const uint8_t* p) {
    return p[0] >= 10 && std::abs(2.0 * p[1] - p[0]) <= 2.0 && std::abs(4.0 * p[2] - p[0]) <= 4.0;
}

/// The thesis's Phong factor (0.1 + max(n.l, 0) + 0.5 (v.r)^32, white light) of the point of
/// the sphere (@a centre, @a r) seen through the middle of pixel (@a x, @a y) of a square
/// picture of @a size pixels, lit from @a light.
double phongOnSphere(const Camera& camera, int size, int x, int y, const Eigen::Vector3f& centre,
                     float r, const Eigen::Vector3f& light) {
    const Eigen::Matrix4f view = camera.view();
    const Eigen::Vector3d s = view.block<1, 3>(0, 0).transpose().cast<double>();
    const Eigen::Vector3d u = view.block<1, 3>(1, 0).transpose().cast<double>();
    const Eigen::Vector3d f = -view.block<1, 3>(2, 0).transpose().cast<double>();
    const double t = std::tan(camera.fovY * 3.14159265358979 / 360.0);
    const double nx = (x + 0.5) / size * 2.0 - 1.0, ny = 1.0 - (y + 0.5) / size * 2.0;
    const Eigen::Vector3d dir = (f + nx * t * s + ny * t * u).normalized();
    const Eigen::Vector3d eye = camera.eye().cast<double>(), o = eye - centre.cast<double>();
    const double b = o.dot(dir), c = o.squaredNorm() - double(r) * r;
    const Eigen::Vector3d hit = eye + (-b - std::sqrt(b * b - c)) * dir;
    const Eigen::Vector3d n = (hit - centre.cast<double>()).normalized();
    const Eigen::Vector3d l = light.cast<double>().normalized(), v = -dir;
    const double diffuse = std::max(n.dot(l), 0.0);
    const Eigen::Vector3d reflected = -l + 2.0 * n.dot(l) * n;
    const double specular =
        diffuse > 0.0 ? 0.5 * std::pow(std::max(v.dot(reflected), 0.0), 32.0) : 0.0;
    return 0.1 + diffuse + specular;
}

} // namespace

TEST_F(OffscreenRender, ObstaclesAreDrawnInTheirOwnColourWhereTheCameraProjectsThem) {
    // Water: a box on the left; the obstacle: a sphere on the right, both in front of the eye.
    const Mesh water =
        test::makeBox(Eigen::Vector3f(-1.6f, -0.5f, -0.5f), Eigen::Vector3f(-0.6f, 0.5f, 0.5f));
    const Eigen::Vector3f centre(1.0f, 0.0f, 0.0f);
    const float r = 0.5f;
    const Mesh sphere = test::makeSphere(centre, r, 192, 96);
    Camera camera;
    camera.azimuth = 0.0f;
    camera.elevation = 0.0f;
    camera.distance = 6.0f;
    camera.sceneRadius = 2.0f;
    RenderSettings look = plainLook();
    look.color = Eigen::Vector3f(0.2f, 0.45f, 0.85f);
    look.obstacleColor = Eigen::Vector3f(0.6f, 0.3f, 0.15f); // lit at most 1.6x: never clamped
    look.lightDirection = Eigen::Vector3f(0, 0, 1);
    const int size = 400;
    const Image image = renderWithObstacles(water, sphere, camera, look, size, size);

    // Where the sphere projects. Seen at angle alpha off the optical axis, a sphere of angular
    // radius beta (sin beta = r / d, d from the eye to its centre) has for outline an ellipse
    // centred at f sin(alpha) cos(alpha) / k from the picture's centre, semi-axes
    // f sin(beta) cos(beta) / k along that direction and f sin(beta) / sqrt(k) across it, with
    // k = cos^2(alpha) - sin^2(beta) and f the focal length in pixels. Here it is off along +x.
    const double pi = 3.14159265358979;
    const double f = size / 2.0 / std::tan(20.0 * pi / 180.0);
    const Eigen::Vector3d toCentre = (centre - camera.eye()).cast<double>();
    const double d = toCentre.norm();
    const double cosAlpha = toCentre.z() / -d, sinAlpha = toCentre.x() / d;
    const double sinBeta = r / d, cosBeta = std::sqrt(1.0 - sinBeta * sinBeta);
    const double k = cosAlpha * cosAlpha - sinBeta * sinBeta;
    const Eigen::Vector2d ellipse(size / 2.0 + f * sinAlpha * cosAlpha / k, size / 2.0);
    const double a = f * sinBeta * cosBeta / k, b = f * sinBeta / std::sqrt(k);
    const Eigen::Vector2f at = camera.project(centre, size, size);
    EXPECT_NEAR(size / 2.0 + f * sinAlpha / cosAlpha, at.x(), 0.01); // tan(alpha), as projected
    size_t obstacle = 0, inner = 0, innerObstacle = 0, outerObstacle = 0;
    double sx = 0, sy = 0;
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const uint8_t* p = image.at(x, y);
            const double ex = (x + 0.5 - ellipse.x()) / a, ey = (y + 0.5 - ellipse.y()) / b;
            const double rho = std::sqrt(ex * ex + ey * ey);
            const bool hue = hasObstacleHue(p);
            if (hue) {
                ++obstacle;
                sx += x + 0.5;
                sy += y + 0.5;
            }
            if (rho < 0.98) {
                ++inner;
                innerObstacle += hue;
            } else if (rho > 1.02) {
                outerObstacle += hue;
            }
        }
    }
    EXPECT_EQ(inner, innerObstacle) << "pixels inside the projected sphere without its hue";
    EXPECT_EQ(0u, outerObstacle) << "pixels of the obstacle's hue outside the projected sphere";
    EXPECT_NEAR(1.0, double(obstacle) / (pi * a * b), 0.005)
        << obstacle << " pixels of the obstacle's hue, " << pi * a * b << " expected";
    EXPECT_NEAR(ellipse.x(), sx / double(obstacle), 0.1);
    EXPECT_NEAR(ellipse.y(), sy / double(obstacle), 0.1);
    // Shaded by the Phong model in the obstacle's colour, as computed for the point of the
    // sphere seen through the pixel.
    const int px = int(at.x()), py = int(at.y());
    const double lit = phongOnSphere(camera, size, px, py, centre, r, *look.lightDirection);
    EXPECT_NEAR(lit * 0.6 * 255.0, image.at(px, py)[0], 2.0);
    EXPECT_NEAR(lit * 0.3 * 255.0, image.at(px, py)[1], 2.0);
    EXPECT_NEAR(lit * 0.15 * 255.0, image.at(px, py)[2], 2.0);

    // The water keeps its colour: blue over green over red in the middle of its front face.
    const Eigen::Vector2f waterAt = camera.project(Eigen::Vector3f(-1.1f, 0.0f, 0.5f), size, size);
    const uint8_t* w = image.at(int(waterAt.x()), int(waterAt.y()));
    EXPECT_GT(w[2], w[1]);
    EXPECT_GT(w[1], w[0]);
    EXPECT_FALSE(hasObstacleHue(w));

    // The default obstacle colour is a neutral grey: every obstacle pixel has R = G = B.
    look.obstacleColor = RenderSettings().obstacleColor;
    const Image grey = renderWithObstacles(water, sphere, camera, look, size, size);
    const uint8_t* g = grey.at(int(at.x()), int(at.y()));
    EXPECT_GT(g[0], 100);
    EXPECT_EQ(g[0], g[1]);
    EXPECT_EQ(g[0], g[2]);
    size_t greyPixels = 0;
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const uint8_t* p = grey.at(x, y);
            const double ex = (x + 0.5 - ellipse.x()) / a, ey = (y + 0.5 - ellipse.y()) / b;
            if (ex * ex + ey * ey < 0.98 * 0.98)
                greyPixels += p[0] > 0 && p[0] == p[1] && p[0] == p[2];
        }
    }
    EXPECT_EQ(inner, greyPixels);
}

TEST_F(OffscreenRender, ObstaclesAreOpaqueAndSeeThroughWaterBlendsOverThem) {
    // Water (red, alpha 0.5) at z = 0.5 in front of an obstacle wall (blue) at z = 0; both fill
    // the view and face the light and the eye: lit 1.6 x their colour.
    Camera camera;
    camera.azimuth = 0.0f;
    camera.elevation = 0.0f;
    camera.distance = 2.0f;
    RenderSettings look = plainLook();
    look.color = Eigen::Vector3f(1.0f, 0.0f, 0.0f);
    look.obstacleColor = Eigen::Vector3f(0.0f, 0.0f, 0.5f);
    look.lightDirection = Eigen::Vector3f(0, 0, 1);
    look.alpha = 0.5f;
    const Image image = renderWithObstacles(test::makeQuad(10.0f, 0.5f),
                                            test::makeQuad(10.0f, 0.0f), camera, look, 64, 64);
    const uint8_t* p = image.at(32, 32);
    EXPECT_NEAR(0.5 * 255.0, p[0], 2.0); // half of the clamped red
    EXPECT_EQ(0, p[1]);
    EXPECT_NEAR(0.5 * 0.8 * 255.0, p[2], 2.0); // half of the obstacle's 0.8, no background
    // Without the water the obstacle alone, opaque whatever the water's alpha.
    const Image alone =
        renderWithObstacles(Mesh(), test::makeQuad(10.0f, 0.0f), camera, look, 64, 64);
    EXPECT_EQ(0, alone.at(32, 32)[0]);
    EXPECT_NEAR(0.8 * 255.0, alone.at(32, 32)[2], 1.0);
}

TEST_F(OffscreenRender, WaterLookReflectsTheSkyAtGrazingAnglesByFresnel) {
    // A grey sphere lit from above, seen from +z. At a point of the sphere with normal n (its
    // position), seen along v: F = 0.02 + 0.98 (1 - n.v)^5 (Schlick, water), the colour is
    // (1 - F) body + F sky(reflect(-v, n)), body = colour (0.25 + 0.55 n.l), the sky pale at
    // the horizon (0.80, 0.86, 0.92) and (0.22, 0.42, 0.78) overhead, mixed by sqrt(y).
    const Mesh sphere = test::makeSphere(Eigen::Vector3f::Zero(), 1.0f, 384, 192);
    Camera camera;
    camera.azimuth = 0.0f;
    camera.elevation = 0.0f;
    camera.distance = 5.0f;
    RenderSettings look = plainLook();
    const Eigen::Vector3f light(0, 1, 0);
    look.lightDirection = light;
    look.water = true;
    const Image water = render(sphere, camera, look, 400, 400);
    look.water = false;
    const Image phong = render(sphere, camera, look, 400, 400);
    auto expected = [&](const Eigen::Vector3f& n, int c) {
        const Eigen::Vector3f v = (camera.eye() - n).normalized();
        const double f = 0.02 + 0.98 * std::pow(1.0 - double(n.dot(v)), 5.0);
        const Eigen::Vector3f r = -v + 2.0f * n.dot(v) * n;
        const Eigen::Vector3f horizon(0.80f, 0.86f, 0.92f), zenith(0.22f, 0.42f, 0.78f);
        const double sky = horizon[c] + (zenith[c] - horizon[c]) * std::sqrt(std::max(r.y(), 0.0f));
        const double body = 0.5 * (0.25 + 0.55 * std::max(n.dot(light), 0.0f));
        return ((1 - f) * body + f * sky) * 255.0;
    };
    auto at = [](float longitude, float latitude) {
        return Eigen::Vector3f(-std::sin(longitude) * std::cos(latitude), std::sin(latitude),
                               std::cos(longitude) * std::cos(latitude));
    };
    // Facing the camera (F about F0) and at 65 degrees around (F = 0.2), 15 degrees up.
    const Eigen::Vector3f facing = at(0.05f, 0.26f), grazing = at(1.13f, 0.26f);
    for (int c : {0, 2}) {
        EXPECT_NEAR(expected(facing, c), meanAround(water, camera.project(facing, 400, 400), 0, c), 4.0);
        EXPECT_NEAR(expected(grazing, c), meanAround(water, camera.project(grazing, 400, 400), 0, c), 5.0);
    }
    // Phong at the grazing point: (0.1 + n.l + its highlight) * 0.5, far darker.
    const double grazingWater = meanAround(water, camera.project(grazing, 400, 400), 0, 2);
    const double grazingPhong = meanAround(phong, camera.project(grazing, 400, 400), 0, 2);
    EXPECT_GT(grazingWater, grazingPhong + 20.0);
    EXPECT_GT(grazingWater, meanAround(water, camera.project(facing, 400, 400), 0, 2) + 20.0);
}

TEST_F(OffscreenRender, WhitewaterIsDrawnAsLitDiscsOfItsRadiusBehindWhatIsInFront) {
    // Spray at (-1, 0, 0) and a bubble at (1, 0, 0), radius 0.1, seen from 5 along +z with a
    // 40 degree field of view: discs of 0.1 x 400 / (2 tan 20 deg) / 5 = 11 pixels radius,
    // lit from the camera: white spray (0.96, 0.97, 1), pale blue bubble (0.78, 0.88, 1).
    Camera camera;
    camera.azimuth = 0.0f;
    camera.elevation = 0.0f;
    camera.distance = 5.0f;
    camera.target = Eigen::Vector3f::Zero();
    RenderSettings look = plainLook();
    look.lightDirection = Eigen::Vector3f(0, 0, 1);
    sRenderer->setWhitewater({-1, 0, 0, 1, 0, 0}, {0, 2}, 0.1f);
    const Image image = render(Mesh(), camera, look, 400, 400);
    const Eigen::Vector2f spray = camera.project(Eigen::Vector3f(-1, 0, 0), 400, 400);
    const Eigen::Vector2f bubble = camera.project(Eigen::Vector3f(1, 0, 0), 400, 400);
    EXPECT_NEAR(0.96 * 255, meanAround(image, spray, 1, 0), 4.0);
    EXPECT_NEAR(1.00 * 255, meanAround(image, spray, 1, 2), 4.0);
    EXPECT_NEAR(0.78 * 255, meanAround(image, bubble, 1, 0), 4.0);
    EXPECT_NEAR(1.00 * 255, meanAround(image, bubble, 1, 2), 4.0);
    // The disc's width along its row.
    const double want = 2.0 * 0.1 * 400.0 / (2.0 * std::tan(20.0 * 3.14159265358979 / 180.0)) / 5.0;
    int lit = 0;
    for (int x = 0; x < 400; ++x)
        lit += image.at(x, int(std::lround(spray.y())))[0] > 40;
    EXPECT_NEAR(want, double(lit) / 2.0, 2.0) << "both discs on one row";
    // An opaque quad between them and the camera hides them; without particles, nothing.
    sRenderer->setWhitewater({-1, 0, 0, 1, 0, 0}, {0, 2}, 0.1f);
    const Image hidden = render(test::makeQuad(10.0f, 1.0f), camera, look, 400, 400);
    sRenderer->setWhitewater({}, {}, 0.1f);
    const Image quad = render(test::makeQuad(10.0f, 1.0f), camera, look, 400, 400);
    for (int c = 0; c < 3; ++c)
        EXPECT_EQ(meanAround(quad, spray, 1, c), meanAround(hidden, spray, 1, c)) << c;
    const Image none = render(Mesh(), camera, look, 400, 400);
    EXPECT_EQ(0, none.at(int(spray.x()), int(spray.y()))[0]);
    EXPECT_THROW(sRenderer->setWhitewater({0, 0, 0}, {}, 0.1f), GlError);
}
