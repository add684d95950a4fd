/// @file TestWhitewater.cc
/// Spray, foam and bubbles (whitewater/Whitewater.h): the three potentials against their
/// formulas on two or three particles, the emission count, the motion of each kind, the
/// classification by neighbour count, foam's lifetime, 1 and 2 threads, the PLY file.

#include "whitewater/Whitewater.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace whitewater_test {

using namespace sph::whitewater;

struct Particles {
    std::vector<float> x, v;
    std::vector<std::uint32_t> ids;
    void add(float px, float py, float pz, float vx = 0, float vy = 0, float vz = 0) {
        x.insert(x.end(), {px, py, pz});
        v.insert(v.end(), {vx, vy, vz});
        ids.push_back(std::uint32_t(ids.size()));
    }
    Fluid fluid() const { return {ids.size(), x.data(), v.data(), ids.data()}; }
};

Settings settings(float h = 0.04f) {
    Settings s;
    s.supportRadius = h;
    return s;
}

/// A lattice block nx * ny * nz of spacing d from (x0, y0, z0), all with velocity v.
void block(Particles& p, int nx, int ny, int nz, float d, float y0 = 0.0f,
           const float v[3] = nullptr) {
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
            for (int k = 0; k < nz; ++k)
                p.add(i * d, y0 + j * d, k * d, v ? v[0] : 0, v ? v[1] : 0, v ? v[2] : 0);
}

TEST(Whitewater, ClampingMapsThePotentialOntoZeroToOne) {
    const Clamp c{2.0f, 8.0f};
    EXPECT_FLOAT_EQ(0.0f, clampPotential(1.0f, c));
    EXPECT_FLOAT_EQ(0.0f, clampPotential(2.0f, c));
    EXPECT_FLOAT_EQ(0.5f, clampPotential(5.0f, c));
    EXPECT_FLOAT_EQ(1.0f, clampPotential(8.0f, c));
    EXPECT_FLOAT_EQ(1.0f, clampPotential(80.0f, c));
}

TEST(Whitewater, TrappedAirIsLargestForParticlesRushingTogether) {
    const float h = 0.04f, r = 0.01f, speed = 2.0f;
    // Head on: |v_ij| = 2 speed, 1 - v^_ij . x^_ij = 2, W = 1 - r / h.
    Particles head;
    head.add(0, 0, 0, speed, 0, 0);
    head.add(r, 0, 0, -speed, 0, 0);
    const Potentials a = potentials(head.fluid(), settings(h));
    const double want = 2 * speed * 2.0 * (1.0 - r / h);
    EXPECT_NEAR(want, a.trappedAir[0], 1e-5 * want);
    EXPECT_NEAR(want, a.trappedAir[1], 1e-5 * want);
    // Apart: 1 - v^ . x^ = 0. Side by side, sliding past: factor 1.
    Particles apart;
    apart.add(0, 0, 0, -speed, 0, 0);
    apart.add(r, 0, 0, speed, 0, 0);
    EXPECT_NEAR(0.0, potentials(apart.fluid(), settings(h)).trappedAir[0], 1e-6);
    Particles shear;
    shear.add(0, 0, 0, 0, speed, 0);
    shear.add(r, 0, 0, 0, -speed, 0);
    EXPECT_NEAR(2 * speed * (1.0 - r / h), potentials(shear.fluid(), settings(h)).trappedAir[0],
                1e-5);
    // Moving together: nothing; beyond h: nothing.
    Particles together;
    together.add(0, 0, 0, speed, 0, 0);
    together.add(r, 0, 0, speed, 0, 0);
    together.add(3 * h, 0, 0, -speed, 0, 0);
    const Potentials t = potentials(together.fluid(), settings(h));
    EXPECT_EQ(0.0f, t.trappedAir[0]);
    EXPECT_EQ(0.0f, t.trappedAir[2]);
    EXPECT_NEAR(0.5 * speed * speed, t.kineticEnergy[0], 1e-6);
}

TEST(Whitewater, WaveCrestsAreConvexSurfacesMovingOutwards) {
    const float d = 0.01f, h = 0.04f;
    // A flat slab moving up, deeper than h: every surface normal near its top the same, no
    // curvature.
    const float up[3] = {0.0f, 1.0f, 0.0f};
    Particles flat;
    block(flat, 19, 9, 19, d, 0.0f, up);
    const std::size_t top = std::size_t((9 * 9 + 8) * 19 + 9); // (9, 8, 9)
    const Potentials f = potentials(flat.fluid(), settings(h));
    EXPECT_NEAR(0.0, f.waveCrest[top], 1e-4);
    // A ball of radius 6 d moving up: its top is a convex surface moving along its normal.
    Particles ball;
    for (int i = -6; i <= 6; ++i)
        for (int j = -6; j <= 6; ++j)
            for (int k = -6; k <= 6; ++k)
                if (i * i + j * j + k * k <= 36)
                    ball.add(i * d, j * d, k * d, 0, 1, 0);
    std::size_t north = 0, south = 0;
    for (std::size_t i = 0; i < ball.ids.size(); ++i) {
        if (ball.x[3 * i + 1] > ball.x[3 * north + 1])
            north = i;
        if (ball.x[3 * i + 1] < ball.x[3 * south + 1])
            south = i;
    }
    const Potentials b = potentials(ball.fluid(), settings(h));
    EXPECT_GT(b.waveCrest[north], 0.5f);
    // Its bottom moves against its normal: no crest, however curved.
    EXPECT_EQ(0.0f, b.waveCrest[south]);
    // Moving sideways (v . n = 0 at the top): none either.
    Particles sideways = ball;
    for (std::size_t i = 0; i < sideways.ids.size(); ++i) {
        sideways.v[3 * i] = 1.0f;
        sideways.v[3 * i + 1] = 0.0f;
    }
    EXPECT_EQ(0.0f, potentials(sideways.fluid(), settings(h)).waveCrest[north]);
    // A lone interior particle has no normal and no crest.
    Particles bulk;
    block(bulk, 9, 9, 9, d, 0.0f, up);
    const std::size_t mid = std::size_t((4 * 9 + 4) * 9 + 4);
    EXPECT_EQ(0.0f, potentials(bulk.fluid(), settings(h)).waveCrest[mid]);
}

TEST(Whitewater, EmissionFollowsTheRateAndNeedsKineticEnergy) {
    // Two fast particles rushing together: full trapped air and kinetic energy.
    Particles p;
    p.add(0, 0, 0, 3, 0, 0);
    p.add(0.01f, 0, 0, -3, 0, 0);
    Settings s = settings();
    s.trappedAirRate = 300.0f;
    s.waveCrestRate = 0.0f;
    s.trappedAir = {0.0f, 1.0f};
    s.kineticEnergy = {0.0f, 1.0f};
    // 300 / s x 1/60 s = 5 a particle a step, exactly (xi < 1 never adds one to 5.0).
    Simulator sim(s);
    const StepCounts c = sim.advance(p.fluid(), 1.0 / 60.0, 0);
    EXPECT_EQ(10u, c.generated);
    EXPECT_EQ(10u, sim.particles().size());
    EXPECT_EQ(10u, sim.nextId());
    // The emitted particles start in a cylinder of emitRadius around their fluid particle
    // along its velocity, with its velocity.
    for (std::size_t k = 0; k < 5; ++k) {
        const float* x = &sim.particles().positions[3 * k];
        EXPECT_LE(std::hypot(x[1], x[2]), s.emitRadius * 1.0001f);
        EXPECT_GE(x[0], 0.0f);
        EXPECT_LE(x[0], 3.0f / 60.0f + 1e-6f);
        EXPECT_FLOAT_EQ(3.0f, sim.particles().velocities[3 * k]);
    }
    // At rest: no kinetic energy, nothing emitted, whatever the trapped air.
    Particles still;
    still.add(0, 0, 0);
    still.add(0.01f, 0, 0);
    Simulator quiet(s);
    EXPECT_EQ(0u, quiet.advance(still.fluid(), 1.0 / 60.0, 0).generated);
    // A fractional rate emits on average rate x dt: 30 / s over 1000 particle-steps of 1/60 s.
    s.trappedAirRate = 30.0f;
    Simulator half(s);
    std::size_t total = 0;
    for (int step = 0; step < 500; ++step) {
        Simulator fresh(s);
        total += fresh.advance(p.fluid(), 1.0 / 60.0, std::uint64_t(step)).generated;
    }
    EXPECT_NEAR(500.0, double(total), 3.0 * std::sqrt(250.0)); // mean 0.5 a particle-step
}

TEST(Whitewater, EachKindMovesByItsOwnRule) {
    Settings s = settings();
    s.trappedAirRate = 0.0f;
    s.waveCrestRate = 0.0f;
    s.sprayBelow = 6;
    s.bubbleAbove = 20;
    s.buoyancy = 2.0f;
    s.drag = 0.5f;
    // A fluid block moving at (0.5, 0, 0), a probe deep inside it, one at its surface and
    // one far above: bubble, foam, spray.
    const float d = 0.01f, v[3] = {0.5f, 0.0f, 0.0f};
    Particles fluid;
    block(fluid, 12, 12, 12, d, 0.0f, v);
    Simulator sim(s);
    sim.advance(fluid.fluid(), 0.01, 0);
    Diffuse& p = const_cast<Diffuse&>(sim.particles());
    auto put = [&](float x, float y, float z, float vx, float vy, float vz, std::uint64_t id) {
        p.positions.insert(p.positions.end(), {x, y, z});
        p.velocities.insert(p.velocities.end(), {vx, vy, vz});
        p.ids.push_back(id);
        p.kinds.push_back(Kind::Spray);
        p.life.push_back(1.0f);
    };
    put(0.055f, 0.055f, 0.055f, 0, 0, 0, 0);  // inside
    put(0.055f, 0.145f, 0.055f, 0, 0, 0, 1);  // 12 top-layer particles (y = 0.11) within h
    put(0.055f, 0.5f, 0.055f, 1.0f, 0, 0, 2); // far above
    // The first call classified nothing (they were added after it): classify now with a
    // zero-length move by a second frame, then move one step.
    sim.advance(fluid.fluid(), 1e-9, 1);
    ASSERT_EQ(3u, p.size());
    EXPECT_EQ(Kind::Bubble, p.kinds[0]);
    EXPECT_EQ(Kind::Foam, p.kinds[1]);
    EXPECT_EQ(Kind::Spray, p.kinds[2]);
    const double dt = 0.01;
    std::vector<float> x0 = p.positions, v0 = p.velocities;
    const float life0 = p.life[1];
    sim.advance(fluid.fluid(), dt, 2);
    // Spray: ballistic, v += g dt, x += v dt.
    EXPECT_NEAR(v0[7] - 9.81 * dt, p.velocities[7], 1e-6);
    EXPECT_NEAR(x0[7] + (v0[7] - 9.81 * dt) * dt, p.positions[7], 1e-6);
    EXPECT_NEAR(x0[6] + dt, p.positions[6], 1e-6);
    // Foam: carried at the fluid's velocity, and ages.
    EXPECT_NEAR(0.5, p.velocities[3], 1e-5);
    EXPECT_NEAR(x0[3] + 0.5 * dt, p.positions[3], 1e-6);
    EXPECT_NEAR(life0 - dt, p.life[1], 1e-6);
    // Bubble: rises by buoyancy (-k_b g dt) and is dragged half way to the fluid's velocity.
    EXPECT_NEAR(2.0 * 9.81 * dt, p.velocities[1], 1e-5);
    EXPECT_NEAR(0.5 * 0.5, p.velocities[0], 1e-5);
}

TEST(Whitewater, FoamDiesAtTheEndOfItsLifeAndTheLostAreRemoved) {
    Settings s = settings();
    s.trappedAirRate = 0.0f;
    s.waveCrestRate = 0.0f;
    s.boundsLo[1] = -0.05f;
    const float d = 0.01f;
    Particles fluid;
    block(fluid, 12, 12, 12, d);
    Simulator sim(s);
    sim.advance(fluid.fluid(), 0.01, 0);
    Diffuse& p = const_cast<Diffuse&>(sim.particles());
    p.positions.insert(p.positions.end(), {0.055f, 0.145f, 0.055f, 0.055f, -0.04f, 0.5f});
    p.velocities.insert(p.velocities.end(), {0, 0, 0, 0, -2.0f, 0});
    p.ids.insert(p.ids.end(), {0, 1});
    p.kinds.insert(p.kinds.end(), {Kind::Foam, Kind::Spray});
    p.life.insert(p.life.end(), {0.025f, 1.0f});
    StepCounts c = sim.advance(fluid.fluid(), 0.01, 1); // the spray falls below -0.05
    EXPECT_EQ(1u, c.removed);
    ASSERT_EQ(1u, p.size());
    EXPECT_EQ(0u, p.ids[0]);
    sim.advance(fluid.fluid(), 0.01, 2); // life 0.015 -> 0.005
    ASSERT_EQ(1u, p.size());
    c = sim.advance(fluid.fluid(), 0.01, 3); // -> -0.005: gone
    EXPECT_EQ(1u, c.removed);
    EXPECT_EQ(0u, p.size());
}

/// A splash: a block falling onto a still pool, three frames.
std::vector<Diffuse> splash(int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    Settings s = settings(0.04f);
    s.kineticEnergy = {0.1f, 1.0f};
    Particles fluid;
    block(fluid, 14, 4, 14, 0.01f);
    const float down[3] = {0.3f, -2.0f, 0.1f};
    block(fluid, 6, 6, 6, 0.01f, 0.045f, down);
    Simulator sim(s);
    std::vector<Diffuse> out;
    for (int f = 0; f < 3; ++f) {
        sim.advance(fluid.fluid(), 1.0 / 60.0, std::uint64_t(f));
        out.push_back(sim.particles());
        for (std::size_t i = 0; i < fluid.ids.size(); ++i)
            for (int a = 0; a < 3; ++a)
                fluid.x[3 * i + a] += fluid.v[3 * i + a] / 60.0f;
    }
    return out;
}

TEST(Whitewater, OneAndTwoThreadsGiveTheSameParticles) {
    const std::vector<Diffuse> one = splash(1), two = splash(2);
    ASSERT_EQ(one.size(), two.size());
    for (std::size_t f = 0; f < one.size(); ++f) {
        ASSERT_EQ(one[f].size(), two[f].size()) << f;
        EXPECT_GT(one[f].size(), 0u) << f;
        EXPECT_EQ(one[f].ids, two[f].ids);
        EXPECT_EQ(0, std::memcmp(one[f].positions.data(), two[f].positions.data(),
                                 one[f].positions.size() * sizeof(float)));
        EXPECT_EQ(0, std::memcmp(one[f].velocities.data(), two[f].velocities.data(),
                                 one[f].velocities.size() * sizeof(float)));
    }
}

TEST(Whitewater, ThePointCloudIsABinaryPlyWithKindAndId) {
    Diffuse p;
    p.positions = {1, 2, 3, 4, 5, 6};
    p.velocities = {0.5f, 0, 0, 0, -1, 0};
    p.ids = {7, 9};
    p.kinds = {Kind::Foam, Kind::Bubble};
    p.life = {1, 1};
    const auto dir = std::filesystem::temp_directory_path() / "sph_whitewater_test";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "w.ply").string();
    writePointCloud(path, p);
    std::ifstream in(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::size_t body = bytes.find("end_header\n") + 11;
    ASSERT_NE(std::string::npos, bytes.find("element vertex 2\n"));
    ASSERT_EQ(body + 2 * 29, bytes.size());
    float x[6];
    std::memcpy(x, bytes.data() + body + 29, 24);
    EXPECT_EQ(4.0f, x[0]);
    EXPECT_EQ(-1.0f, x[4]);
    EXPECT_EQ(2, bytes[body + 29 + 24]);
    std::uint32_t id;
    std::memcpy(&id, bytes.data() + body + 29 + 25, 4);
    EXPECT_EQ(9u, id);
    // No temporary left; a folder that does not exist is named.
    EXPECT_EQ(1, std::distance(std::filesystem::directory_iterator(dir),
                               std::filesystem::directory_iterator()));
    try {
        writePointCloud((dir / "missing" / "w.ply").string(), p);
        FAIL() << "no error";
    } catch (const WhitewaterError& e) {
        EXPECT_NE(std::string::npos, std::string(e.what()).find("missing/w.ply"));
    }
    std::filesystem::remove_all(dir);
}

TEST(Whitewater, BadSettingsAndInputAreNamed) {
    Settings s = settings();
    s.supportRadius = 0.0f;
    EXPECT_THROW(Simulator{s}, WhitewaterError);
    s = settings();
    s.waveCrest = {3.0f, 2.0f};
    try {
        Simulator sim(s);
        FAIL();
    } catch (const WhitewaterError& e) {
        EXPECT_NE(std::string::npos, std::string(e.what()).find("waveCrest"));
    }
    Particles p;
    p.add(0, 0, 0);
    p.v[1] = std::nanf("");
    Simulator sim(settings());
    try {
        sim.advance(p.fluid(), 0.01, 0);
        FAIL();
    } catch (const WhitewaterError& e) {
        EXPECT_EQ(std::string("fluid particle 0: position or velocity is not finite"), e.what());
    }
    p.v[1] = 0.0f;
    EXPECT_THROW(sim.advance(p.fluid(), 0.0, 0), WhitewaterError);
}

} // namespace whitewater_test
