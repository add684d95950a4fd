// Taubin smoothing (surfacing/Smoothing.h): on the marching-cubes mesh of an analytic sphere it
// keeps the volume within 0.5% and moves no vertex more than a voxel; on a sphere with bumps of
// a particle's size it takes the bumps down and keeps the volume; it is the same whatever
// the thread count; bad settings are refused.
#include <surfacing/AnalyticGrids.h>
#include <surfacing/Errors.h>
#include <surfacing/MarchingCubes.h>
#include <surfacing/MeshStats.h>
#include <surfacing/Smoothing.h>
#include <surfacing/Surfacer.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

using namespace sph::surfacing;

namespace {

/// RMS of (|p - c| - mean) over the vertices: how far from round.
double radialSpread(const TriangleMesh& m, const openvdb::Vec3d& c) {
    double sum = 0.0, sum2 = 0.0;
    for (const Vec3f& p : m.points) {
        const double r = (openvdb::Vec3d(p[0], p[1], p[2]) - c).length();
        sum += r;
        sum2 += r * r;
    }
    const double n = double(m.points.size()), mean = sum / n;
    return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

TriangleMesh sphereMesh(double voxel, const openvdb::Vec3d& c) {
    analytic::FogSettings fs;
    fs.voxelSize = voxel;
    const auto grid = analytic::makeFogSphere(c, 1.0, fs);
    return meshGrid(*grid, Mesher::MarchingCubes, 0.5f, 0.0);
}

/// A sphere of radius 1 with bumps of 0.3 voxels and a wavelength of 4 voxels on it (the
/// scale of single particles on a fluid surface), voxel 0.05.
TriangleMesh bumpySphere(const openvdb::Vec3d& c) {
    analytic::FogSettings fs;
    fs.voxelSize = 0.05;
    const double k = 2.0 * M_PI / 0.2, a = 0.015;
    auto distance = [=](const openvdb::Vec3d& p) {
        const openvdb::Vec3d q = p - c;
        return q.length() - 1.0 - a * std::sin(k * q.x()) * std::sin(k * q.y()) * std::sin(k * q.z());
    };
    const auto grid = analytic::makeFogGrid(distance, openvdb::BBoxd(c - 1.2, c + 1.2), fs);
    return meshGrid(*grid, Mesher::MarchingCubes, 0.5f, 0.0);
}

/// RMS of |p - c| - 1 over the vertices: the bumps against the unit sphere.
double bumps(const TriangleMesh& m, const openvdb::Vec3d& c) {
    double sum2 = 0.0;
    for (const Vec3f& p : m.points) {
        const double r = (openvdb::Vec3d(p[0], p[1], p[2]) - c).length() - 1.0;
        sum2 += r * r;
    }
    return std::sqrt(sum2 / double(m.points.size()));
}

} // namespace

TEST(Smoothing, KeepsTheVolumeMovesLittleAndRounds) {
    const openvdb::Vec3d c(0.0123, -0.0217, 0.0311);
    const double voxel = 0.1;
    const TriangleMesh raw = sphereMesh(voxel, c);
    for (int iterations : {5, 20}) {
        TriangleMesh m = raw;
        SmoothingSettings s;
        s.iterations = iterations;
        s.maxDisplacement = float(voxel);
        taubinSmooth(m, s);
        ASSERT_EQ(m.points.size(), raw.points.size());
        EXPECT_EQ(m.triangles, raw.triangles);
        EXPECT_NEAR(enclosedVolume(m) / enclosedVolume(raw), 1.0, 0.005) << iterations;
        EXPECT_NEAR(enclosedVolume(m) / (4.0 / 3.0 * M_PI), 1.0, 0.01) << iterations;
        double moved = 0.0;
        for (std::size_t v = 0; v < m.points.size(); ++v) {
            double d2 = 0.0;
            for (int a = 0; a < 3; ++a) d2 += std::pow(m.points[v][a] - raw.points[v][a], 2);
            moved = std::max(moved, std::sqrt(d2));
        }
        EXPECT_LE(moved, voxel * (1 + 1e-5)) << iterations;
        // Round already (a third of a percent of a voxel): it stays round within 2% of a voxel.
        EXPECT_LT(radialSpread(m, c), 0.02 * voxel) << iterations;
        std::printf("%d iterations: volume %+.3f%% of the raw mesh, radial spread %.5f -> %.5f, "
                    "largest move %.4f voxels\n",
                    iterations, 100.0 * (enclosedVolume(m) / enclosedVolume(raw) - 1.0),
                    radialSpread(raw, c), radialSpread(m, c), moved / voxel);
        // Normals recomputed, unit length.
        for (const Vec3f& n : m.normals)
            EXPECT_NEAR(std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-4);
    }
}

TEST(Smoothing, SmoothsBumpsOfParticleSizeAndKeepsTheVolume) {
    const openvdb::Vec3d c(0.0123, -0.0217, 0.0311);
    const TriangleMesh raw = bumpySphere(c);
    TriangleMesh m = raw;
    SmoothingSettings s;
    s.iterations = 30;
    s.maxDisplacement = 0.05f; // a voxel
    taubinSmooth(m, s);
    EXPECT_NEAR(enclosedVolume(m) / enclosedVolume(raw), 1.0, 0.005);
    // Measured: 0.00438 -> 0.00252 (-42%; 10 pairs -33%): the umbrella Laplacian damps a bump
    // of 4 voxels slowly, and the mesher's own staircase stays.
    EXPECT_LT(bumps(m, c), 0.7 * bumps(raw, c));
    std::printf("bumpy sphere: volume %+.3f%%, bumps (RMS off the unit sphere) %.5f -> %.5f\n",
                100.0 * (enclosedVolume(m) / enclosedVolume(raw) - 1.0), bumps(raw, c),
                bumps(m, c));
}

TEST(Smoothing, SameForOneAndTwoThreads) {
    const openvdb::Vec3d c(0.0123, -0.0217, 0.0311);
    TriangleMesh one = sphereMesh(0.1, c), two = one;
    SmoothingSettings s;
    s.iterations = 10;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        taubinSmooth(one, s);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        taubinSmooth(two, s);
    }
    EXPECT_EQ(one.points, two.points);
}

TEST(Smoothing, BadSettingsAreRefused) {
    TriangleMesh m;
    SmoothingSettings s;
    s.iterations = 1;
    s.lambda = 1.5f;
    EXPECT_THROW(taubinSmooth(m, s), SettingsError);
    s.lambda = 0.5f;
    s.mu = -0.4f; // not below -lambda: it would shrink
    EXPECT_THROW(taubinSmooth(m, s), SettingsError);
    s.mu = -0.53f;
    s.iterations = -1;
    EXPECT_THROW(taubinSmooth(m, s), SettingsError);
}
