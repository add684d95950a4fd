// Cylinders and meshes in the solver: a fluid block fills their inside (the lattice volume
// against the analytic one), obstacles of them get boundary shells and keep particles out,
// and mesh shapes are read from files by the scene reader, placed by their transform, with a
// warning for an open or inside-out mesh.
#include "solver/Sampling.h"
#include "solver/SceneReader.h"
#include "solver/Simulation.h"

#include "Vessels.h"

#include <Files.h>
#include <geometry/MeshSolid.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

using namespace sph;
using sph::test::cup;
namespace fs = std::filesystem;

namespace {

constexpr double kPiD = 3.14159265358979323846;

Scene emptyScene(float d) {
    Scene s;
    s.particleSpacing = d;
    s.container = {Vec3::Zero(), Vec3::Ones()};
    s.fluid.initialPressure = InitialPressure::Zero;
    s.gravity = Vec3::Zero();
    return s;
}

double latticeVolume(const Scene& s) {
    return double(sampleFluid(s).size()) * std::pow(double(s.particleSpacing), 3);
}

void writeText(const fs::path& p, const std::string& text) {
    std::ofstream(p) << text;
}

} // namespace

TEST(Shapes, AClosedMeshBlockHoldsItsVolume) {
    Scene s = emptyScene(0.02f);
    FluidBlock b;
    b.shape.kind = Shape::Kind::Mesh;
    const geometry::TriangleMesh mesh = geometry::icosphere(3, Vec3(0.5f, 0.5f, 0.5f), 0.3f);
    b.shape.solid = std::make_shared<geometry::MeshSolid>(mesh);
    s.fluidBlocks.push_back(b);
    const double exact = geometry::signedVolume(mesh);
    EXPECT_NEAR(latticeVolume(s) / exact, 1.0, 0.02);
}

TEST(Shapes, ACylinderBlockHoldsItsVolume) {
    Scene s = emptyScene(0.02f);
    FluidBlock b;
    b.shape.kind = Shape::Kind::Cylinder;
    b.shape.center = Vec3(0.5f, 0.4f, 0.5f);
    b.shape.axis = Vec3(1, 1, 0).normalized();
    b.shape.radius = 0.2f;
    b.shape.height = 0.5f;
    s.fluidBlocks.push_back(b);
    EXPECT_NEAR(latticeVolume(s) / (kPiD * 0.2 * 0.2 * 0.5), 1.0, 0.02);
}

TEST(Shapes, AMeshObstacleGetsAShellAndCutsTheFluid) {
    Scene s = emptyScene(0.02f);
    FluidBlock b;
    b.shape.box = {Vec3::Zero(), Vec3::Ones()};
    s.fluidBlocks.push_back(b);
    Shape o;
    o.kind = Shape::Kind::Mesh;
    o.solid = std::make_shared<geometry::MeshSolid>(geometry::icosphere(3, Vec3(0.5f, 0.5f, 0.5f), 0.25f));
    s.obstacles.push_back(o);
    const float half = 0.499f * s.particleSpacing;
    for (const Vec3& x : sampleFluid(s))
        ASSERT_GE(o.solid->signedDistance(x), half) << x.transpose();
    const float depth = boundaryLayers(s) * s.particleSpacing;
    std::size_t shell = 0;
    for (const Vec3& x : sampleBoundary(s)) {
        if ((x.array() < 0).any() || (x.array() > 1).any()) continue; // container walls
        const float sd = o.solid->signedDistance(x);
        EXPECT_LT(sd, 0.0f);
        EXPECT_GE(sd, -depth);
        ++shell;
    }
    // The shell's lattice volume against the analytic shell between r - depth and r.
    const double r = 0.25, inner = r - depth;
    const double expected = 4.0 / 3.0 * kPiD * (r * r * r - inner * inner * inner);
    EXPECT_NEAR(shell * std::pow(0.02, 3) / expected, 1.0, 0.1);
}

TEST(Shapes, TheReaderPlacesAMeshFileAndWarnsOfAnOpenOne) {
    const fs::path dir = sph::test::scratchDir("shapes_reader");
    // A unit cube from -0.5 to 0.5, its -z face missing (an open box).
    writeText(dir / "cube.obj", "v -0.5 -0.5 -0.5\nv 0.5 -0.5 -0.5\nv -0.5 0.5 -0.5\nv 0.5 0.5 -0.5\n"
                                "v -0.5 -0.5 0.5\nv 0.5 -0.5 0.5\nv -0.5 0.5 0.5\nv 0.5 0.5 0.5\n"
                                "f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\nf 5 6 8 7\n");
    writeText(dir / "scene.json", R"({
      "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
      "fluidBlocks": [{"shape": "box", "min": [0, 0.6, 0], "max": [1, 1, 1]}],
      "obstacles": [{"shape": "mesh", "file": "cube.obj",
                     "transform": {"scale": [0.4, 0.2, 0.4], "rotate": {"axis": [0, 1, 0], "degrees": 90},
                                   "translate": [0.5, 0.2, 0.5]}}]
    })");
    const Scene s = readScene((dir / "scene.json").string());
    ASSERT_EQ(s.obstacles.size(), 1u);
    const Box b = s.obstacles[0].solid->bounds();
    EXPECT_TRUE(b.min.isApprox(Vec3(0.3f, 0.1f, 0.3f), 1e-5f)) << b.min.transpose();
    EXPECT_TRUE(b.max.isApprox(Vec3(0.7f, 0.3f, 0.7f), 1e-5f)) << b.max.transpose();
    EXPECT_TRUE(s.obstacles[0].solid->inside(Vec3(0.5f, 0.2f, 0.5f)));
    EXPECT_FALSE(s.obstacles[0].solid->inside(Vec3(0.5f, 0.35f, 0.5f)));
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.warnings[0], (dir / "scene.json").string() +
                                 ": /obstacles/0/file: the mesh \"cube.obj\" is not closed (4 open "
                                 "and 0 non-manifold edges); its inside is decided by the winding "
                                 "number");
    // The scene written back names the file and the transform; it reads back the same.
    const std::string text = sceneToJsonText(s);
    EXPECT_NE(text.find("\"file\": \"cube.obj\""), std::string::npos) << text;
    const Scene again = readSceneText(text, (dir / "scene.json").string());
    EXPECT_EQ(again.obstacles[0].transform.scale, Vec3(0.4f, 0.2f, 0.4f));
    EXPECT_EQ(again.obstacles[0].solid->bounds().min, b.min);
    EXPECT_EQ(again.obstacles[0].solid->bounds().max, b.max);
    EXPECT_EQ(sceneToJsonText(again), text);
}

TEST(Shapes, AnInsideOutMeshIsTurnedWithAWarning) {
    const fs::path dir = sph::test::scratchDir("shapes_inverted");
    writeText(dir / "t.obj", "v 0.2 0.2 0.2\nv 0.4 0.2 0.2\nv 0.2 0.4 0.2\nv 0.2 0.2 0.4\n"
                             "f 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n");
    writeText(dir / "s.json", R"({"container": {"min": [0, 0, 0], "max": [1, 1, 1]},
      "fluidBlocks": [{"shape": "box", "min": [0.5, 0, 0], "max": [1, 1, 1]}],
      "obstacles": [{"shape": "mesh", "file": "t.obj"}]})");
    const Scene s = readScene((dir / "s.json").string());
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("4 of 4 triangles faced inwards"), std::string::npos)
        << s.warnings[0];
    EXPECT_TRUE(s.obstacles[0].solid->inside(Vec3(0.25f, 0.25f, 0.25f)));
}

TEST(Shapes, ParticlesThatEnterAMeshObstacleArePutBackOnItsSurface) {
    Scene s = emptyScene(0.02f);
    s.gravity = Vec3(0, -9.81f, 0);
    FluidBlock b;
    b.shape.box = {Vec3(0.3f, 0.6f, 0.3f), Vec3(0.7f, 0.8f, 0.7f)};
    s.fluidBlocks.push_back(b);
    Shape o;
    o.kind = Shape::Kind::Mesh;
    o.solid = std::make_shared<geometry::MeshSolid>(geometry::icosphere(3, Vec3(0.5f, 0.3f, 0.5f), 0.2f));
    s.obstacles.push_back(o);
    s.time.frames = 12;
    Simulation sim(s);
    for (int f = 0; f < 12; ++f) sim.advanceFrame();
    // The drop has fallen onto the ball: nothing inside it.
    std::size_t below = 0;
    for (const Vec3& x : sim.fluid().x) {
        EXPECT_GE(o.solid->signedDistance(x), -1e-4f) << x.transpose();
        below += x.y() < 0.55f;
    }
    EXPECT_GT(below, 0u);
}

