/// @file TestAnisotropy.cc
/// The anisotropic kernels (volume/Anisotropy.h): exact shapes on tiny lattices, the
/// rasteriser against a brute-force sum of the ellipsoids, mass, thread-count independence.

#include "volume/Anisotropy.h"
#include "volume/Rasterize.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace anisotropy_test {

using sph::volume::AnisotropySettings;
using sph::volume::computeEllipsoids;
using sph::volume::Ellipsoids;
using sph::volume::ParticleView;
using sph::volume::RasterSettings;
using sph::volume::SurfaceKernel;

constexpr double kPi = 3.14159265358979323846;

ParticleView viewOf(const std::vector<float>& pos, const std::vector<float>* vel = nullptr) {
    ParticleView v;
    v.count = pos.size() / 3;
    v.positions = pos.data();
    v.velocities = vel ? vel->data() : nullptr;
    return v;
}

/// nx * ny * nz particles of spacing d from the origin.
std::vector<float> block(int nx, int ny, int nz, float d) {
    std::vector<float> p;
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
            for (int k = 0; k < nz; ++k) {
                p.push_back(i * d);
                p.push_back(j * d);
                p.push_back(k * d);
            }
    return p;
}

std::size_t indexOf(int i, int j, int k, int ny, int nz) {
    return std::size_t((i * ny + j) * nz + k);
}

/// The neighbourhood of the kernel support (2 spacings on these lattices), 8 neighbours at
/// least: the tiny lattices below then have hand-countable neighbourhoods.
AnisotropySettings tight() {
    AnisotropySettings s;
    s.radiusFactor = 1.0f;
    s.minNeighbours = 8;
    s.inflation = 0.0f; // Yu and Turk's single smoothing step
    return s;
}

RasterSettings anisotropic(float voxel, float h) {
    RasterSettings s;
    s.voxelSize = voxel;
    s.supportRadius = h;
    s.particleMass = 0.008f;
    s.restDensity = 1000.0f;
    s.kernel = SurfaceKernel::Anisotropic;
    return s;
}

/// The weighted covariance of Yu and Turk over lattice offsets (in spacings) within 2 spacings,
/// by hand: returns the variance along z over the variance along x.
double varianceRatio(bool upperHalf) {
    double wsum = 0, mz = 0, vx = 0, vz = 0;
    for (int i = -2; i <= 2; ++i)
        for (int j = -2; j <= 2; ++j)
            for (int k = -2; k <= (upperHalf ? 0 : 2); ++k) {
                const double r = std::sqrt(double(i * i + j * j + k * k)) / 2.0;
                if (r >= 1.0)
                    continue;
                const double w = 1.0 - r * r * r;
                wsum += w;
                mz += w * k;
                vx += w * i * i;
                vz += w * k * k;
            }
    mz /= wsum;
    return (vz / wsum - mz * mz) / (vx / wsum);
}


TEST(Anisotropy, AParticleInsideALatticeKeepsTheSphereAndItsPosition) {
    const float d = 0.02f;
    const std::vector<float> p = block(5, 5, 5, d);
    const Ellipsoids e = computeEllipsoids(viewOf(p), 2 * d, tight());
    const std::size_t c = indexOf(2, 2, 2, 5, 5);
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(1.0, e.axes[3 * c + a], 1e-6) << a;
        EXPECT_NEAR(p[3 * c + a], e.centres[3 * c + a], 1e-7) << a;
        EXPECT_NEAR(1.0, e.extent[3 * c + a], 1e-6) << a;
        EXPECT_NEAR(1.0, e.form[6 * c + a], 1e-5) << a;
        EXPECT_NEAR(0.0, e.form[6 * c + 3 + a], 1e-5) << a;
    }
    // Only the 8 corners, with 7 neighbours each, have fewer than minNeighbours = 8.
    EXPECT_EQ(8u, e.isolated);
}

TEST(Anisotropy, AParticleOnAFaceIsADiscAlongItAndMovesInwards) {
    const float d = 0.02f;
    const std::vector<float> p = block(5, 5, 3, d);
    const AnisotropySettings s = tight();
    const Ellipsoids e = computeEllipsoids(viewOf(p), 2 * d, s);
    const std::size_t c = indexOf(2, 2, 2, 5, 3); // the middle of the top face (z = 2 d)
    const double ratio = varianceRatio(true);
    EXPECT_GT(ratio, 0.25);
    EXPECT_LT(ratio, 0.5);
    EXPECT_NEAR(1.0, e.axes[3 * c + 0], 1e-6);
    EXPECT_NEAR(1.0, e.axes[3 * c + 1], 1e-6);
    EXPECT_NEAR(ratio, e.axes[3 * c + 2], 1e-5);
    // The short axis is z: M = diag(1, 1, 1 / a3^2), the extent along z is a3.
    EXPECT_NEAR(1.0 / (ratio * ratio), e.form[6 * c + 2], 1e-3);
    EXPECT_NEAR(ratio, e.extent[3 * c + 2], 1e-5);
    EXPECT_NEAR(1.0, e.extent[3 * c + 0], 1e-5);
    EXPECT_NEAR(0.0, e.form[6 * c + 4], 1e-5);
    EXPECT_NEAR(0.0, e.form[6 * c + 5], 1e-5);
    // The centre moves smoothing x (the weighted mean offset) down; x and y stay.
    double wsum = 0, mz = 0;
    for (int i = -1; i <= 1; ++i)
        for (int j = -1; j <= 1; ++j)
            for (int k = -1; k <= 0; ++k) {
                const double r = std::sqrt(double(i * i + j * j + k * k)) / 2.0;
                wsum += 1.0 - r * r * r;
                mz += (1.0 - r * r * r) * k;
            }
    EXPECT_NEAR(2 * d + s.smoothing * d * mz / wsum, e.centres[3 * c + 2], 1e-7);
    EXPECT_NEAR(2 * d, e.centres[3 * c + 0], 1e-7);
}

TEST(Anisotropy, AOneLayerSheetIsClampedAtTheLargestStretch) {
    const float d = 0.02f;
    const std::vector<float> p = block(5, 5, 1, d);
    AnisotropySettings s = tight();
    s.maxStretch = 4.0f;
    const Ellipsoids e = computeEllipsoids(viewOf(p), 2 * d, s);
    const std::size_t c = indexOf(2, 2, 0, 5, 1);
    EXPECT_FLOAT_EQ(1.0f, e.axes[3 * c + 0]);
    EXPECT_FLOAT_EQ(1.0f, e.axes[3 * c + 1]);
    EXPECT_FLOAT_EQ(0.25f, e.axes[3 * c + 2]);
    EXPECT_NEAR(16.0, e.form[6 * c + 2], 1e-4);
}

TEST(Anisotropy, AParticleWithFewNeighboursIsASmallSphere) {
    const std::vector<float> p = {0, 0, 0, 0.01f, 0, 0, 1, 1, 1};
    AnisotropySettings s = tight();
    s.isolatedScale = 0.5f;
    const Ellipsoids e = computeEllipsoids(viewOf(p), 0.04f, s);
    EXPECT_EQ(3u, e.isolated);
    for (int a = 0; a < 9; ++a)
        EXPECT_FLOAT_EQ(0.5f, e.axes[a]);
    EXPECT_FLOAT_EQ(4.0f, e.form[0]);
    EXPECT_FLOAT_EQ(0.0f, e.form[3]);
    // The pair's centres move to their common weighted mean (weights 1 and 1 - (1/4)^3).
    const double w = 1.0 - 0.25 * 0.25 * 0.25;
    EXPECT_NEAR(0.9 * 0.01 * w / (1 + w), e.centres[0], 1e-8);
    EXPECT_FLOAT_EQ(1.0f, e.centres[6]);
}

TEST(Anisotropy, TheInflatingStepMovesEachCentreBackFromItsNeighboursSmoothedCentres) {
    const std::vector<float> p = {0, 0, 0, 0.01f, 0, 0};
    AnisotropySettings s = tight();
    s.inflation = -0.5f;
    const Ellipsoids e = computeEllipsoids(viewOf(p), 0.04f, s);
    const double w = 1.0 - 0.25 * 0.25 * 0.25;
    const double c0 = 0.9 * 0.01 * w / (1 + w), c1 = 0.01 - c0;
    EXPECT_NEAR(c0 - 0.5 * w * (c1 - c0) / (1 + w), e.centres[0], 1e-8);
    EXPECT_NEAR(c1 - 0.5 * w * (c0 - c1) / (1 + w), e.centres[3], 1e-8);
    // A face: the pair moves the surface particle inwards less than the smoothing alone.
    const float d = 0.02f;
    const std::vector<float> slab = block(5, 5, 3, d);
    const std::size_t c = indexOf(2, 2, 2, 5, 3);
    const Ellipsoids once = computeEllipsoids(viewOf(slab), 2 * d, tight());
    AnisotropySettings pair = tight();
    pair.inflation = -0.95f;
    const Ellipsoids twice = computeEllipsoids(viewOf(slab), 2 * d, pair);
    EXPECT_LT(once.centres[3 * c + 2], twice.centres[3 * c + 2]);
    EXPECT_LT(twice.centres[3 * c + 2], 2 * d);
}

TEST(Anisotropy, OneParticleRasterisesToTheScaledKernelExactly) {
    const std::vector<float> p = {0.003f, -0.002f, 0.001f};
    RasterSettings s = anisotropic(0.002f, 0.02f);
    s.anisotropy.isolatedScale = 0.5f;
    const auto grid = sph::volume::rasterizeDensity(viewOf(p), s);
    // W_poly6(2 r, h) / 0.5^3, times m / rho0.
    const double h = s.supportRadius;
    std::size_t inside = 0;
    for (int i = -8; i <= 8; ++i)
        for (int j = -8; j <= 8; ++j)
            for (int k = -8; k <= 8; ++k) {
                const openvdb::Coord ijk(i, j, k);
                double r2 = 0;
                for (int a = 0; a < 3; ++a) {
                    const double t = 2.0 * (ijk[a] * double(s.voxelSize) - double(p[a]));
                    r2 += t * t;
                }
                const double want = r2 < h * h ? s.particleMass / s.restDensity * 315.0 /
                                                     (64.0 * kPi * std::pow(h, 9.0)) *
                                                     std::pow(h * h - r2, 3.0) / 0.125
                                               : 0.0;
                inside += want > 0;
                EXPECT_NEAR(want, grid->tree().getValue(ijk), 1e-5 * (want + 1.0)) << ijk;
                EXPECT_EQ(want > 0, grid->tree().isValueOn(ijk)) << ijk;
            }
    EXPECT_GT(inside, 500u);
}

TEST(Anisotropy, RasterMatchesTheEllipsoidsSummedByHand) {
    // A tilted sheet (cross terms in every form) and a blob beside it.
    std::vector<float> p;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> jitter(-0.002f, 0.002f);
    const float d = 0.02f;
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            for (int k = 0; k < 2; ++k) {
                const Eigen::Vector3f q(i * d, j * d, k * d);
                const Eigen::Matrix3f r =
                    Eigen::AngleAxisf(0.6f, Eigen::Vector3f(1, 1, 0).normalized()).toRotationMatrix();
                const Eigen::Vector3f x = r * q;
                for (int a = 0; a < 3; ++a)
                    p.push_back(x(a) + jitter(rng));
            }
    RasterSettings s = anisotropic(0.005f, 2 * d);
    s.anisotropy = tight();
    const Ellipsoids e = computeEllipsoids(viewOf(p), s.supportRadius, s.anisotropy);
    const auto grid = sph::volume::rasterizeDensity(viewOf(p), s);
    const std::size_t n = p.size() / 3;
    const double h = s.supportRadius;
    const double peak = 315.0 / (64.0 * kPi * h * h * h) * s.particleMass / s.restDensity;
    openvdb::CoordBBox box = grid->evalActiveVoxelBoundingBox();
    box.expand(1);
    std::size_t on = 0, checked = 0;
    double worst = 0.0;
    for (auto it = box.begin(); it != box.end(); ++it) {
        const openvdb::Coord ijk = *it;
        if ((ijk.x() + ijk.y() + ijk.z()) % 3 != 0)
            continue; // a third of the voxels is plenty
        double want = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            Eigen::Vector3d r;
            for (int a = 0; a < 3; ++a)
                r(a) = (ijk[a] * double(s.voxelSize) - e.centres[3 * i + a]) / h;
            const float* f = &e.form[6 * i];
            const double q = f[0] * r(0) * r(0) + f[1] * r(1) * r(1) + f[2] * r(2) * r(2) +
                             2 * (f[3] * r(0) * r(1) + f[4] * r(0) * r(2) + f[5] * r(1) * r(2));
            if (q < 1.0)
                want += peak * std::pow(1.0 - q, 3.0) /
                        (double(e.axes[3 * i]) * e.axes[3 * i + 1] * e.axes[3 * i + 2]);
        }
        const double got = grid->tree().getValue(ijk);
        worst = std::max(worst, std::abs(got - want) / (1.0 + want));
        on += want > 1e-4;
        ++checked;
        if (want > 1e-4) {
            EXPECT_TRUE(grid->tree().isValueOn(ijk)) << ijk;
        }
    }
    EXPECT_LT(worst, 2e-5);
    EXPECT_GT(on, 1000u);
    EXPECT_GT(checked, on);
}

TEST(Anisotropy, MassIsKept) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 0.12f);
    std::vector<float> p(3 * 600);
    for (float& x : p)
        x = u(rng);
    const RasterSettings s = anisotropic(0.004f, 0.03f);
    const auto grid = sph::volume::rasterizeDensity(viewOf(p), s);
    double sum = 0.0;
    for (auto it = grid->cbeginValueOn(); it; ++it)
        sum += *it;
    const double voxel3 = std::pow(double(s.voxelSize), 3.0);
    const double mass = 600 * double(s.particleMass) / s.restDensity;
    EXPECT_NEAR(mass, sum * voxel3, 0.01 * mass);
}

TEST(Anisotropy, GridsAreBitIdenticalForOneAndTwoThreads) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 0.2f);
    std::vector<float> p(3 * 4000), v(3 * 4000);
    for (float& x : p)
        x = u(rng);
    for (float& x : v)
        x = u(rng) - 0.1f;
    const RasterSettings s = anisotropic(0.005f, 0.025f);
    sph::volume::RasterGrids one, two;
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
        one = sph::volume::rasterize(viewOf(p, &v), s);
    }
    {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
        two = sph::volume::rasterize(viewOf(p, &v), s);
    }
    ASSERT_EQ(one.density->activeVoxelCount(), two.density->activeVoxelCount());
    auto a = one.density->tree().cbeginLeaf();
    auto b = two.density->tree().cbeginLeaf();
    for (; a && b; ++a, ++b) {
        ASSERT_EQ(a->origin(), b->origin());
        ASSERT_EQ(0, std::memcmp(a->buffer().data(), b->buffer().data(), 512 * sizeof(float)));
    }
    auto va = one.vel->tree().cbeginLeaf();
    auto vb = two.vel->tree().cbeginLeaf();
    for (; va && vb; ++va, ++vb)
        ASSERT_EQ(0, std::memcmp(va->buffer().data(), vb->buffer().data(),
                                 512 * sizeof(openvdb::Vec3f)));
}

TEST(Anisotropy, BadSettingsAreNamed) {
    const std::vector<float> p = {0, 0, 0};
    auto message = [&](RasterSettings s) -> std::string {
        try {
            sph::volume::rasterizeDensity(viewOf(p), s);
        } catch (const sph::volume::RasterError& e) {
            return e.what();
        }
        return "no error";
    };
    RasterSettings s = anisotropic(0.01f, 0.04f);
    s.anisotropy.smoothing = 1.5f;
    EXPECT_EQ("anisotropy settings: smoothing = 1.5 is not in [0, 1]", message(s));
    s = anisotropic(0.01f, 0.04f);
    s.anisotropy.maxStretch = 0.5f;
    EXPECT_EQ("anisotropy settings: maxStretch = 0.5 is not a finite number >= 1", message(s));
    s = anisotropic(0.01f, 0.04f);
    s.anisotropy.inflation = 0.5f;
    EXPECT_EQ("anisotropy settings: inflation = 0.5 is not in [-1, 0]", message(s));
    s = anisotropic(0.01f, 0.04f);
    s.anisotropy.isolatedScale = 0.0f;
    EXPECT_EQ("anisotropy settings: isolatedScale = 0 is not in (0, 1]", message(s));
}

} // namespace anisotropy_test
