// A triangle mesh as a solid, on the meshes users have: closed, inverted, mixed, welded from a
// soup, with a hole, self-intersecting; the hierarchical winding number against the exact sum.
#include "Meshes.h"

#include <geometry/Errors.h>
#include <geometry/MeshSolid.h>

#include <gtest/gtest.h>

#include <random>

using namespace sph;
using namespace sph::geometry;
using sph::geometry::test::cube;
using sph::geometry::test::unshared;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Points on a grid over [-0.5, 1.5]^3 (the unit cube and around it), none on its faces.
std::vector<Vec3> probes() {
    std::vector<Vec3> p;
    for (int k = 0; k < 9; ++k)
        for (int j = 0; j < 9; ++j)
            for (int i = 0; i < 9; ++i)
                p.emplace_back(-0.45f + 0.25f * i, -0.45f + 0.25f * j, -0.45f + 0.25f * k);
    return p;
}

bool inUnitCube(const Vec3& p) {
    return (p.array() > 0).all() && (p.array() < 1).all();
}

void expectUnitCube(const MeshSolid& s) {
    for (const Vec3& p : probes()) {
        EXPECT_EQ(s.inside(p), inUnitCube(p)) << p.transpose();
        const BoxSolid box(Box{Vec3::Zero(), Vec3::Ones()});
        EXPECT_NEAR(s.signedDistance(p), box.signedDistance(p), 1e-6f) << p.transpose();
    }
}

} // namespace

TEST(MeshSolid, ClosedCubeIsTheBox) {
    const MeshSolid s(cube());
    EXPECT_NEAR(s.windingNumber(Vec3(0.5f, 0.5f, 0.5f)), 1.0, 1e-12);
    EXPECT_NEAR(s.windingNumber(Vec3(3, 0.5f, 0.5f)), 0.0, 1e-12);
    expectUnitCube(s);
    const SurfacePoint c = s.closest(Vec3(0.5f, 0.9f, 0.5f));
    EXPECT_TRUE(c.point.isApprox(Vec3(0.5f, 1, 0.5f)));
    EXPECT_TRUE(c.normal.isApprox(Vec3(0, 1, 0)));
    EXPECT_NEAR(c.distance, -0.1f, 1e-6f);
    EXPECT_EQ(s.flippedTriangles(), 0u);
}

TEST(MeshSolid, InvertedMixedAndSoupMeshesGiveTheSameSolid) {
    TriangleMesh inverted = cube();
    for (Triangle& t : inverted.triangles)
        std::swap(t[1], t[2]);
    const MeshSolid a(inverted);
    EXPECT_EQ(a.flippedTriangles(), 12u);
    expectUnitCube(a);

    TriangleMesh mixed = unshared(cube()); // duplicated vertices too
    for (std::size_t t = 1; t < mixed.triangles.size(); t += 2)
        std::swap(mixed.triangles[t][1], mixed.triangles[t][2]);
    const MeshSolid b(mixed);
    EXPECT_FALSE(b.topology().consistentlyOriented());
    expectUnitCube(b);
}

TEST(MeshSolid, AHoleLeavesTheInsideInside) {
    TriangleMesh open = cube();
    open.triangles.erase(open.triangles.begin() + 2); // half of the -y face
    const MeshSolid s(open);
    EXPECT_FALSE(s.topology().closed());
    // The missing triangle (0, 1, 5) subtends 1/12 of the sphere from the centre... minus what
    // the centre sees of it: one eighth of the face's 4 pi / 6.
    EXPECT_NEAR(s.windingNumber(Vec3(0.5f, 0.5f, 0.5f)), 1.0 - 1.0 / 12.0, 1e-9);
    for (const Vec3& p : probes())
        EXPECT_EQ(s.inside(p), inUnitCube(p)) << p.transpose();
}

TEST(MeshSolid, OverlappingPiecesAreTheirUnion) {
    TriangleMesh two = cube();
    const TriangleMesh other = cube(Vec3(0.5f, 0.5f, 0.5f), Vec3(1.5f, 1.5f, 1.5f));
    const auto base = std::uint32_t(two.vertices.size());
    two.vertices.insert(two.vertices.end(), other.vertices.begin(), other.vertices.end());
    for (Triangle t : other.triangles)
        two.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    const MeshSolid s(two);
    EXPECT_NEAR(s.windingNumber(Vec3(0.75f, 0.75f, 0.75f)), 2.0, 1e-9);
    EXPECT_TRUE(s.inside(Vec3(0.75f, 0.75f, 0.75f)));
    EXPECT_TRUE(s.inside(Vec3(1.25f, 1.25f, 1.25f)));
    EXPECT_TRUE(s.inside(Vec3(0.25f, 0.25f, 0.25f)));
    EXPECT_FALSE(s.inside(Vec3(1.25f, 0.25f, 0.25f)));
}

TEST(MeshSolid, HierarchicalWindingNumberMatchesTheExactSum) {
    const TriangleMesh m = icosphere(4, Vec3(0.1f, 0.2f, 0.3f), 0.8f); // 5120 triangles
    const MeshSolid s(m);
    EXPECT_NEAR(signedVolume(s.mesh()), signedVolume(m) > 0 ? signedVolume(m) : -signedVolume(m),
                1e-9);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.5f, 1.5f);
    double worst = 0;
    for (int n = 0; n < 300; ++n) {
        const Vec3 p(u(rng), u(rng), u(rng));
        double exact = 0;
        for (const Triangle& t : s.mesh().triangles) {
            const Eigen::Vector3d a = s.mesh().vertices[t[0]].cast<double>() - p.cast<double>(),
                                  b = s.mesh().vertices[t[1]].cast<double>() - p.cast<double>(),
                                  c = s.mesh().vertices[t[2]].cast<double>() - p.cast<double>();
            exact += 2 * std::atan2(a.dot(b.cross(c)), a.norm() * b.norm() * c.norm() +
                                                           a.dot(b) * c.norm() +
                                                           b.dot(c) * a.norm() + c.dot(a) * b.norm());
        }
        exact /= 4 * kPi;
        worst = std::max(worst, std::abs(exact - s.windingNumber(p)));
        const float r = (p - Vec3(0.1f, 0.2f, 0.3f)).norm();
        if (std::abs(r - 0.8f) > 0.01f) {
            EXPECT_EQ(s.inside(p), r < 0.8f) << p.transpose();
        }
        // The distance to the polyhedron is within its deviation from the sphere (~0.3%).
        EXPECT_NEAR(s.signedDistance(p), r - 0.8f, 0.004f) << p.transpose();
    }
    EXPECT_LT(worst, 5e-3);
}

TEST(MeshSolid, NoAreaIsAnError) {
    TriangleMesh flat;
    flat.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
    flat.triangles = {{0, 1, 2}};
    EXPECT_THROW(MeshSolid{flat}, GeometryError);
}
