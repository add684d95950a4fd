// Analytic shapes as fog densities, meshed by both meshers: volume, area, normals, closure,
// convergence, and the distance between the two meshes.
#include "TestHelpers.h"

#include <surfacing/AnalyticGrids.h>
#include <surfacing/MarchingCubes.h>
#include <surfacing/Surfacer.h>
#include <surfacing/VdbMesher.h>

#include <cmath>
#include <functional>
#include <string>

using namespace sph::surfacing;
using sph::surfacing::test::isCleanClosedMesh;

namespace {

struct Shape {
    std::string name;
    std::function<openvdb::FloatGrid::Ptr(double voxelSize)> make;
    double volume;
    double area;
    std::function<openvdb::Vec3d(const openvdb::Vec3d&)> normal; // analytic, outward
};

const openvdb::Vec3d kCentre(0.0123, -0.0217, 0.0311); // off the grid's symmetry

analytic::FogSettings fog(double voxelSize) {
    analytic::FogSettings fs;
    fs.voxelSize = voxelSize;
    return fs;
}

Shape sphere() {
    const double r = 1.0;
    return {"sphere", [=](double h) { return analytic::makeFogSphere(kCentre, r, fog(h)); },
            4.0 / 3.0 * M_PI * r * r * r, 4.0 * M_PI * r * r,
            [](const openvdb::Vec3d& p) { return (p - kCentre).unit(); }};
}

Shape torus() {
    const double big = 0.8, small = 0.3;
    return {"torus", [=](double h) { return analytic::makeFogTorus(kCentre, big, small, fog(h)); },
            2.0 * M_PI * M_PI * big * small * small, 4.0 * M_PI * M_PI * big * small,
            [=](const openvdb::Vec3d& p) {
                const openvdb::Vec3d q = p - kCentre;
                const double rho = std::sqrt(q.x() * q.x() + q.y() * q.y());
                const openvdb::Vec3d ring(q.x() / rho * big, q.y() / rho * big, 0.0);
                return (q - ring).unit();
            }};
}

Shape twoSpheres() {
    const double r = 0.6;
    return {"twoSpheres", [=](double h) { return analytic::makeFogTwoSpheres(kCentre, r, fog(h)); },
            2.0 * 4.0 / 3.0 * M_PI * r * r * r, 2.0 * 4.0 * M_PI * r * r,
            [=](const openvdb::Vec3d& p) {
                const openvdb::Vec3d c =
                    kCentre + openvdb::Vec3d(p.x() < kCentre.x() ? -r : r, 0, 0);
                return (p - c).unit();
            }};
}

double relativeError(double value, double exact) {
    return std::abs(value - exact) / exact;
}

/// Largest angle (degrees) between the mesh's normals and the analytic ones, skipping
/// vertices within @a skipRadius of @a skipPoint (the two spheres' contact point).
double maxNormalAngle(const TriangleMesh& m, const Shape& s, const openvdb::Vec3d& skipPoint,
                      double skipRadius) {
    double worst = 0.0;
    for (std::size_t i = 0; i < m.points.size(); ++i) {
        const openvdb::Vec3d p(m.points[i][0], m.points[i][1], m.points[i][2]);
        if ((p - skipPoint).length() < skipRadius)
            continue;
        const openvdb::Vec3d n(m.normals[i][0], m.normals[i][1], m.normals[i][2]);
        const double c = std::clamp(n.dot(s.normal(p)), -1.0, 1.0);
        worst = std::max(worst, std::acos(c) * 180.0 / M_PI);
    }
    return worst;
}

class AnalyticShapes : public ::testing::TestWithParam<int> {
protected:
    Shape shape() const {
        switch (GetParam()) {
        case 0:
            return sphere();
        case 1:
            return torus();
        default:
            return twoSpheres();
        }
    }
};

} // namespace

// Tolerances (relative) at h = 0.05 (sphere radius 20 voxels, torus tube radius 6 voxels):
// volume 1.5%, area 2%; both meshers closed. Measured: ours <= 0.6% (volume) and 1.1% (area,
// the two spheres' neck), volumeToMesh <= 1.1% and 1.4%.
TEST_P(AnalyticShapes, VolumeAndAreaMatchTheExactValues) {
    const Shape s = shape();
    auto grid = s.make(0.05);
    for (Mesher mesher : {Mesher::MarchingCubes, Mesher::Vdb}) {
        const TriangleMesh m = meshGrid(*grid, mesher, 0.5f, 0.0);
        SCOPED_TRACE(s.name + " " + mesherName(mesher));
        EXPECT_TRUE(isCleanClosedMesh(m));
        EXPECT_LT(relativeError(enclosedVolume(m), s.volume), 0.015) << enclosedVolume(m);
        EXPECT_LT(relativeError(surfaceArea(m), s.area), 0.02) << surfaceArea(m);
    }
}

// Halving the voxel size must cut the error by at least 20% (measured: volume errors fall by
// about 4x, second order). The two spheres' area converges slowly: where they touch the mesh
// bridges the gap over a neck whose area shrinks only about linearly with h, hence 10% there.
TEST_P(AnalyticShapes, ErrorsShrinkWithTheVoxels) {
    const Shape s = shape();
    const double areaFactor = GetParam() == 2 ? 0.9 : 0.8;
    for (Mesher mesher : {Mesher::MarchingCubes, Mesher::Vdb}) {
        SCOPED_TRACE(s.name + " " + mesherName(mesher));
        double previousVolume = 1e9, previousArea = 1e9;
        for (double h : {0.1, 0.05, 0.025}) {
            auto grid = s.make(h);
            const TriangleMesh m = meshGrid(*grid, mesher, 0.5f, 0.0);
            const double ev = relativeError(enclosedVolume(m), s.volume);
            const double ea = relativeError(surfaceArea(m), s.area);
            EXPECT_LT(ev, previousVolume * 0.8) << "h " << h;
            EXPECT_LT(ea, previousArea * areaFactor) << "h " << h;
            previousVolume = ev;
            previousArea = ea;
        }
    }
}

TEST_P(AnalyticShapes, NormalsFollowTheAnalyticOnes) {
    const Shape s = shape();
    auto grid = s.make(0.05);
    // Skip the neighbourhood of the two spheres' contact point, where the shape has a kink.
    const double skip = GetParam() == 2 ? 0.3 : 0.0;
    const TriangleMesh ours = meshGrid(*grid, Mesher::MarchingCubes, 0.5f, 0.0);
    EXPECT_LT(maxNormalAngle(ours, s, kCentre, skip), 3.0) << s.name;
    const TriangleMesh theirs = meshGrid(*grid, Mesher::Vdb, 0.5f, 0.0);
    EXPECT_LT(maxNormalAngle(theirs, s, kCentre, skip), 6.0) << s.name;
}

TEST_P(AnalyticShapes, BothMeshersAgreeWithinOneVoxel) {
    const Shape s = shape();
    const double h = 0.05;
    auto grid = s.make(h);
    const Comparison c = compareMeshers(*grid, 0.5f, 0.0);
    EXPECT_LT(c.distance.max, h) << s.name;
    EXPECT_LT(c.distance.mean, 0.1 * h) << s.name;
    EXPECT_TRUE(c.mc.edges.watertight());
    EXPECT_NEAR(c.mc.volume, c.vdb.volume, 0.01 * s.volume);
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, AnalyticShapes, ::testing::Values(0, 1, 2), [](const ::testing::TestParamInfo<int>& p) {
        return std::string(p.param == 0 ? "Sphere" : p.param == 1 ? "Torus" : "TwoSpheres");
    });
