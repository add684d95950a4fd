/// @file TestSurface.cc
/// The `surface` level set of a ball of particles: class, sign, band, and agreement with
/// the density iso surface it is built from.

#include "volume/Rasterize.h"
#include "volume/Surface.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

namespace {

using namespace sph::volume;

/// Voxel 0.01, support 0.04, rest density 1000, and the mass that makes the density at an
/// interior particle of a lattice of spacing 0.02 equal to rho0.
RasterSettings latticeSettings() {
    const float d = 0.02f;
    RasterSettings settings;
    settings.voxelSize = 0.01f;
    settings.supportRadius = 0.04f;
    settings.restDensity = 1000.0f;
    double sum = 0.0; // sum_j (h^2 - r^2)^3 over lattice neighbours, r < h
    for (int i = -2; i <= 2; ++i)
        for (int j = -2; j <= 2; ++j)
            for (int k = -2; k <= 2; ++k) {
                const double r2 = d * d * double(i * i + j * j + k * k), h2 = 0.0016;
                if (r2 < h2)
                    sum += std::pow(h2 - r2, 3.0);
            }
    const double w = 315.0 / (64.0 * 3.14159265358979 * std::pow(0.04, 9.0)) * sum;
    settings.particleMass = float(1000.0 / w);
    return settings;
}

/// Lattice particles (spacing 0.02) inside a ball of radius 0.1 at the origin, rasterised with
/// latticeSettings().
struct Ball {
    std::vector<float> pos;
    RasterSettings settings = latticeSettings();
    openvdb::FloatGrid::Ptr density;

    explicit Ball(SurfaceKernel kernel = SurfaceKernel::Isotropic) {
        settings.kernel = kernel;
        const float d = 0.02f;
        for (int i = -5; i <= 5; ++i)
            for (int j = -5; j <= 5; ++j)
                for (int k = -5; k <= 5; ++k)
                    if (i * i + j * j + k * k <= 25)
                        pos.insert(pos.end(), {i * d, j * d, k * d});
        ParticleView view;
        view.count = pos.size() / 3;
        view.positions = pos.data();
        density = rasterizeDensity(view, settings);
    }
};

/// The volume inside a level set: every voxel counts its inside fraction, taken linear in
/// phi across one voxel (clamp(1/2 - phi / voxel, 0, 1)); tiles count all their voxels.
double insideVolume(const openvdb::FloatGrid& phi) {
    const double v = phi.voxelSize()[0];
    double sum = 0.0;
    for (auto it = phi.tree().cbeginValueAll(); it; ++it) {
        const double f = std::clamp(0.5 - double(*it) / v, 0.0, 1.0);
        sum += f * double(it.getVoxelCount());
    }
    return sum * v * v * v;
}

/// A fog volume at voxel 0.01 whose iso surface 0.5 is exactly @a surface(x) = 0 for a
/// signed function in metres (negative inside): density 0.5 - surface(x) / (4 voxels),
/// clamped to [0, 1], active where above 0.
template <class F> openvdb::FloatGrid::Ptr analyticDensity(F surface, int extent) {
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(0.01));
    auto acc = grid->getAccessor();
    for (int i = -extent; i <= extent; ++i)
        for (int j = -extent; j <= extent; ++j)
            for (int k = -extent; k <= extent; ++k) {
                const double x = 0.01 * i, y = 0.01 * j, z = 0.01 * k;
                const double rho = std::clamp(0.5 - surface(x, y, z) / 0.04, 0.0, 1.0);
                if (rho > 0.0)
                    acc.setValue(openvdb::Coord(i, j, k), float(rho));
            }
    return grid;
}

/// The largest and the mean |phi - exact| over the active voxels of @a phi, in voxels.
template <class F> std::pair<double, double> distanceError(const openvdb::FloatGrid& phi, F exact) {
    double worst = 0.0, sum = 0.0;
    std::size_t n = 0;
    for (auto it = phi.cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        const double e = std::abs(double(*it) - exact(0.01 * c.x(), 0.01 * c.y(), 0.01 * c.z()));
        worst = std::max(worst, e / 0.01);
        sum += e / 0.01;
        ++n;
    }
    return {worst, n ? sum / double(n) : 0.0};
}

} // namespace

TEST(Surface, BallGivesANarrowBandLevelSetNegativeInside) {
    const Ball ball;
    const auto surface = surfaceFromDensity(*ball.density, 0.5f, 3.0f);
    EXPECT_EQ("surface", surface->getName());
    EXPECT_EQ(openvdb::GRID_LEVEL_SET, surface->getGridClass());
    EXPECT_NEAR(0.03f, surface->background(), 1e-6f);
    EXPECT_EQ(ball.density->transform(), surface->transform());
    EXPECT_GT(surface->activeVoxelCount(), 1000u);

    const auto& tree = surface->tree();
    EXPECT_NEAR(-0.03f, tree.getValue(openvdb::Coord(0, 0, 0)), 1e-6f); // deep inside
    EXPECT_NEAR(0.03f, tree.getValue(openvdb::Coord(30, 0, 0)), 1e-6f); // far outside

    // The level set agrees with the density about which side of the iso surface a voxel
    // is on, wherever it is more than one voxel from the surface.
    const auto& dens = ball.density->tree();
    std::size_t checked = 0;
    for (auto it = surface->cbeginValueOn(); it; ++it) {
        ASSERT_LE(std::abs(*it), 0.03f + 1e-6f);
        if (*it < -0.01f) {
            ASSERT_GT(dens.getValue(it.getCoord()), 0.5f) << it.getCoord();
            ++checked;
        } else if (*it > 0.01f) {
            ASSERT_LT(dens.getValue(it.getCoord()), 0.5f) << it.getCoord();
            ++checked;
        }
    }
    EXPECT_GT(checked, 500u);

    // Along +x the zero crossing matches the density crossing 0.5 to within a voxel.
    float densityCrossing = 0.0f, surfaceCrossing = 0.0f;
    for (int i = 0; i < 20; ++i) {
        const float d0 = dens.getValue({i, 0, 0}), d1 = dens.getValue({i + 1, 0, 0});
        if (d0 > 0.5f && d1 <= 0.5f)
            densityCrossing = 0.01f * (i + (d0 - 0.5f) / (d0 - d1));
        const float s0 = tree.getValue({i, 0, 0}), s1 = tree.getValue({i + 1, 0, 0});
        if (s0 < 0.0f && s1 >= 0.0f)
            surfaceCrossing = 0.01f * (i + s0 / (s0 - s1));
    }
    EXPECT_GT(densityCrossing, 0.08f);
    EXPECT_LT(densityCrossing, 0.14f);
    EXPECT_NEAR(densityCrossing, surfaceCrossing, 0.01f);
}

TEST(Surface, FastSweepingAndCrossingsAgreeWithTheMeshRebuild) {
    const Ball ball;
    const auto rebuilt = surfaceFromDensity(*ball.density, 0.5f, 3.0f, SurfaceMethod::MeshRebuild);
    const auto& b = rebuilt->tree();
    for (SurfaceMethod m : {SurfaceMethod::FastSweeping, SurfaceMethod::Crossings}) {
        const auto surface = surfaceFromDensity(*ball.density, 0.5f, 3.0f, m);
        EXPECT_EQ(openvdb::GRID_LEVEL_SET, surface->getGridClass());
        EXPECT_NEAR(0.03f, surface->background(), 1e-6f);
        // Distances within a voxel of the exact distances to the rebuild's mesh, wherever
        // both have a value in the band; the same side everywhere more than a voxel from the
        // surface, inside the band or not (inactive values carry the sign).
        const auto& a = surface->tree();
        std::size_t both = 0;
        double sum = 0.0;
        for (auto it = a.cbeginValueOn(); it; ++it) {
            ASSERT_LT(std::abs(*it), 0.03f);
            if (!b.isValueOn(it.getCoord()))
                continue;
            const double e = std::abs(*it - b.getValue(it.getCoord()));
            ASSERT_LT(e, 0.01) << it.getCoord();
            sum += e;
            ++both;
        }
        EXPECT_GT(both, 0.95 * double(b.activeVoxelCount()));
        EXPECT_LT(double(a.activeVoxelCount()), 1.05 * double(b.activeVoxelCount()));
        // Mean under a tenth of a voxel (0.026 and 0.054 voxels measured).
        EXPECT_LT(sum / double(both), 0.1 * 0.01) << sum / double(both) / 0.01;
        for (int i = -20; i <= 20; ++i)
            for (int j = -20; j <= 20; ++j)
                for (int k = -20; k <= 20; ++k) {
                    const openvdb::Coord c(i, j, k);
                    const float fa = a.getValue(c), fb = b.getValue(c);
                    if (std::abs(fb) > 0.01f) {
                        ASSERT_EQ(fa < 0.0f, fb < 0.0f)
                            << c << " method " << int(m) << ": " << fa << " rebuilt " << fb;
                    }
                }
    }
}

TEST(Surface, CrossingsGiveThePlaneDistanceExactly) {
    // A tilted plane: its iso crossings and normals are exact, so are the distances.
    const double nx = 0.6, ny = 0.8; // unit normal in x-y
    auto plane = [&](double x, double y, double) { return nx * x + ny * y - 0.003; };
    const auto density = analyticDensity(plane, 24);
    const auto phi = surfaceFromDensity(*density, 0.5f, 3.0f, SurfaceMethod::Crossings);
    EXPECT_EQ(openvdb::GRID_LEVEL_SET, phi->getGridClass());
    EXPECT_NEAR(0.03f, phi->background(), 1e-6f);
    // Away from the block's faces (where the plane's density stops), a band 6 voxels thick.
    std::size_t n = 0;
    for (auto it = phi->cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        if (std::abs(c.x()) > 16 || std::abs(c.y()) > 16 || std::abs(c.z()) > 16)
            continue;
        ASSERT_NEAR(plane(0.01 * c.x(), 0.01 * c.y(), 0.01 * c.z()), *it, 1e-6) << c;
        ++n;
    }
    EXPECT_GT(n, 33u * 33u * 5u);
}

TEST(Surface, CrossingsAreSecondOrderOnASphereWhereFastSweepingIsFirst) {
    // A sphere of 10.3 voxels: distances r - R.
    auto sphere = [](double x, double y, double z) {
        return std::sqrt(x * x + y * y + z * z) - 0.103;
    };
    const auto density = analyticDensity(sphere, 18);
    const auto crossings =
        distanceError(*surfaceFromDensity(*density, 0.5f, 3.0f, SurfaceMethod::Crossings), sphere);
    const auto sweeping = distanceError(
        *surfaceFromDensity(*density, 0.5f, 3.0f, SurfaceMethod::FastSweeping), sphere);
    // Measured: crossings at most 0.027 voxel, 0.006 on average; fast sweeping 0.19 and
    // 0.066; levelSetRebuild (exact distances to its dual-contouring mesh) 0.44 and 0.038.
    EXPECT_LT(crossings.first, 0.05) << crossings.second;
    EXPECT_LT(crossings.second, 0.01);
    EXPECT_GT(sweeping.second, 3.0 * crossings.second) << sweeping.first;
}

TEST(Surface, CrossingsKeepABoxsEdgesAndCorners) {
    // A box 2 x 0.083 by 2 x 0.061 by 2 x 0.072 m: outside its edges and corners the nearest
    // surface point is on the edge or the corner, not on a face's plane.
    auto box = [](double x, double y, double z) {
        const double q[3] = {std::abs(x) - 0.083, std::abs(y) - 0.061, std::abs(z) - 0.072};
        double out = 0.0;
        for (double v : q)
            out += std::max(v, 0.0) * std::max(v, 0.0);
        return std::sqrt(out) + std::min(std::max({q[0], q[1], q[2]}), 0.0);
    };
    const auto density = analyticDensity(box, 16);
    const auto crossings =
        distanceError(*surfaceFromDensity(*density, 0.5f, 3.0f, SurfaceMethod::Crossings), box);
    const auto sweeping =
        distanceError(*surfaceFromDensity(*density, 0.5f, 3.0f, SurfaceMethod::FastSweeping), box);
    // Measured: crossings at most 0.26 voxel (beside the edges), 0.028 on average; fast
    // sweeping 0.82 and 0.059.
    EXPECT_LT(crossings.first, 0.35) << crossings.second;
    EXPECT_LT(crossings.second, 0.04);
    EXPECT_LT(crossings.first, sweeping.first);
    EXPECT_LT(crossings.second, sweeping.second);
}

TEST(Surface, CrossingsTakeInfiniteAndNaNDensitiesAndAOneVoxelBand) {
    // Along z: +inf below the surface's voxel, the iso value exactly at the voxel above a
    // crossing (t = 1), NaN above that; a half width of 1 voxel.
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(0.01));
    auto acc = grid->getAccessor();
    for (int i = -12; i <= 12; ++i)
        for (int j = -12; j <= 12; ++j)
            for (int k = -12; k <= 12; ++k) {
                float v = 0.0f;
                if (k <= -2)
                    v = std::numeric_limits<float>::infinity();
                else if (k <= 0)
                    v = 2.0f;
                else if (k == 1)
                    v = 1.0f; // the iso value: outside, the crossing exactly here
                else if (k == 2)
                    v = std::numeric_limits<float>::quiet_NaN();
                acc.setValue(openvdb::Coord(i, j, k), v);
            }
    for (float halfWidth : {1.0f, 3.0f}) {
        const auto phi = surfaceFromDensity(*grid, 1.0f, halfWidth, SurfaceMethod::Crossings);
        const auto& tree = phi->tree();
        for (int k = -12; k <= 12; ++k) {
            const float v = tree.getValue(openvdb::Coord(3, -4, k));
            ASSERT_TRUE(std::isfinite(v)) << k;
            // Every voxel on its density's side (NaN outside), inside the band or not.
            if (k <= 0) {
                ASSERT_LT(v, 0.0f) << "k " << k << " half width " << halfWidth;
            } else {
                ASSERT_GE(v, 0.0f) << "k " << k << " half width " << halfWidth;
            }
        }
        // The surface at z = 1 voxel: distances k - 1 voxels where the band has them.
        EXPECT_NEAR(0.0f, tree.getValue(openvdb::Coord(3, -4, 1)), 1e-6f);
        if (halfWidth == 3.0f) {
            EXPECT_NEAR(-0.01f, tree.getValue(openvdb::Coord(3, -4, 0)), 1e-6f);
            EXPECT_NEAR(-0.02f, tree.getValue(openvdb::Coord(3, -4, -1)), 1e-6f);
            EXPECT_NEAR(0.01f, tree.getValue(openvdb::Coord(3, -4, 2)), 1e-6f);
        }
    }
}

TEST(Surface, CrossingsKeepTheirPrecisionFarFromTheOriginAndRefuseBeyondTheirKeys) {
    // The tilted plane of CrossingsGiveThePlaneDistanceExactly, 2 million voxels (20 km) out.
    const int far = 2000000;
    const double nx = 0.6, ny = 0.8;
    auto plane = [&](double x, double y, double) { return nx * x + ny * y - 0.003; };
    auto grid = openvdb::FloatGrid::create(0.0f);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(0.01));
    auto acc = grid->getAccessor();
    for (int i = -16; i <= 16; ++i)
        for (int j = -16; j <= 16; ++j)
            for (int k = -16; k <= 16; ++k) {
                const double rho =
                    std::clamp(0.5 - plane(0.01 * i, 0.01 * j, 0.0) / 0.04, 0.0, 1.0);
                if (rho > 0.0)
                    acc.setValue(openvdb::Coord(far + i, j, k), float(rho));
            }
    const auto phi = surfaceFromDensity(*grid, 0.5f, 3.0f, SurfaceMethod::Crossings);
    std::size_t n = 0;
    for (auto it = phi->cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        if (std::abs(c.x() - far) > 10 || std::abs(c.y()) > 10 || std::abs(c.z()) > 10)
            continue;
        ASSERT_NEAR(plane(0.01 * (c.x() - far), 0.01 * c.y(), 0.0), *it, 1e-6) << c;
        ++n;
    }
    EXPECT_GT(n, 21u * 21u * 5u);
    // Beyond 2^23 voxels the leaves' keys would overflow: refused, not wrong.
    auto beyond = openvdb::FloatGrid::create(0.0f);
    beyond->setTransform(openvdb::math::Transform::createLinearTransform(0.01));
    beyond->tree().setValue(openvdb::Coord(0, 0, 9000000), 1.0f);
    EXPECT_THROW(surfaceFromDensity(*beyond, 0.5f, 3.0f, SurfaceMethod::Crossings), RasterError);
}

TEST(Surface, CrossingsFindASurfaceWhoseInsideIsTheBackground) {
    // Background 2 (inside) around an active box of zeros (outside), iso 1: the box's faces.
    auto grid = openvdb::FloatGrid::create(2.0f);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(0.01));
    auto acc = grid->getAccessor();
    for (int i = -5; i <= 5; ++i)
        for (int j = -5; j <= 5; ++j)
            for (int k = -5; k <= 5; ++k)
                acc.setValue(openvdb::Coord(i, j, k), 0.0f);
    const auto phi = surfaceFromDensity(*grid, 1.0f, 3.0f, SurfaceMethod::Crossings);
    const auto& tree = phi->tree();
    EXPECT_GT(phi->activeVoxelCount(), 500u);
    // Along +x from the centre: outside (positive) to x = 5, the surface half way to 6.
    EXPECT_NEAR(0.03f, tree.getValue(openvdb::Coord(0, 0, 0)), 1e-6f);
    EXPECT_NEAR(0.015f, tree.getValue(openvdb::Coord(4, 0, 0)), 1e-6f);
    EXPECT_NEAR(0.005f, tree.getValue(openvdb::Coord(5, 0, 0)), 1e-6f);
    EXPECT_NEAR(-0.005f, tree.getValue(openvdb::Coord(6, 0, 0)), 1e-6f);
    EXPECT_NEAR(-0.015f, tree.getValue(openvdb::Coord(7, 0, 0)), 1e-6f);
}

/// A lattice cube of 24^3 particles (spacing 0.02, 0.48 m across) at voxel 0.01: about six
/// leaves across, so leaves lie wholly inside the fluid, away from the band.
static openvdb::FloatGrid::Ptr cubeDensity() {
    std::vector<float> pos;
    for (int i = 0; i < 24; ++i)
        for (int j = 0; j < 24; ++j)
            for (int k = 0; k < 24; ++k)
                pos.insert(pos.end(), {i * 0.02f, j * 0.02f, k * 0.02f});
    const RasterSettings s = latticeSettings();
    ParticleView view;
    view.count = pos.size() / 3;
    view.positions = pos.data();
    return rasterizeDensity(view, s);
}

TEST(Surface, FastSweepingAndCrossingsOfALargeBodyHaveNoInnerSurface) {
    const auto density = cubeDensity();
    for (SurfaceMethod m : {SurfaceMethod::FastSweeping, SurfaceMethod::Crossings}) {
        const auto fast = surfaceFromDensity(*density, 0.5f, 3.0f, m);
        const auto rebuilt = surfaceFromDensity(*density, 0.5f, 3.0f, SurfaceMethod::MeshRebuild);
        // The same band: no extra voxels (a false surface inside the fluid would add a layer).
        EXPECT_LT(double(fast->activeVoxelCount()), 1.05 * double(rebuilt->activeVoxelCount()));
        EXPECT_GT(double(fast->activeVoxelCount()), 0.95 * double(rebuilt->activeVoxelCount()));
        // Deep inside (the centre, 24 voxels from every face) and along the axis to the surface.
        const auto& a = fast->tree();
        EXPECT_NEAR(-0.03f, a.getValue(openvdb::Coord(24, 24, 24)), 1e-6f);
        EXPECT_FALSE(a.isValueOn(openvdb::Coord(24, 24, 24)));
        for (int i = 24; i < 60; ++i) {
            const openvdb::Coord c(i, 24, 24);
            if (std::abs(rebuilt->tree().getValue(c)) > 0.01f) {
                ASSERT_EQ(a.getValue(c) < 0.0f, rebuilt->tree().getValue(c) < 0.0f) << c;
            }
        }
    }
}

TEST(Surface, FastSweepingAndCrossingsAreTheSameWithOneAndTwoThreads) {
    const auto density = cubeDensity();
    for (SurfaceMethod m : {SurfaceMethod::FastSweeping, SurfaceMethod::Crossings}) {
        openvdb::FloatGrid::Ptr one, two;
        {
            tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
            one = surfaceFromDensity(*density, 0.5f, 3.0f, m);
        }
        {
            tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
            two = surfaceFromDensity(*density, 0.5f, 3.0f, m);
        }
        ASSERT_EQ(one->tree().leafCount(), two->tree().leafCount());
        ASSERT_EQ(one->activeVoxelCount(), two->activeVoxelCount());
        for (auto leaf = one->tree().cbeginLeaf(); leaf; ++leaf) {
            const auto* other = two->tree().probeConstLeaf(leaf->origin());
            ASSERT_NE(nullptr, other) << leaf->origin();
            ASSERT_EQ(leaf->getValueMask(), other->getValueMask()) << leaf->origin();
            ASSERT_EQ(0, std::memcmp(leaf->buffer().data(), other->buffer().data(),
                                     sizeof(float) * leaf->SIZE))
                << leaf->origin();
        }
    }
}

TEST(Surface, NoFluidAboveTheIsoValueGivesAnEmptyLevelSet) {
    // One particle: its density peak is far below 0.5 rho0.
    std::vector<float> pos{0.0f, 0.0f, 0.0f};
    RasterSettings s;
    s.voxelSize = 0.01f;
    s.supportRadius = 0.04f;
    s.restDensity = 1000.0f;
    s.particleMass = 0.008f;
    ParticleView view;
    view.count = 1;
    view.positions = pos.data();
    const auto density = rasterizeDensity(view, s);
    ASSERT_GT(density->activeVoxelCount(), 0u);
    for (SurfaceMethod m :
         {SurfaceMethod::FastSweeping, SurfaceMethod::MeshRebuild, SurfaceMethod::Crossings}) {
        const auto surface = surfaceFromDensity(*density, 0.5f, 3.0f, m);
        EXPECT_EQ(0u, surface->activeVoxelCount());
        EXPECT_NEAR(0.03f, surface->tree().getValue(openvdb::Coord(0, 0, 0)), 1e-6f);
    }
}

TEST(Surface, AnOffsetMovesTheZeroCrossingOutwardsByIt) {
    const Ball ball;
    for (SurfaceMethod m : {SurfaceMethod::Crossings, SurfaceMethod::FastSweeping}) {
        const auto plain = surfaceFromDensity(*ball.density, 0.5f, 3.0f, m);
        const float offset = 0.015f; // 1.5 voxels
        const auto moved = surfaceFromDensity(*ball.density, 0.5f, 3.0f, m, offset);
        EXPECT_EQ(openvdb::GRID_LEVEL_SET, moved->getGridClass());
        EXPECT_NEAR(0.03f, moved->background(), 1e-6f);
        const auto acc = plain->getConstAccessor();
        std::size_t compared = 0, inner = 0;
        for (auto it = moved->cbeginValueOn(); it; ++it) {
            ASSERT_LT(std::abs(*it), 0.03f + 1e-6f) << it.getCoord();
            const float before = acc.getValue(it.getCoord());
            if (std::abs(before) < 0.025f) { // where the plain band knows the distance
                EXPECT_NEAR(before - offset, *it, 1e-4f) << it.getCoord();
                ++compared;
            }
            inner += *it < 0.0f && before > 0.0f; // outside the iso surface, inside the moved one
        }
        EXPECT_GT(compared, 1000u);
        EXPECT_GT(inner, 500u);
        // Deep inside and far outside: the band's limits, as without an offset.
        EXPECT_NEAR(-0.03f, moved->tree().getValue(openvdb::Coord(0, 0, 0)), 1e-6f);
        EXPECT_NEAR(0.03f, moved->tree().getValue(openvdb::Coord(40, 0, 0)), 1e-6f);
        // A negative offset moves it inwards.
        const auto shrunk = surfaceFromDensity(*ball.density, 0.5f, 3.0f, m, -offset);
        EXPECT_LT(insideVolume(*shrunk), insideVolume(*plain));
        EXPECT_GT(insideVolume(*moved), insideVolume(*plain));
    }
}

TEST(Surface, FlatSurfaceShiftIsNoneIsotropicAndAboutASpacingAnisotropic) {
    RasterSettings s = latticeSettings();
    s.particleSpacing = 0.02f;
    EXPECT_EQ(0.0f, flatSurfaceShift(s));
    s.kernel = SurfaceKernel::Anisotropic;
    const float shift = flatSurfaceShift(s);
    // Yu and Turk's centres move a flat surface layer in by lambda x about a spacing: 0.94 d
    // measured, averaged over the lattice's orientations to the surface (1.04 d where the
    // top layer is a lattice plane).
    EXPECT_GT(shift, 0.9f * 0.02f);
    EXPECT_LT(shift, 1.0f * 0.02f);
    EXPECT_EQ(shift, flatSurfaceShift(s)); // the same lattices, the same bits
    // Without moving the centres, the flattened kernels alone hardly move a surface that cuts
    // the lattice at any angle (they reach less far above a lattice plane, but not on average).
    s.anisotropy.smoothing = 0.0f;
    const float flatOnly = flatSurfaceShift(s);
    EXPECT_LT(std::abs(flatOnly), 0.05f * shift);
    s.particleSpacing = 0.0f;
    EXPECT_THROW(flatSurfaceShift(s), RasterError);
}

TEST(Surface, TheShiftedAnisotropicBallGetsBackTheIsotropicVolume) {
    const Ball iso, aniso(SurfaceKernel::Anisotropic);
    const double reference = insideVolume(*surfaceFromDensity(*iso.density, 0.5f, 3.0f));
    const float shift = flatSurfaceShift(aniso.settings);
    const double raw = insideVolume(*surfaceFromDensity(*aniso.density, 0.5f, 3.0f));
    const double moved = insideVolume(
        *surfaceFromDensity(*aniso.density, 0.5f, 3.0f, SurfaceMethod::Crossings, shift));
    // The anisotropic iso surface holds half the ball (0.53, its radius 0.81 of the
    // isotropic one: moved in by 0.95 d); moved out by the shift averaged over the lattice's
    // orientations (0.94 d) it holds the isotropic ball's volume (1.005 measured); the shift
    // of a lattice plane's top (1.04 d) gave 1.066.
    EXPECT_LT(raw, 0.6 * reference);
    EXPECT_NEAR(1.005, moved / reference, 0.005) << raw / reference;
}

TEST(Surface, BadIsoValueOrBandIsRejected) {
    const Ball ball;
    EXPECT_THROW(surfaceFromDensity(*ball.density, 0.5f, 3.0f, SurfaceMethod::FastSweeping, NAN),
                 RasterError);
    EXPECT_THROW(surfaceFromDensity(*ball.density, 0.0f, 3.0f), RasterError);
    EXPECT_THROW(surfaceFromDensity(*ball.density, 0.5f, 0.5f), RasterError);
    EXPECT_THROW(surfaceFromDensity(*ball.density, NAN, 3.0f), RasterError);
}
