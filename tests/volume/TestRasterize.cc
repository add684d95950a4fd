/// @file TestRasterize.cc
/// Exact kernel values on one and two particles, sparsity against brute force, mass
/// conservation, a normalised lattice, velocity, thread-count independence, bad input.

#include "volume/Rasterize.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace {

using sph::volume::ParticleView;
using sph::volume::RasterSettings;

constexpr double kPi = 3.14159265358979323846;

/// m W_poly6(r, h) / rho0, by hand, in double.
double expectedValue(double r2, const RasterSettings& s) {
    const double h = s.supportRadius, h2 = h * h;
    if (r2 >= h2)
        return 0.0;
    return s.particleMass / s.restDensity * 315.0 / (64.0 * kPi * std::pow(h, 9.0)) *
           std::pow(h2 - r2, 3.0);
}

double dist2(const openvdb::Coord& ijk, double voxel, const float* p) {
    double r2 = 0.0;
    for (int a = 0; a < 3; ++a) {
        const double d = ijk[a] * voxel - double(p[a]);
        r2 += d * d;
    }
    return r2;
}

ParticleView viewOf(const std::vector<float>& pos, const std::vector<float>* vel = nullptr,
                    const std::vector<float>* rho = nullptr) {
    ParticleView v;
    v.count = pos.size() / 3;
    v.positions = pos.data();
    v.velocities = vel ? vel->data() : nullptr;
    v.densities = rho ? rho->data() : nullptr;
    return v;
}

std::vector<float> randomBox(std::size_t n, float lo, float hi, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(lo, hi);
    std::vector<float> p(3 * n);
    for (float& x : p)
        x = u(rng);
    return p;
}

/// A cubic lattice of n^3 particles of spacing d starting at `origin`.
std::vector<float> lattice(int n, float d, float origin) {
    std::vector<float> p;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                p.push_back(origin + i * d);
                p.push_back(origin + j * d);
                p.push_back(origin + k * d);
            }
    return p;
}

RasterSettings settings(float voxel, float h, float mass = 0.008f) {
    RasterSettings s;
    s.voxelSize = voxel;
    s.supportRadius = h;
    s.particleMass = mass;
    s.restDensity = 1000.0f;
    return s;
}

/// rasterize() with TBB allowed @a threads threads.
sph::volume::RasterGrids rasterizeOn(int threads, const ParticleView& view,
                                     const RasterSettings& s) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return sph::volume::rasterize(view, s);
}

/// The leaves of @a a and @a b, visited in order, have the same origins and the same bytes.
template <typename TreeT> testing::AssertionResult sameLeafBytes(const TreeT& a, const TreeT& b) {
    constexpr std::size_t kBytes = TreeT::LeafNodeType::SIZE * sizeof(typename TreeT::ValueType);
    auto x = a.cbeginLeaf();
    auto y = b.cbeginLeaf();
    for (; x && y; ++x, ++y) {
        if (x->origin() != y->origin())
            return ::testing::AssertionFailure()
                   << "leaf at " << x->origin() << " against " << y->origin();
        if (std::memcmp(x->buffer().data(), y->buffer().data(), kBytes) != 0)
            return ::testing::AssertionFailure() << "the leaves at " << x->origin() << " differ";
    }
    return ::testing::AssertionSuccess();
}

} // namespace

TEST(Rasterize, GridIsANamedFogVolumeWithVoxelCentresAtIndexTimesVoxel) {
    const std::vector<float> pos = {0.0f, 0.0f, 0.0f};
    const auto grids = sph::volume::rasterize(viewOf(pos), settings(0.01f, 0.04f));
    ASSERT_TRUE(grids.density);
    EXPECT_FALSE(grids.vel); // no velocities given
    EXPECT_EQ("density", grids.density->getName());
    EXPECT_EQ(openvdb::GRID_FOG_VOLUME, grids.density->getGridClass());
    EXPECT_EQ(0.0f, grids.density->background());
    const openvdb::Vec3d c = grids.density->indexToWorld(openvdb::Coord(1, -2, 3));
    const double voxel = 0.01f; // the transform holds the float voxel size exactly
    EXPECT_DOUBLE_EQ(1 * voxel, c.x());
    EXPECT_DOUBLE_EQ(-2 * voxel, c.y());
    EXPECT_DOUBLE_EQ(3 * voxel, c.z());
}

TEST(Rasterize, OneParticleGivesTheKernelAtEveryVoxelCentre) {
    const RasterSettings s = settings(0.01f, 0.04f);
    const std::vector<float> pos = {0.013f, -0.021f, 0.004f};
    const auto grid = sph::volume::rasterizeDensity(viewOf(pos), s);

    // One voxel by hand: (1, -2, 0) is at (0.01, -0.02, 0): r^2 = 0.003^2 + 0.001^2 + 0.004^2
    // = 2.6e-5; W = 315 / (64 pi 0.04^9) (0.0016 - 2.6e-5)^3 = 5.976416e12 * 3.899547e-9
    // = 23305.31 per m^3; times m / rho0 = 8e-6 gives 0.1864425.
    const double byHand = 0.008 / 1000.0 * 315.0 / (64.0 * kPi * std::pow(0.04, 9.0)) *
                          std::pow(0.0016 - 2.6e-5, 3.0);
    const float v = grid->tree().getValue(openvdb::Coord(1, -2, 0));
    EXPECT_NEAR(byHand, v, 1e-5 * byHand);
    EXPECT_NEAR(0.1864425, v, 2e-6);

    std::size_t checked = 0;
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const double want = expectedValue(dist2(it.getCoord(), 0.01, pos.data()), s);
        ASSERT_NEAR(want, *it, 2e-6 * std::max(want, 1.0)) << it.getCoord();
        ++checked;
    }
    // Voxels within 0.04 of the particle, counted by brute force over a box around it.
    std::size_t expected = 0;
    for (int i = -10; i <= 10; ++i)
        for (int j = -10; j <= 10; ++j)
            for (int k = -10; k <= 10; ++k)
                if (dist2(openvdb::Coord(i, j, k), 0.01, pos.data()) < 0.04 * 0.04)
                    ++expected;
    EXPECT_EQ(expected, checked);
    EXPECT_EQ(expected, grid->activeVoxelCount());
}

TEST(Rasterize, TwoParticlesAdd) {
    const RasterSettings s = settings(0.01f, 0.04f);
    const std::vector<float> a = {0.013f, -0.021f, 0.004f}, b = {0.041f, -0.002f, -0.017f};
    const std::vector<float> both = {a[0], a[1], a[2], b[0], b[1], b[2]};
    const auto ga = sph::volume::rasterizeDensity(viewOf(a), s);
    const auto gb = sph::volume::rasterizeDensity(viewOf(b), s);
    const auto gab = sph::volume::rasterizeDensity(viewOf(both), s);
    std::size_t shared = 0;
    for (auto it = gab->cbeginValueOn(); it; ++it) {
        const float va = ga->tree().getValue(it.getCoord());
        const float vb = gb->tree().getValue(it.getCoord());
        ASSERT_NEAR(va + vb, *it, 1e-6f * (va + vb)) << it.getCoord();
        if (va > 0.0f && vb > 0.0f)
            ++shared;
    }
    EXPECT_GT(shared, 50u); // the supports overlap
    auto unionTopology = ga->deepCopy();
    unionTopology->topologyUnion(*gb);
    EXPECT_EQ(unionTopology->activeVoxelCount(), gab->activeVoxelCount());
}

TEST(Rasterize, ActiveVoxelsAreExactlyThoseWithinSupportOfAParticle) {
    // Around the origin, so negative block coordinates are exercised too.
    const RasterSettings s = settings(0.01f, 0.027f);
    const std::vector<float> pos = randomBox(150, -0.12f, 0.09f, 7);
    const auto grid = sph::volume::rasterizeDensity(viewOf(pos), s);

    std::set<std::tuple<int, int, int>> near;
    const double h2 = double(s.supportRadius) * s.supportRadius;
    for (std::size_t p = 0; p < pos.size() / 3; ++p) {
        const int ci = int(std::lround(pos[3 * p] / 0.01));
        const int cj = int(std::lround(pos[3 * p + 1] / 0.01));
        const int ck = int(std::lround(pos[3 * p + 2] / 0.01));
        for (int i = ci - 4; i <= ci + 4; ++i)
            for (int j = cj - 4; j <= cj + 4; ++j)
                for (int k = ck - 4; k <= ck + 4; ++k)
                    if (dist2(openvdb::Coord(i, j, k), 0.01, &pos[3 * p]) < h2)
                        near.emplace(i, j, k);
    }
    EXPECT_EQ(near.size(), grid->activeVoxelCount());
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        ASSERT_GT(*it, 0.0f);
        ASSERT_TRUE(near.count({c.x(), c.y(), c.z()})) << c;
    }
    // Inactive voxels hold the background.
    EXPECT_EQ(0.0f, grid->tree().getValue(openvdb::Coord(1000, 0, 0)));
}

TEST(Rasterize, TotalMassIsConservedAndConvergesAsVoxelsShrink) {
    // sum rho/rho0 * voxel^3 * rho0 = sum_j m * (midpoint rule for the integral of W = 1).
    const float h = 0.04f, m = 0.008f;
    const std::vector<float> pos = randomBox(400, -0.1f, 0.1f, 11);
    const double totalMass = double(m) * 400;
    double previousError = 1.0;
    for (float voxel : {0.02f, 0.01f, 0.005f}) {
        const auto grid = sph::volume::rasterizeDensity(viewOf(pos), settings(voxel, h, m));
        double sum = 0.0;
        for (auto it = grid->cbeginValueOn(); it; ++it)
            sum += *it;
        const double mass = sum * std::pow(double(voxel), 3.0) * 1000.0;
        const double error = std::abs(mass / totalMass - 1.0);
        EXPECT_LT(error, voxel <= 0.01f ? 1e-3 : 3e-2) << "voxel " << voxel;
        EXPECT_LT(error, previousError) << "voxel " << voxel;
        previousError = error;
    }
}

TEST(Rasterize, NormalisedLatticeGivesOneInside) {
    // Mass chosen as the solver does: rho at a lattice particle equals rho0.
    const float d = 0.02f, h = 0.04f;
    double kernelSum = 0.0;
    for (int i = -2; i <= 2; ++i)
        for (int j = -2; j <= 2; ++j)
            for (int k = -2; k <= 2; ++k) {
                const double r2 = d * d * double(i * i + j * j + k * k);
                kernelSum += expectedValue(r2, settings(0.01f, h, 1000.0f)); // m/rho0 = 1
            }
    const float mass = float(1000.0 / kernelSum);
    const std::vector<float> pos = lattice(12, d, -0.11f); // -0.11 .. 0.11
    const auto grid = sph::volume::rasterizeDensity(viewOf(pos), settings(0.005f, h, mass));
    double lo = 1e9, hi = -1e9;
    std::size_t inside = 0;
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const openvdb::Vec3d x = grid->indexToWorld(it.getCoord());
        if (std::abs(x.x()) > 0.07 || std::abs(x.y()) > 0.07 || std::abs(x.z()) > 0.07)
            continue;
        lo = std::min(lo, double(*it));
        hi = std::max(hi, double(*it));
        ++inside;
    }
    EXPECT_GT(inside, 20000u);
    EXPECT_NEAR(1.0, lo, 0.03);
    EXPECT_NEAR(1.0, hi, 0.03);
    // At a lattice site it is exactly the normalisation.
    EXPECT_NEAR(1.0, grid->tree().getValue(openvdb::Coord(-2, -2, -2)), 1e-5); // (-0.01)^3
}

TEST(Rasterize, UniformVelocityIsReproducedOnTheDensityTopology) {
    const std::vector<float> pos = randomBox(300, -0.08f, 0.08f, 3);
    std::vector<float> vel, rho;
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(900.0f, 1100.0f);
    for (std::size_t p = 0; p < 300; ++p) {
        vel.insert(vel.end(), {1.5f, -0.5f, 2.0f});
        rho.push_back(u(rng));
    }
    const std::vector<float>* none = nullptr;
    for (const std::vector<float>* densities : {none, (const std::vector<float>*)&rho}) {
        const auto grids =
            sph::volume::rasterize(viewOf(pos, &vel, densities), settings(0.01f, 0.04f));
        ASSERT_TRUE(grids.vel);
        EXPECT_EQ("vel", grids.vel->getName());
        EXPECT_EQ(openvdb::VEC_CONTRAVARIANT_RELATIVE, grids.vel->getVectorType());
        EXPECT_EQ(openvdb::GRID_UNKNOWN, grids.vel->getGridClass());
        EXPECT_TRUE(grids.vel->tree().hasSameTopology(grids.density->tree()));
        EXPECT_EQ(grids.density->transform(), grids.vel->transform());
        for (auto it = grids.vel->cbeginValueOn(); it; ++it) {
            ASSERT_NEAR(1.5f, it->x(), 1e-5f);
            ASSERT_NEAR(-0.5f, it->y(), 1e-5f);
            ASSERT_NEAR(2.0f, it->z(), 1e-5f);
        }
    }
}

TEST(Rasterize, VelocityIsTheShepardAverageOfTwoParticles) {
    // Equal-mass particles with densities 1000 and 500: weights W / rho_j.
    const RasterSettings s = settings(0.01f, 0.04f);
    const std::vector<float> pos = {0.0f, 0.0f, 0.0f, 0.03f, 0.0f, 0.0f};
    const std::vector<float> vel = {1.0f, 0.0f, 0.0f, 0.0f, 2.0f, 0.0f};
    const std::vector<float> rho = {1000.0f, 500.0f};
    const auto grids = sph::volume::rasterize(viewOf(pos, &vel, &rho), s);
    const openvdb::Coord c(1, 1, 0); // (0.01, 0.01, 0)
    const double wa = expectedValue(0.0002, s) / 1000.0, wb = expectedValue(0.0005, s) / 500.0;
    const openvdb::Vec3f v = grids.vel->tree().getValue(c);
    EXPECT_NEAR(wa / (wa + wb), v.x(), 1e-6);
    EXPECT_NEAR(2.0 * wb / (wa + wb), v.y(), 1e-6);
    EXPECT_EQ(0.0f, v.z());
    // Only the first particle reaches (-3, 0, 0): its own velocity.
    EXPECT_EQ(openvdb::Vec3f(1.0f, 0.0f, 0.0f), grids.vel->tree().getValue({-3, 0, 0}));
}

TEST(Rasterize, ResultsAreBitIdenticalForOneAndTwoThreads) {
    const std::vector<float> pos = randomBox(20000, -0.3f, 0.2f, 13);
    const std::vector<float> vel = randomBox(20000, -1.0f, 1.0f, 17);
    const RasterSettings s = settings(0.01f, 0.03f);
    const auto one = rasterizeOn(1, viewOf(pos, &vel), s);
    const auto two = rasterizeOn(2, viewOf(pos, &vel), s);
    ASSERT_EQ(one.density->tree().leafCount(), two.density->tree().leafCount());
    ASSERT_TRUE(one.density->tree().hasSameTopology(two.density->tree()));
    ASSERT_TRUE(one.vel->tree().hasSameTopology(two.vel->tree()));
    ASSERT_TRUE(sameLeafBytes(one.density->tree(), two.density->tree()));
    ASSERT_TRUE(sameLeafBytes(one.vel->tree(), two.vel->tree()));
}

TEST(Rasterize, NoParticlesGiveEmptyGrids) {
    const auto grids = sph::volume::rasterize(ParticleView{}, settings(0.01f, 0.04f));
    ASSERT_TRUE(grids.density);
    EXPECT_TRUE(grids.density->empty());
}

TEST(Rasterize, BadInputIsRejectedWithTheFieldNamed) {
    const std::vector<float> pos = {0.0f, 0.0f, 0.0f, 0.1f, NAN, 0.0f};
    auto message = [](const ParticleView& v, const RasterSettings& s) -> std::string {
        try {
            sph::volume::rasterize(v, s);
        } catch (const sph::volume::RasterError& e) {
            return e.what();
        }
        return "no error";
    };
    EXPECT_EQ("particle 1: position is not finite", message(viewOf(pos), settings(0.01f, 0.04f)));
    EXPECT_NE(std::string::npos,
              message(viewOf({0.f, 0.f, 0.f}), settings(0.0f, 0.04f)).find("voxelSize"));
    EXPECT_NE(std::string::npos,
              message(viewOf({0.f, 0.f, 0.f}), settings(0.01f, -1.0f)).find("supportRadius"));
    ParticleView nullPositions;
    nullPositions.count = 3;
    EXPECT_EQ("particles: positions is null", message(nullPositions, settings(0.01f, 0.04f)));
    const std::vector<float> far = {1.0e5f, 0.0f, 0.0f};
    EXPECT_NE(std::string::npos,
              message(viewOf(far), settings(0.001f, 0.004f)).find("particle 0: position"));
    const std::vector<float> one = {0.f, 0.f, 0.f}, v = {0.f, 0.f, 0.f}, rho = {0.0f};
    EXPECT_EQ("particle 0: density is not a finite positive number",
              message(viewOf(one, &v, &rho), settings(0.01f, 0.04f)));
}

TEST(Rasterize, PruningKeepsExactlyTheVoxelsAboveTheThreshold) {
    RasterSettings s = settings(0.01f, 0.027f);
    const std::vector<float> pos = randomBox(150, -0.12f, 0.09f, 7);
    const auto full = sph::volume::rasterizeDensity(viewOf(pos), s);
    s.pruneBelow = 0.05f;
    const auto pruned = sph::volume::rasterizeDensity(viewOf(pos), s);
    openvdb::Index64 above = 0;
    auto acc = pruned->getConstAccessor();
    for (auto it = full->cbeginValueOn(); it; ++it) {
        const bool keep = *it > 0.05f;
        above += keep;
        ASSERT_EQ(keep, acc.isValueOn(it.getCoord())) << it.getCoord() << " " << *it;
        if (keep) {
            ASSERT_EQ(*it, acc.getValue(it.getCoord()));
        }
    }
    EXPECT_EQ(above, pruned->activeVoxelCount());
    EXPECT_LT(pruned->activeVoxelCount(), full->activeVoxelCount());
    EXPECT_GT(pruned->activeVoxelCount(), 0u);
    s.pruneBelow = 1.0f;
    EXPECT_THROW(sph::volume::rasterizeDensity(viewOf(pos), s), sph::volume::RasterError);
}

namespace {

/// Brute force in double: for every voxel within h of a particle, sum_j m W / rho0 and the
/// Shepard velocity sum_j (v_j / rho_j) W / sum_j W / rho_j.
struct Reference {
    std::map<std::tuple<int, int, int>, double> density;
    std::map<std::tuple<int, int, int>, openvdb::Vec3d> vel;
};

Reference bruteForce(const std::vector<float>& pos, const std::vector<float>& vel,
                     const std::vector<float>& rho, const RasterSettings& s) {
    Reference ref;
    std::map<std::tuple<int, int, int>, double> weight;
    const double voxel = s.voxelSize, h = s.supportRadius;
    const int reach = int(std::ceil(h / voxel)) + 1;
    for (std::size_t p = 0; p < pos.size() / 3; ++p) {
        const int c[3] = {int(std::lround(pos[3 * p] / voxel)),
                          int(std::lround(pos[3 * p + 1] / voxel)),
                          int(std::lround(pos[3 * p + 2] / voxel))};
        for (int i = c[0] - reach; i <= c[0] + reach; ++i)
            for (int j = c[1] - reach; j <= c[1] + reach; ++j)
                for (int k = c[2] - reach; k <= c[2] + reach; ++k) {
                    const double r2 = dist2(openvdb::Coord(i, j, k), voxel, &pos[3 * p]);
                    if (r2 >= h * h)
                        continue;
                    const double w = expectedValue(r2, s);
                    const auto key = std::make_tuple(i, j, k);
                    ref.density[key] += w;
                    weight[key] += w / rho[p];
                    ref.vel[key] += openvdb::Vec3d(vel[3 * p], vel[3 * p + 1], vel[3 * p + 2]) *
                                    (w / rho[p]);
                }
    }
    for (auto& [key, v] : ref.vel)
        v /= weight[key];
    return ref;
}

} // namespace

TEST(Rasterize, MatchesBruteForceForSeveralSupportToVoxelRatios) {
    // Ratios 2.7 and 8 (the solver's default) reach one block around a particle's block;
    // 11.3 reaches two. Particles straddle the origin, so negative blocks are exercised.
    const std::pair<float, float> voxelAndSupport[] = {
        {0.01f, 0.027f}, {0.005f, 0.04f}, {0.0035f, 0.0395f}};
    for (const auto& [voxel, h] : voxelAndSupport) {
        const RasterSettings s = settings(voxel, h);
        const std::size_t n = 60;
        const std::vector<float> pos = randomBox(n, -0.06f, 0.05f, 23);
        const std::vector<float> vel = randomBox(n, -2.0f, 2.0f, 29);
        std::vector<float> rho = randomBox(n, 900.0f, 1100.0f, 31);
        rho.resize(n);
        const Reference ref = bruteForce(pos, vel, rho, s);
        const auto grids = sph::volume::rasterize(viewOf(pos, &vel, &rho), s);
        SCOPED_TRACE(testing::Message() << "voxel " << voxel << " h " << s.supportRadius);
        EXPECT_EQ(ref.density.size(), grids.density->activeVoxelCount());
        EXPECT_TRUE(grids.vel->tree().hasSameTopology(grids.density->tree()));
        auto density = grids.density->getConstAccessor();
        auto velocity = grids.vel->getConstAccessor();
        for (const auto& [key, want] : ref.density) {
            const openvdb::Coord c(std::get<0>(key), std::get<1>(key), std::get<2>(key));
            ASSERT_TRUE(density.isValueOn(c)) << c << " " << want;
            ASSERT_NEAR(want, density.getValue(c), 1e-5 * std::max(want, 1.0)) << c;
            // Where only the rim of a support reaches (rho/rho0 < 1e-3), the float kernel's
            // relative error (q = 1 - r^2/h^2 cancels) makes the weights, hence the average,
            // imprecise; it is still a convex combination of the particle velocities.
            const openvdb::Vec3d v = ref.vel.at(key);
            const openvdb::Vec3f got = velocity.getValue(c);
            for (int a = 0; a < 3; ++a) {
                if (want > 1e-3)
                    ASSERT_NEAR(v[a], got[a], 1e-4 * std::max(1.0, std::abs(v[a]))) << c;
                else
                    ASSERT_LE(std::abs(got[a]), 2.0f) << c;
            }
        }
    }
}

TEST(Rasterize, VelocityIsBitIdenticalForOneAndTwoThreadsWithAWideKernel) {
    // h = 11.3 voxels: the leaves gather from two blocks around them.
    const std::vector<float> pos = randomBox(6000, -0.2f, 0.15f, 37);
    const std::vector<float> vel = randomBox(6000, -1.0f, 1.0f, 41);
    std::vector<float> rho = randomBox(6000, 950.0f, 1050.0f, 43);
    rho.resize(6000);
    RasterSettings s = settings(0.0035f, 0.0395f);
    s.pruneBelow = 1e-3f;
    const auto one = rasterizeOn(1, viewOf(pos, &vel, &rho), s);
    const auto two = rasterizeOn(2, viewOf(pos, &vel, &rho), s);
    ASSERT_TRUE(one.density->tree().hasSameTopology(two.density->tree()));
    ASSERT_TRUE(one.vel->tree().hasSameTopology(two.vel->tree()));
    ASSERT_TRUE(sameLeafBytes(one.density->tree(), two.density->tree()));
    ASSERT_TRUE(sameLeafBytes(one.vel->tree(), two.vel->tree()));
}

TEST(Rasterize, SharesOfTheLeavesMergeIntoTheWholeGrids) {
    // sph_sim on several processes: each makes the leaves whose origin lies in its slab of the
    // share axis, from its particles and halo alone (those within shareReach() of the slab,
    // in the whole frame's order); the shares are packed, sent and merged. The result has the
    // leaves, masks and every value (inactive voxels' too, with pruning) of one rasterisation
    // of all, for either kernel (the anisotropic one with and without its inflating step).
    // A flat box, long across the share axes (x and z) against the anisotropic reach.
    std::vector<float> pos = randomBox(30000, -0.3f, 0.3f, 21);
    for (std::size_t i = 0; i < pos.size(); i += 3) {
        pos[i] *= 4.0f;
        pos[i + 2] *= 4.0f;
    }
    const std::vector<float> vel = randomBox(30000, -1.0f, 1.0f, 22);
    const ParticleView view = viewOf(pos, &vel);
    constexpr double kInf = std::numeric_limits<double>::infinity();
    for (int variant = 0; variant < 3; ++variant) {
        RasterSettings s = settings(0.02f, 0.06f);
        s.pruneBelow = 1e-3f;
        if (variant > 0) s.kernel = sph::volume::SurfaceKernel::Anisotropic;
        if (variant == 2) s.anisotropy.inflation = -0.5f;
        const sph::volume::RasterGrids whole = sph::volume::rasterize(view, s);
        const sph::volume::ShareReach reach = sph::volume::shareReach(s);
        for (int axis : {0, 2})
            for (int count : {2, 5}) { // two edge shares; three interior ones between two
                std::vector<sph::volume::RasterGrids> shares;
                std::size_t held = 0;
                for (int index = 0; index < count; ++index) {
                    RasterSettings share = s;
                    share.shareAxis = axis;
                    share.shareFrom = index == 0 ? -kInf : -1.2 + 2.4 * index / count;
                    share.shareTo = index == count - 1 ? kInf : -1.2 + 2.4 * (index + 1) / count;
                    std::vector<float> p, v;
                    for (std::size_t i = 0; i < pos.size() / 3; ++i) {
                        const double at = pos[3 * i + std::size_t(axis)];
                        if (at < share.shareFrom - reach.below || at >= share.shareTo + reach.above)
                            continue;
                        p.insert(p.end(), &pos[3 * i], &pos[3 * i] + 3);
                        v.insert(v.end(), &vel[3 * i], &vel[3 * i] + 3);
                    }
                    held += p.size() / 3;
                    shares.push_back(sph::volume::rasterize(viewOf(p, &v), share));
                }
                const std::string what = "variant " + std::to_string(variant) + ", axis " +
                                         std::to_string(axis) + ", " + std::to_string(count) +
                                         " shares";
                EXPECT_LT(held, std::size_t(count) * pos.size() / 3) << what; // not all everywhere
                std::size_t leaves = 0;
                for (const auto& g : shares) leaves += g.density->tree().leafCount();
                EXPECT_EQ(leaves, whole.density->tree().leafCount()) << what;
                for (int index = 1; index < count; ++index)
                    sph::volume::mergeLeaves(shares[0], sph::volume::packLeaves(shares[index]));
                EXPECT_EQ(shares[0].density->activeVoxelCount(), whole.density->activeVoxelCount())
                    << what;
                EXPECT_TRUE(sameLeafBytes(shares[0].density->tree(), whole.density->tree())) << what;
                EXPECT_TRUE(sameLeafBytes(shares[0].vel->tree(), whole.vel->tree())) << what;
                for (auto a = shares[0].density->tree().cbeginLeaf(); a; ++a)
                    EXPECT_EQ(a->getValueMask(),
                              whole.density->tree().probeConstLeaf(a->origin())->getValueMask())
                        << what;
            }
    }
    // A share merged twice, cut short, or that does not exist is an error, not a crash.
    RasterSettings half = settings(0.02f, 0.06f);
    half.shareAxis = 1;
    half.shareTo = 0.0;
    sph::volume::RasterGrids first = sph::volume::rasterize(view, half);
    const std::string packed = sph::volume::packLeaves(first);
    EXPECT_THROW(sph::volume::mergeLeaves(first, packed), sph::volume::RasterError);
    EXPECT_THROW(sph::volume::mergeLeaves(first, packed.substr(0, packed.size() / 2)),
                 sph::volume::RasterError);
    half.shareFrom = 0.1;
    EXPECT_THROW(sph::volume::rasterize(view, half), sph::volume::RasterError);
    half.shareFrom = -1.0;
    half.shareAxis = 3;
    EXPECT_THROW(sph::volume::rasterize(view, half), sph::volume::RasterError);
}

TEST(Rasterize, AShareTooNarrowInItsParticlesDiffers) {
    // The reach is needed: the same share from the particles of its interval alone (no halo)
    // misses the leaves' contributions from across its edges.
    const std::vector<float> pos = randomBox(3000, -0.3f, 0.3f, 21);
    RasterSettings s = settings(0.02f, 0.06f);
    s.shareAxis = 0;
    s.shareFrom = -0.1;
    s.shareTo = 0.1;
    std::vector<float> inside;
    for (std::size_t i = 0; i < pos.size() / 3; ++i)
        if (pos[3 * i] >= s.shareFrom && pos[3 * i] < s.shareTo)
            inside.insert(inside.end(), &pos[3 * i], &pos[3 * i] + 3);
    const sph::volume::RasterGrids all = sph::volume::rasterize(viewOf(pos), s);
    const sph::volume::RasterGrids cut = sph::volume::rasterize(viewOf(inside), s);
    EXPECT_FALSE(sameLeafBytes(all.density->tree(), cut.density->tree()));
}

namespace {

/// m W(r, h) / rho0 of the cubic spline and of Wendland C2 (support h), by hand, in double.
double expectedOf(sph::volume::DensityKernel k, double r2, const RasterSettings& s) {
    const double h = s.supportRadius, q = std::sqrt(r2) / h;
    if (q >= 1.0)
        return 0.0;
    const double perVolume = s.particleMass / s.restDensity / (h * h * h);
    if (k == sph::volume::DensityKernel::CubicSpline)
        return perVolume * 8.0 / kPi *
               (q <= 0.5 ? 6.0 * q * q * q - 6.0 * q * q + 1.0 : 2.0 * std::pow(1.0 - q, 3.0));
    return perVolume * 21.0 / (2.0 * kPi) * std::pow(1.0 - q, 4.0) * (1.0 + 4.0 * q);
}

} // namespace

// The run's own kernel (kernel.type; RasterSettings::densityKernel): one particle gives the
// kernel at every voxel centre within its support, none beyond.
TEST(Rasterize, TheCubicSplineAndWendlandKernelsAtEveryVoxelCentre) {
    for (const auto k :
         {sph::volume::DensityKernel::CubicSpline, sph::volume::DensityKernel::WendlandC2}) {
        SCOPED_TRACE(sph::volume::densityKernelName(k));
        RasterSettings s = settings(0.01f, 0.04f);
        s.densityKernel = k;
        const std::vector<float> pos = {0.013f, -0.021f, 0.004f};
        const auto grid = sph::volume::rasterizeDensity(viewOf(pos), s);
        // (1, -2, 0): r^2 = 2.6e-5, q = 0.1274755; the cubic spline's inner piece
        // 8 / (pi 0.04^3) (6 q^3 - 6 q^2 + 1) = 39788.74 x 0.914929 = 36403.9 per m^3, times
        // m / rho0 = 8e-6: 0.291231; Wendland's 21 / (2 pi 0.04^3) (1 - q)^4 (1 + 4 q)
        // = 52222.72 x 0.579576 x 1.509902 = 45700.3, times 8e-6: 0.365602.
        const float v = grid->tree().getValue(openvdb::Coord(1, -2, 0));
        EXPECT_NEAR(k == sph::volume::DensityKernel::CubicSpline ? 0.291231 : 0.365602, v, 2e-6);
        std::size_t checked = 0, inner = 0;
        for (auto it = grid->cbeginValueOn(); it; ++it) {
            const double r2 = dist2(it.getCoord(), 0.01, pos.data());
            const double want = expectedOf(k, r2, s);
            ASSERT_NEAR(want, *it, 1e-5 * std::max(want, 0.01)) << it.getCoord();
            inner += r2 < 0.02 * 0.02;
            ++checked;
        }
        EXPECT_GT(inner, 0u); // both of the cubic spline's pieces are checked
        std::size_t expected = 0;
        for (int i = -10; i <= 10; ++i)
            for (int j = -10; j <= 10; ++j)
                for (int kk = -10; kk <= 10; ++kk)
                    expected += dist2(openvdb::Coord(i, j, kk), 0.01, pos.data()) < 0.04 * 0.04;
        EXPECT_EQ(expected, checked);
    }
}

// With the solver's lattice mass for its kernel (Simulation::latticeMass), the grid of a
// lattice is 1 at its sites with that kernel, and the poly6 grid of the same particles is not.
TEST(Rasterize, TheRunsKernelGivesOneAtTheLatticeSites) {
    const float d = 0.02f, h = 0.04f;
    for (const auto k :
         {sph::volume::DensityKernel::CubicSpline, sph::volume::DensityKernel::WendlandC2}) {
        SCOPED_TRACE(sph::volume::densityKernelName(k));
        double kernelSum = 0.0;
        for (int i = -2; i <= 2; ++i)
            for (int j = -2; j <= 2; ++j)
                for (int kk = -2; kk <= 2; ++kk)
                    kernelSum += expectedOf(k, d * d * double(i * i + j * j + kk * kk),
                                            settings(0.01f, h, 1000.0f));
        RasterSettings s = settings(0.005f, h, float(1000.0 / kernelSum));
        s.densityKernel = k;
        const std::vector<float> pos = lattice(12, d, -0.11f);
        const auto grid = sph::volume::rasterizeDensity(viewOf(pos), s);
        EXPECT_NEAR(1.0, grid->tree().getValue(openvdb::Coord(-2, -2, -2)), 1e-5);
        s.densityKernel = sph::volume::DensityKernel::Poly6;
        const auto poly6 = sph::volume::rasterizeDensity(viewOf(pos), s);
        EXPECT_GT(std::abs(poly6->tree().getValue(openvdb::Coord(-2, -2, -2)) - 1.0f), 0.005f);
    }
}
