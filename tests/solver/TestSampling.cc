// Tests of the initial particle placement (solver/Sampling.h): fluid blocks on the lattice
// x = container.min + (i + 1/2) d (exact positions and counts, union of overlapping blocks,
// spheres, obstacles cut out, clipping to the container), boundary layers (exact counts,
// nothing inside the container), the estimates being upper bounds, and the hydrostatic
// compression of supported fluid (fluid.initialPressure). The lattice tests use
// initialPressure = zero, so that positions are exact lattice points.

#include "solver/EquationOfState.h"
#include "solver/Sampling.h"
#include "solver/Simulation.h"

#include <geometry/Solid.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <tuple>
#include <vector>

using namespace sph;

namespace {

Shape boxShape(const Vec3& lo, const Vec3& hi) {
    Shape s;
    s.kind = Shape::Kind::Box;
    s.box = {lo, hi};
    return s;
}

Shape sphereShape(const Vec3& c, float r) {
    Shape s;
    s.kind = Shape::Kind::Sphere;
    s.center = c;
    s.radius = r;
    return s;
}

Scene makeScene(float d, const Box& container) {
    Scene s;
    s.particleSpacing = d;
    s.container = container;
    s.fluid.initialPressure = InitialPressure::Zero;
    return s;
}

void addBlock(Scene& s, const Shape& shape) {
    FluidBlock b;
    b.shape = shape;
    s.fluidBlocks.push_back(b);
}

/// Positions as exact tuples (for set comparisons).
std::set<std::tuple<float, float, float>> asSet(const std::vector<Vec3>& v) {
    std::set<std::tuple<float, float, float>> out;
    for (const Vec3& p : v) out.emplace(p.x(), p.y(), p.z());
    return out;
}

bool strictlyInsideBox(const Vec3& x, const Box& b, float inflate) {
    return (x.array() > (b.min.array() - inflate)).all() &&
           (x.array() < (b.max.array() + inflate)).all();
}

} // namespace

TEST(Sampling, BoxBlockOnLattice) {
    // A block of exactly 4d x 3d x 2d starting on a cell boundary: 24 particles at the cell
    // centres, in z, then y, then x order.
    const float d = 0.05f;
    Scene s = makeScene(d, Box{Vec3(-0.2f, -0.1f, 0.0f), Vec3(0.8f, 0.6f, 0.5f)});
    const Vec3 cmin = s.container.min;
    const Vec3 lo = cmin + d * Vec3(2, 3, 1);
    addBlock(s, boxShape(lo, lo + d * Vec3(4, 3, 2)));
    const std::vector<Vec3> x = sampleFluid(s);
    ASSERT_EQ(x.size(), 24u);
    std::size_t n = 0;
    for (long k = 1; k < 3; ++k)
        for (long j = 3; j < 6; ++j)
            for (long i = 2; i < 6; ++i, ++n) {
                const Vec3 want = cmin + d * Vec3(i + 0.5f, j + 0.5f, k + 0.5f);
                EXPECT_NEAR((x[n] - want).norm(), 0.0f, 1e-6f) << "particle " << n;
            }
    EXPECT_GE(estimateFluidParticles(s), 24.0);
}

TEST(Sampling, OffLatticeBlockKeepsCellCentres) {
    // A block of 4d x 3d x 2d not aligned with the lattice still holds 24 cell centres.
    const float d = 0.04f;
    Scene s = makeScene(d, Box{Vec3(0, 0, 0), Vec3(1, 1, 1)});
    const Vec3 lo(0.111f, 0.207f, 0.333f);
    addBlock(s, boxShape(lo, lo + d * Vec3(4, 3, 2)));
    const std::vector<Vec3> x = sampleFluid(s);
    EXPECT_EQ(x.size(), 24u);
    for (const Vec3& p : x) {
        EXPECT_TRUE((p.array() >= lo.array()).all() && (p.array() < (lo + d * Vec3(4, 3, 2)).array()).all());
        // On the lattice: (p - cmin) / d - 1/2 is an integer.
        for (int a = 0; a < 3; ++a) {
            const float q = p[a] / d - 0.5f;
            EXPECT_NEAR(q, std::round(q), 1e-4f);
        }
    }
}

TEST(Sampling, OverlappingBlocksAreNotDuplicated) {
    const float d = 0.05f;
    Scene s = makeScene(d, Box{Vec3(0, 0, 0), Vec3(1, 1, 1)});
    // [0, 6d)^3 and [2d, 8d)^3: 216 + 216 - 64 (the overlap [2d, 6d)^3) = 368.
    addBlock(s, boxShape(Vec3::Zero(), Vec3::Constant(6 * d)));
    addBlock(s, boxShape(Vec3::Constant(2 * d), Vec3::Constant(8 * d)));
    // The same block twice adds nothing.
    addBlock(s, boxShape(Vec3::Zero(), Vec3::Constant(6 * d)));
    const std::vector<Vec3> x = sampleFluid(s);
    EXPECT_EQ(x.size(), 368u);
    EXPECT_EQ(asSet(x).size(), x.size());
    EXPECT_GE(estimateFluidParticles(s), 368.0);
}

TEST(Sampling, BlocksAreClippedToTheContainer) {
    const float d = 0.05f;
    Scene s = makeScene(d, Box{Vec3(0, 0, 0), Vec3(0.2f, 0.3f, 0.25f)});
    // A block much larger than the container fills it: 4 x 6 x 5 cells.
    addBlock(s, boxShape(Vec3::Constant(-1), Vec3::Constant(2)));
    const std::vector<Vec3> x = sampleFluid(s);
    EXPECT_EQ(x.size(), 120u);
    for (const Vec3& p : x) EXPECT_TRUE(strictlyInsideBox(p, s.container, 0.0f));
    // A block entirely outside gives nothing.
    Scene out = makeScene(d, s.container);
    addBlock(out, boxShape(Vec3(0.5f, 0, 0), Vec3(0.9f, 0.2f, 0.2f)));
    EXPECT_TRUE(sampleFluid(out).empty());
}

TEST(Sampling, SphereBlock) {
    const float d = 0.025f, r = 0.2f; // r = 8 d
    Scene s = makeScene(d, Box{Vec3(0, 0, 0), Vec3(1, 1, 1)});
    const Vec3 c(0.5f, 0.45f, 0.52f);
    addBlock(s, sphereShape(c, r));
    const std::vector<Vec3> x = sampleFluid(s);
    const double want = 4.0 / 3.0 * 3.14159265358979 * std::pow(r / d, 3.0); // 2144.7
    EXPECT_NEAR(double(x.size()), want, 0.03 * want);
    for (const Vec3& p : x) EXPECT_LT((p - c).norm(), r);
    EXPECT_EQ(asSet(x).size(), x.size());
    EXPECT_GE(estimateFluidParticles(s), double(x.size()));
}

TEST(Sampling, ObstaclesAreCutOut) {
    const float d = 0.05f;
    Scene s = makeScene(d, Box{Vec3(0, 0, 0), Vec3(1, 1, 1)});
    addBlock(s, boxShape(Vec3::Zero(), Vec3::Constant(0.5f))); // 10^3 = 1000 particles
    // A box obstacle: inflated by d/2 it covers the centres 0.225 and 0.275 per axis: -8.
    s.obstacles.push_back(boxShape(Vec3::Constant(0.21f), Vec3::Constant(0.29f)));
    EXPECT_EQ(sampleFluid(s).size(), 992u);
    // Plus a sphere obstacle: compare with a brute-force count over the lattice.
    const Shape ball = sphereShape(Vec3(0.1f, 0.4f, 0.3f), 0.12f);
    s.obstacles.push_back(ball);
    const std::vector<Vec3> x = sampleFluid(s);
    std::size_t want = 0;
    for (int k = 0; k < 10; ++k)
        for (int j = 0; j < 10; ++j)
            for (int i = 0; i < 10; ++i) {
                const Vec3 p = d * Vec3(i + 0.5f, j + 0.5f, k + 0.5f);
                const bool inBox = strictlyInsideBox(p, s.obstacles[0].box, 0.5f * d);
                const bool inBall = (p - ball.center).norm() < ball.radius + 0.5f * d;
                if (!inBox && !inBall) ++want;
            }
    EXPECT_LT(want, 992u - 20u); // the sphere really removes particles
    EXPECT_EQ(x.size(), want);
    for (const Vec3& p : x) {
        EXPECT_FALSE(strictlyInsideBox(p, s.obstacles[0].box, 0.0f));
        EXPECT_GE((p - ball.center).norm(), ball.radius);
    }
}

TEST(Sampling, BoundaryLayers) {
    Scene s = makeScene(0.05f, Box{Vec3(0, 0, 0), Vec3(1, 1, 1)});
    s.kernelRadiusFactor = 2.0f;
    EXPECT_EQ(boundaryLayers(s), 2);
    s.kernelRadiusFactor = 1.2f;
    EXPECT_EQ(boundaryLayers(s), 2);
    s.kernelRadiusFactor = 2.5f;
    EXPECT_EQ(boundaryLayers(s), 3);
    s.kernelRadiusFactor = 1.0f;
    EXPECT_EQ(boundaryLayers(s), 1);
    s.kernelRadiusFactor = 3.0f;
    EXPECT_EQ(boundaryLayers(s), 3);
}

TEST(Sampling, ContainerBoundaryCount) {
    // A container of 4 x 3 x 2 cells: (4 + 2L)(3 + 2L)(2 + 2L) - 24 particles for L layers.
    const float d = 0.05f;
    const Box c{Vec3(0.1f, -0.05f, 0.3f), Vec3(0.1f + 4 * d, -0.05f + 3 * d, 0.3f + 2 * d)};
    for (float factor : {1.0f, 2.0f, 2.5f}) {
        Scene s = makeScene(d, c);
        s.kernelRadiusFactor = factor;
        const long layers = boundaryLayers(s);
        const std::vector<Vec3> x = sampleBoundary(s);
        const long want = (4 + 2 * layers) * (3 + 2 * layers) * (2 + 2 * layers) - 24;
        EXPECT_EQ(long(x.size()), want) << "factor " << factor;
        EXPECT_EQ(estimateBoundaryParticles(s), double(want)) << "factor " << factor;
        EXPECT_EQ(asSet(x).size(), x.size()) << "duplicates";
        const float reach = layers * d;
        for (const Vec3& p : x) {
            // Outside the container, within `layers` spacings of it.
            EXPECT_FALSE((p.array() >= c.min.array()).all() && (p.array() <= c.max.array()).all())
                << p.transpose();
            EXPECT_TRUE(strictlyInsideBox(p, c, reach)) << p.transpose();
        }
    }
}

TEST(Sampling, ObstacleBoundaryShell) {
    // A box obstacle of 8 cells per axis, 2 layers: lattice points inside it but not deeper
    // than 2 d: 8^3 - 4^3 = 448 on top of the container's walls.
    const float d = 0.05f;
    Scene s = makeScene(d, Box{Vec3(0, 0, 0), Vec3(1, 1, 1)});
    const std::size_t walls = sampleBoundary(s).size();
    EXPECT_EQ(double(walls), estimateBoundaryParticles(s));
    s.obstacles.push_back(boxShape(Vec3::Constant(0.3f), Vec3::Constant(0.7f)));
    const std::vector<Vec3> x = sampleBoundary(s);
    EXPECT_EQ(x.size(), walls + 448u);
    for (std::size_t i = walls; i < x.size(); ++i) {
        EXPECT_TRUE(strictlyInsideBox(x[i], s.obstacles[0].box, 0.0f));
        EXPECT_FALSE(strictlyInsideBox(x[i], s.obstacles[0].box, -2 * d));
    }
    EXPECT_GE(estimateBoundaryParticles(s), double(x.size()));
    // A sphere obstacle: a shell of thickness 2 d inside its surface.
    const Shape ball = sphereShape(Vec3(0.5f, 0.5f, 0.5f), 0.2f);
    s.obstacles = {ball};
    const std::vector<Vec3> y = sampleBoundary(s);
    ASSERT_GT(y.size(), walls);
    for (std::size_t i = walls; i < y.size(); ++i) {
        const float r = (y[i] - ball.center).norm();
        EXPECT_LT(r, ball.radius);
        EXPECT_GE(r, ball.radius - 2 * d - 1e-6f);
    }
    EXPECT_GE(estimateBoundaryParticles(s), double(y.size()));
}

TEST(Sampling, BoundaryNormalsAreTheWallsTheParticlesStandFor) {
    // A container face's particles: its inward normal; beyond two or three faces (edges and
    // corners): none. An obstacle's particles: none (the whole gradient), a sphere in the
    // middle as much as a box standing on the floor.
    const float d = 0.05f;
    Scene s = makeScene(d, Box{Vec3(0, 0, 0), Vec3(1, 1, 1)});
    s.obstacles = {sphereShape(Vec3(0.5f, 0.5f, 0.5f), 0.2f),
                   boxShape(Vec3(0.1f, 0.0f, 0.1f), Vec3(0.3f, 0.2f, 0.3f))};
    std::vector<int> owner;
    const std::vector<Vec3> x = sampleBoundary(s, &owner);
    const std::vector<Vec3> n = boundaryNormals(s, x, owner);
    ASSERT_EQ(n.size(), x.size());
    std::size_t faces = 0, edges = 0, ball = 0, box = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        if (owner[k] >= 0) {
            EXPECT_EQ(n[k], Vec3::Zero()) << k;
            ++(owner[k] == 0 ? ball : box);
            continue;
        }
        int beyond = 0;
        for (int a = 0; a < 3; ++a)
            beyond += (x[k][a] < 0.0f || x[k][a] > 1.0f) ? 1 : 0;
        if (beyond == 1) {
            ++faces;
            EXPECT_FLOAT_EQ(n[k].norm(), 1.0f) << k;
            // Inward: from the particle towards the container's inside.
            const Vec3 in = x[k] + d * n[k];
            EXPECT_LT((in - Vec3::Constant(0.5f)).cwiseAbs().maxCoeff(),
                      (x[k] - Vec3::Constant(0.5f)).cwiseAbs().maxCoeff())
                << k;
        } else {
            ++edges;
            EXPECT_EQ(n[k], Vec3::Zero()) << k;
        }
    }
    // 20 x 20 cells a face, 2 layers (support 2 d), six faces.
    EXPECT_EQ(faces, 6u * 400u * 2u);
    EXPECT_GT(edges, 0u);
    EXPECT_GT(ball, 0u);
    EXPECT_GT(box, 0u);
    EXPECT_THROW(boundaryNormals(s, x, std::vector<int>(3, -1)), std::invalid_argument);
}

TEST(Sampling, EstimatesAreUpperBounds) {
    // Random small scenes (fixed seed): blocks and obstacles of random shape, size and
    // position, also on lattice-aligned coordinates and partly outside the container.
    std::mt19937 rng(2024u);
    auto uni = [&](float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); };
    for (int trial = 0; trial < 150; ++trial) {
        const float d = trial % 3 == 0 ? 0.05f : uni(0.02f, 0.06f);
        const Vec3 cmin(uni(-0.3f, 0.3f), uni(-0.3f, 0.3f), uni(-0.3f, 0.3f));
        const Vec3 size(uni(0.1f, 0.5f), uni(0.1f, 0.5f), uni(0.1f, 0.5f));
        Scene s = makeScene(d, Box{cmin, cmin + size});
        s.kernelRadiusFactor = uni(1.0f, 3.0f);
        auto randomShape = [&]() {
            Vec3 lo = cmin + Vec3(uni(-0.1f, 0.4f), uni(-0.1f, 0.4f), uni(-0.1f, 0.4f));
            Vec3 ext(uni(0.0f, 0.3f), uni(0.0f, 0.3f), uni(0.0f, 0.3f));
            if (trial % 2 == 0) { // on lattice cell centres or faces
                for (int a = 0; a < 3; ++a) {
                    lo[a] = cmin[a] + d * (std::round((lo[a] - cmin[a]) / d) + 0.5f * (trial % 4 == 0));
                    ext[a] = d * std::round(ext[a] / d);
                }
            }
            if (rng() % 2) return boxShape(lo, lo + ext);
            return sphereShape(lo, 0.5f * ext.maxCoeff());
        };
        const int blocks = 1 + int(rng() % 3), obstacles = int(rng() % 3);
        for (int b = 0; b < blocks; ++b) addBlock(s, randomShape());
        for (int o = 0; o < obstacles; ++o) s.obstacles.push_back(randomShape());
        const std::size_t fluid = sampleFluid(s).size(), boundary = sampleBoundary(s).size();
        EXPECT_GE(estimateFluidParticles(s), double(fluid)) << "trial " << trial;
        EXPECT_GE(estimateBoundaryParticles(s), double(boundary)) << "trial " << trial;
    }
}

TEST(Sampling, BoundaryCompletesTheLattice) {
    // The wall layers continue the fluid's lattice with psi = m, so a fluid particle next to
    // a wall, an edge or a corner has the same density as one deep inside: rho0 (to float
    // rounding), as long as its support does not reach the free surface. For several h / d.
    const float d = 0.05f;
    for (float factor : {1.5f, 2.0f, 2.5f, 3.0f}) {
        Scene s = makeScene(d, Box{Vec3(0, 0, 0), Vec3(0.5f, 0.5f, 0.5f)});
        s.kernelRadiusFactor = factor;
        addBlock(s, boxShape(Vec3::Zero(), Vec3(0.5f, 0.3f, 0.5f))); // 10 x 6 x 10
        const Simulation sim(s);
        const FluidParticles& f = sim.fluid();
        ASSERT_EQ(f.size(), 600u);
        const float rho0 = s.fluid.restDensity, h = sim.supportRadius();
        const float stiffness = TaitEquation(s.fluid).stiffness();
        // The nearest missing lattice point of a particle is straight above the top layer
        // (0.275), at y = 0.325: the support is complete when 0.325 - y >= h.
        const int layers = int(std::floor((0.325f - 0.025f - h) / d + 1e-3f)) + 1;
        std::size_t checked = 0;
        for (std::size_t i = 0; i < f.size(); ++i) {
            if (0.325f - f.x[i].y() < h - 1e-4f) {
                EXPECT_LT(f.rho[i], rho0 * (1.0f - 1e-4f)) << factor << ": " << f.x[i].transpose();
                continue;
            }
            ++checked;
            EXPECT_NEAR(f.rho[i], rho0, 1e-4f * rho0) << factor << ": " << f.x[i].transpose();
            // p = B ((rho / rho0)^7 - 1) ~ 7 B (rho - rho0) / rho0.
            EXPECT_LE(std::abs(f.p[i]), 7e-4f * stiffness) << f.x[i].transpose();
        }
        // Whole layers of 100, walls, edges and corners included.
        EXPECT_EQ(checked, 100u * std::size_t(layers)) << "h / d = " << factor;
        // Boundary particles carry psi = m.
        ASSERT_FALSE(sim.boundary().psi.empty());
        for (float psi : sim.boundary().psi) EXPECT_EQ(psi, sim.particleMass());
        // m = rho0 / sum_j W(x_j) over the lattice: close to rho0 d^3, since the lattice sum
        // approximates the kernel's integral (1) divided by the cell volume (a coarse sum for
        // h = 1.5 d: 5.3% off there; within 2% from h = 2 d).
        EXPECT_EQ(sim.particleMass(), Simulation::latticeMass(rho0, d, Kernels(h)));
        EXPECT_NEAR(sim.particleMass(), rho0 * d * d * d,
                    (factor < 2.0f ? 0.1f : 0.02f) * rho0 * d * d * d) << factor;
    }
}

TEST(Sampling, AdjacentBlocksTileExactly) {
    // Splitting a block in two at any plane (on cell faces, on cell centres or in between)
    // gives the same particles as the whole block: no gap, no duplicate.
    const float d = 0.02f;
    std::mt19937 rng(7u);
    for (int trial = 0; trial < 60; ++trial) {
        const Vec3 cmin(-0.1f * float(trial % 3), 0.03f * float(trial % 5), 0.0f);
        Scene whole = makeScene(d, Box{cmin, cmin + Vec3(0.6f, 0.4f, 0.4f)});
        const Vec3 lo = cmin + Vec3(0.04f, 0.02f, 0.06f), hi = cmin + Vec3(0.5f, 0.3f, 0.2f);
        addBlock(whole, boxShape(lo, hi));
        const int axis = trial % 3;
        float cut = lo[axis] + std::uniform_real_distribution<float>(0.1f, 0.9f)(rng) * (hi[axis] - lo[axis]);
        const float cell = std::floor((cut - cmin[axis]) / d);
        if (trial % 4 == 1) cut = cmin[axis] + cell * d;          // on a cell face
        if (trial % 4 == 2) cut = cmin[axis] + (cell + 0.5f) * d; // on a cell centre
        Scene split = makeScene(d, whole.container);
        Vec3 mid1 = hi, mid2 = lo;
        mid1[axis] = cut;
        mid2[axis] = cut;
        addBlock(split, boxShape(lo, mid1));
        addBlock(split, boxShape(mid2, hi));
        const std::vector<Vec3> a = sampleFluid(whole), b = sampleFluid(split);
        EXPECT_EQ(a.size(), b.size()) << "trial " << trial << ", axis " << axis << ", cut " << cut;
        EXPECT_EQ(asSet(a), asSet(b)) << "trial " << trial;
    }
}

TEST(Sampling, ContainerFilledUpToEveryWall) {
    // A block larger than a container of exactly n cells in x (2 x 2 in y, z) fills all
    // 4 n cells: the last lattice layer, at container.max - d/2, is inside the container.
    // Regression: rounding in the inclusive range end container.max - d/2 dropped it
    // (e.g. d = 0.05, n = 7, container [0, 0.35]: 24 particles instead of 28).
    int bad = 0;
    for (float d : {0.05f, 0.02f, 0.04f, 0.025f, 0.01f, 0.03f, 0.015f})
        for (int n = 2; n <= 40; ++n)
            for (float cmin : {0.0f, -0.5f, 0.1f}) {
                Scene s = makeScene(d, Box{Vec3(cmin, 0, 0), Vec3(cmin + n * d, 2 * d, 2 * d)});
                addBlock(s, boxShape(Vec3::Constant(-10), Vec3::Constant(10)));
                const std::size_t got = sampleFluid(s).size();
                if (got != 4u * n && bad++ < 5)
                    ADD_FAILURE() << "d " << d << ", n " << n << ", container.min.x " << cmin
                                  << ": " << got << " particles, want " << 4 * n;
            }
    EXPECT_EQ(bad, 0);
}

TEST(Sampling, ObstacleOnCellFacesRemovesOnlyItsCells) {
    // An obstacle whose faces lie on lattice cell faces removes exactly the cells inside it:
    // the fluid cells d/2 from its faces stay (as they do at the container walls), so fluid
    // and the obstacle's boundary particles form one gapless lattice. Container of n + 4
    // cells in x, obstacle over cells 2 .. n+1: 2 x 2 x 2 + 2 x 2 x 2 = 16 fluid particles.
    // Regression: rounding of "closer than d/2" removed a whole extra layer on some faces
    // (e.g. d = 0.04, obstacle [0.2, 0.4]^3: 216 cells removed instead of 125).
    int bad = 0;
    for (float d : {0.05f, 0.02f, 0.04f, 0.025f, 0.01f, 0.03f, 0.015f})
        for (int n = 2; n <= 40; ++n)
            for (float cmin : {0.0f, -0.5f, 0.1f}) {
                Scene s = makeScene(d, Box{Vec3(cmin, 0, 0), Vec3(cmin + (n + 4) * d, 2 * d, 2 * d)});
                addBlock(s, boxShape(Vec3::Constant(-10), Vec3::Constant(10)));
                s.obstacles.push_back(boxShape(Vec3(cmin + 2 * d, -1, -1), Vec3(cmin + (n + 2) * d, 1, 1)));
                const std::size_t got = sampleFluid(s).size();
                if (got != 16u && bad++ < 5)
                    ADD_FAILURE() << "d " << d << ", n " << n << ", container.min.x " << cmin
                                  << ": " << got << " fluid particles, want 16";
            }
    EXPECT_EQ(bad, 0);
    // The 3D case from the message above.
    Scene s = makeScene(0.04f, Box{Vec3::Zero(), Vec3::Ones()});
    addBlock(s, boxShape(Vec3::Zero(), Vec3::Constant(0.6f)));
    const std::size_t all = sampleFluid(s).size();
    s.obstacles.push_back(boxShape(Vec3::Constant(0.2f), Vec3::Constant(0.4f)));
    EXPECT_EQ(all - sampleFluid(s).size(), 125u);
}

TEST(Sampling, CompressedDepthHoldsTheMassAbove) {
    // z(s) is the depth whose Tait-compressed fluid holds the mass rho0 s per unit area:
    // integral_0^z rho(z') / rho0 dz' = s with rho = rho0 (1 + k z)^(1/gamma), k = gamma g / c^2.
    FluidSettings f;
    f.speedOfSound = 20.0f;
    for (double s : {0.0, 0.01, 0.4, 3.0}) {
        const double z = compressedDepth(s, 9.81, f);
        const double k = f.taitGamma * 9.81 / (20.0 * 20.0);
        double mass = 0.0; // midpoint rule
        const int n = 10000;
        for (int i = 0; i < n; ++i)
            mass += std::pow(1.0 + k * (i + 0.5) * z / n, 1.0 / f.taitGamma) * z / n;
        EXPECT_NEAR(mass, s, 1e-9 + 1e-9 * s) << s;
        EXPECT_LE(z, s);
    }
    // 0.4 m of water at c = 20 m/s is g H / c^2 = 0.98% denser at the bottom, 0.49% on
    // average: to first order 1.96 mm shorter (exactly 1.907 mm).
    EXPECT_NEAR(compressedDepth(0.4, 9.81, f), 0.4 - 1.96e-3, 0.06e-3);
    EXPECT_EQ(compressedDepth(0.4, 0.0, f), 0.4);
}

TEST(Sampling, HydrostaticColumnIsCompressedTowardsTheFloor) {
    // A column on the floor: x and z stay on the lattice; along y the floor-side face stays
    // and the particle of rest depth s (from the top face) sits at face + z(H) - z(s).
    const float d = 0.02f;
    Scene s = makeScene(d, Box{Vec3::Zero(), Vec3(0.2f, 0.6f, 0.2f)});
    s.fluid.initialPressure = InitialPressure::Hydrostatic;
    s.fluid.speedOfSound = 20.0f;
    addBlock(s, boxShape(Vec3::Zero(), Vec3(0.1f, 0.4f, 0.1f)));
    Scene flat = s;
    flat.fluid.initialPressure = InitialPressure::Zero;
    const std::vector<Vec3> x = sampleFluid(s), x0 = sampleFluid(flat);
    ASSERT_EQ(x.size(), 5u * 20u * 5u);
    ASSERT_EQ(x.size(), x0.size());
    const double H = 0.4;
    for (std::size_t i = 0; i < x.size(); ++i) {
        EXPECT_EQ(x[i].x(), x0[i].x());
        EXPECT_EQ(x[i].z(), x0[i].z());
        const double restDepth = H - x0[i].y();
        const double want = compressedDepth(H, 9.81, s.fluid) - compressedDepth(restDepth, 9.81, s.fluid);
        EXPECT_NEAR(x[i].y(), want, 1e-6) << i;
        EXPECT_LT(x[i].y(), x0[i].y());
    }
    // Gravity along +x: the same compression, towards the container's max x face.
    Scene side = makeScene(d, Box{Vec3::Zero(), Vec3(0.4f, 0.2f, 0.2f)});
    side.fluid.initialPressure = InitialPressure::Hydrostatic;
    side.fluid.speedOfSound = 20.0f;
    side.gravity = Vec3(9.81f, 0, 0);
    addBlock(side, boxShape(Vec3(0.2f, 0, 0), Vec3(0.4f, 0.1f, 0.1f)));
    Scene sideFlat = side;
    sideFlat.fluid.initialPressure = InitialPressure::Zero;
    const std::vector<Vec3> xs = sampleFluid(side), xs0 = sampleFluid(sideFlat);
    ASSERT_EQ(xs.size(), xs0.size());
    for (std::size_t i = 0; i < xs.size(); ++i) {
        const double restDepth = xs0[i].x() - 0.2;
        const double want = 0.4 - (compressedDepth(0.2, 9.81, side.fluid) -
                                   compressedDepth(restDepth, 9.81, side.fluid));
        EXPECT_NEAR(xs[i].x(), want, 1e-6) << i;
        EXPECT_EQ(xs[i].y(), xs0[i].y());
    }
}

TEST(Sampling, OnlySupportedFluidIsCompressed) {
    const float d = 0.02f;
    Scene s = makeScene(d, Box{Vec3::Zero(), Vec3(0.4f, 0.6f, 0.2f)});
    s.fluid.initialPressure = InitialPressure::Hydrostatic;
    // A block hanging in the air, one resting on a box obstacle, one on the floor beside it.
    addBlock(s, boxShape(Vec3(0.0f, 0.3f, 0.0f), Vec3(0.1f, 0.5f, 0.1f)));
    s.obstacles.push_back(boxShape(Vec3(0.2f, 0.0f, 0.0f), Vec3(0.4f, 0.2f, 0.2f)));
    addBlock(s, boxShape(Vec3(0.2f, 0.2f, 0.0f), Vec3(0.4f, 0.4f, 0.2f)));
    addBlock(s, boxShape(Vec3(0.1f, 0.0f, 0.0f), Vec3(0.2f, 0.2f, 0.2f)));
    Scene flat = s;
    flat.fluid.initialPressure = InitialPressure::Zero;
    const std::vector<Vec3> x = sampleFluid(s), x0 = sampleFluid(flat);
    ASSERT_EQ(x.size(), x0.size());
    int hanging = 0, onObstacle = 0, onFloor = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (x0[i].x() < 0.1f) { // hanging: unchanged
            EXPECT_EQ(x[i], x0[i]);
            ++hanging;
        } else if (x0[i].x() > 0.2f) { // on the obstacle: compressed towards its top at 0.2
            EXPECT_LT(x[i].y(), x0[i].y());
            EXPECT_GT(x[i].y(), 0.2f);
            ++onObstacle;
        } else {
            EXPECT_LT(x[i].y(), x0[i].y());
            ++onFloor;
        }
    }
    EXPECT_EQ(hanging, 5 * 10 * 5);
    EXPECT_EQ(onObstacle, 10 * 10 * 10);
    EXPECT_EQ(onFloor, 5 * 10 * 10);
    // Gravity off an axis, or none: nothing moves.
    for (const Vec3& g : std::vector<Vec3>{Vec3(1.0f, -9.81f, 0.0f), Vec3::Zero()}) {
        s.gravity = g;
        EXPECT_EQ(asSet(sampleFluid(s)), asSet(x0));
    }
}

TEST(SurfaceSampling, LayersFollowTheSurfaceAndKeepTheirDistance) {
    const float d = 0.02f;
    const geometry::BoxSolid cube(Box{Vec3(0, 0, 0), Vec3(0.2f, 0.2f, 0.2f)});
    for (int layers : {1, 2}) {
        const std::vector<Vec3> p = sampleSurface(cube, d, layers);
        ASSERT_GT(p.size(), 6u * 81u * layers); // at least a d lattice on every face
        std::size_t inFirst = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            // Inside, at most the layers' depth, at least d / 4 (near an edge a point moved
            // along one face's normal is closer to the other face).
            const float sd = cube.signedDistance(p[i]);
            EXPECT_LE(sd, -0.25f * d + 1e-6f) << p[i].transpose();
            EXPECT_GE(sd, -(layers + 0.5f) * d) << p[i].transpose();
            inFirst += std::abs(sd + 0.5f * d) < 1e-5f;
            for (std::size_t j = 0; j < i; ++j)
                ASSERT_GE((p[i] - p[j]).norm(), 0.5f * d - 1e-6f) << i << " " << j;
        }
        EXPECT_GT(inFirst, 6u * 81u);
        // Deterministic: the same points in the same order.
        EXPECT_EQ(sampleSurface(cube, d, layers), p);
    }
    // A plate one spacing thick: both faces' first layers meet in its middle, one sheet, and
    // no deeper layer fits.
    const geometry::BoxSolid plate(Box{Vec3(0, 0, 0), Vec3(0.2f, d, 0.2f)});
    std::size_t middle = 0;
    const std::vector<Vec3> sheet = sampleSurface(plate, d, 2);
    for (const Vec3& x : sheet) {
        EXPECT_LE(plate.signedDistance(x), 1e-6f);
        middle += std::abs(x.y() - 0.5f * d) < 1e-5f;
    }
    EXPECT_GT(middle, 0.8 * sheet.size());
}

TEST(SurfaceSampling, FluidBesideASurfaceWallHasTheRestDensity) {
    // A block of fluid resting (no compression) against a surface-sampled box obstacle: the
    // particles that touch the obstacle's faces have the rest density as beside a lattice
    // wall, within 3% (the sheet's own sampling is not the lattice's; gamma is fixed by the
    // flat lattice wall, not fitted here), for h = 1.5 d to 3 d.
    const float d = 0.02f;
    for (float factor : {1.5f, 2.0f, 3.0f}) {
        Scene s = makeScene(d, Box{Vec3(0, 0, 0), Vec3(0.6f, 0.4f, 0.6f)});
        s.kernelRadiusFactor = factor;
        s.gravity = Vec3::Zero();
        addBlock(s, boxShape(Vec3::Zero(), Vec3(0.6f, 0.4f, 0.6f)));
        Shape cube = boxShape(Vec3(0.2f, 0.1f, 0.2f), Vec3(0.4f, 0.3f, 0.4f));
        cube.sampling = Shape::Sampling::Surface;
        s.obstacles.push_back(cube);
        const Simulation sim(s);
        const FluidParticles& f = sim.fluid();
        const geometry::BoxSolid solid(cube.box);
        const float h = sim.supportRadius();
        std::size_t checked = 0;
        float lo = 2.0f, hi = 0.0f;
        for (std::size_t i = 0; i < f.size(); ++i) {
            // The first layer outside a face (d / 2 from it), far enough from the face's edges
            // that the support sees that face alone.
            const Vec3 c = (f.x[i] - Vec3(0.3f, 0.2f, 0.3f)).cwiseAbs();
            int outward = -1, central = 0;
            for (int a = 0; a < 3; ++a) {
                if (std::abs(c[a] - (0.1f + 0.5f * d)) < 1e-4f)
                    outward = a;
                central += c[a] < 0.1f - h;
            }
            if (outward < 0 || central != 2)
                continue;
            ++checked;
            lo = std::min(lo, f.rho[i] / s.fluid.restDensity);
            hi = std::max(hi, f.rho[i] / s.fluid.restDensity);
            EXPECT_NEAR(f.rho[i] / s.fluid.restDensity, 1.0f, 0.03f)
                << "h / d " << factor << " at " << f.x[i].transpose();
        }
        EXPECT_GT(checked, 6u) << factor;
        std::printf("h / d %.1f: rho / rho0 beside the face %.4f to %.4f (%zu particles)\n",
                    factor, lo, hi, checked);
    }
}
