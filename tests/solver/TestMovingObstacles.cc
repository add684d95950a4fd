// Moving obstacles in the solver: the scene's `motion` keys read and written back, boundary
// particles that are exactly where the pose puts them with the obstacle's velocity, a run that
// is the same for one and two threads and after a restore, fluid moving with an obstacle at the
// same velocity left alone by the wall terms (they see the relative velocity), a still motion
// path that agrees with the static one, and a rotating paddle that stirs without letting fluid
// into it.
#include "solver/Sampling.h"
#include "solver/SceneReader.h"
#include "solver/Shapes.h"
#include "solver/Simulation.h"

#include <geometry/PosedSolid.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>

using namespace sph;

namespace {

constexpr double kPi = 3.14159265358979323846;

const char* kMotionScene = R"({
  "particles": {"spacing": 0.05},
  "container": {"min": [0, 0, 0], "max": [1, 1, 1]},
  "fluidBlocks": [{"shape": "box", "min": [0, 0, 0], "max": [1, 0.2, 1]}],
  "obstacles": [
    {"shape": "box", "min": [0.4, 0.5, 0.4], "max": [0.6, 0.7, 0.6],
     "motion": {"type": "keyframes", "times": [0, 0.5, 1],
                "translations": [[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0]],
                "rotations": [[0, 1, 0, 0], [0, 1, 0, 45], [0, 0, 2, 90]],
                "interpolation": "smooth"}},
    {"shape": "cylinder", "center": [0.2, 0.5, 0.2], "radius": 0.05, "height": 0.2,
     "motion": {"type": "rotation", "axis": [0, 2, 0], "degreesPerSecond": 90}},
    {"shape": "sphere", "center": [0.8, 0.6, 0.8], "radius": 0.05,
     "motion": {"type": "oscillation", "direction": [0, 0, 3], "amplitude": 0.05,
                "frequency": 2, "phase": 90}},
    {"shape": "sphere", "center": [0.8, 0.6, 0.2], "radius": 0.05, "motion": {"type": "still"}}
  ],
  "time": {"fps": 10, "frames": 20}
})";

TEST(MotionKeys, ReadWithDefaultsAndWrittenBackTheSame) {
    const Scene s = readSceneText(kMotionScene, "motion.json");
    ASSERT_EQ(s.obstacles.size(), 4u);
    const Motion& k = s.obstacles[0].motion;
    EXPECT_EQ(k.kind, Motion::Kind::Keyframes);
    EXPECT_EQ(k.interpolation, Motion::Interpolation::Smooth);
    ASSERT_EQ(k.times.size(), 3u);
    EXPECT_EQ(k.translations[2], Vec3(0.1f, 0.1f, 0));
    EXPECT_EQ(k.rotations[2], Eigen::Vector4f(0, 0, 2, 90));
    // The pivot defaults to the centre of the obstacle's bounds.
    EXPECT_NEAR((k.pivot - Vec3(0.5f, 0.6f, 0.5f)).norm(), 0.0f, 1e-6f);
    const Motion& r = s.obstacles[1].motion;
    EXPECT_EQ(r.kind, Motion::Kind::Rotation);
    EXPECT_EQ(r.axis, Vec3(0, 1, 0)); // normalised
    EXPECT_NEAR((r.pivot - Vec3(0.2f, 0.5f, 0.2f)).norm(), 0.0f, 1e-6f);
    const Motion& o = s.obstacles[2].motion;
    EXPECT_EQ(o.kind, Motion::Kind::Oscillation);
    EXPECT_EQ(o.direction, Vec3(0, 0, 1));
    EXPECT_EQ(o.phaseDegrees, 90.0f);
    EXPECT_FALSE(s.obstacles[3].motion.moves());

    const std::string text = sceneToJsonText(s);
    EXPECT_NE(text.find("\"degreesPerSecond\": 90"), std::string::npos) << text;
    const Scene back = readSceneText(text, "motion.json");
    EXPECT_EQ(sceneToJsonText(back), text);
    // A still obstacle writes no motion at all.
    EXPECT_EQ(text.find("\"still\""), std::string::npos) << text;
}

TEST(MotionKeys, PosesFollowTheKeys) {
    const Scene s = readSceneText(kMotionScene, "motion.json");
    const geometry::RigidMotion k = motionOf(s.obstacles[0].motion);
    // At a key the pose is the key's: translation (0.1, 0, 0) and 45 degrees about y.
    const geometry::Pose p = k.pose(0.5);
    const Vec3 pivot = s.obstacles[0].motion.pivot;
    const Vec3 x = pivot + Vec3(0.1f, 0, 0);
    const Vec3 want = pivot + Vec3(0.1f * std::cos(float(kPi / 4)) + 0.1f, 0,
                                   -0.1f * std::sin(float(kPi / 4)));
    EXPECT_NEAR((p.apply(x) - want).norm(), 0.0f, 1e-6f);
    // The oscillation starts at +A (phase 90 degrees), at rest.
    const geometry::RigidMotion o = motionOf(s.obstacles[2].motion);
    EXPECT_NEAR((o.pose(0).offset - Vec3(0, 0, 0.05f)).norm(), 0.0f, 1e-7f);
    EXPECT_NEAR(o.velocityAt(Vec3(0.8f, 0.6f, 0.85f), 0).norm(), 0.0f, 1e-6f);
}

/// A small tank with a box paddle at (0.15, 0.15, 0.15) turning about the vertical axis
/// through its centre, half in the water.
Scene paddleTank(float degreesPerSecond) {
    Scene s;
    s.particleSpacing = 0.02f;
    s.container = Box{Vec3(0, 0, 0), Vec3(0.3f, 0.3f, 0.3f)};
    FluidBlock b;
    b.shape.box = Box{Vec3(0, 0, 0), Vec3(0.3f, 0.16f, 0.3f)};
    s.fluidBlocks.push_back(b);
    Shape paddle;
    // Faces between lattice planes, so that every lattice point is clearly in or out.
    paddle.box = Box{Vec3(0.065f, 0.055f, 0.125f), Vec3(0.235f, 0.245f, 0.175f)};
    paddle.motion.kind = Motion::Kind::Rotation;
    paddle.motion.pivot = Vec3(0.15f, 0.15f, 0.15f);
    paddle.motion.axis = Vec3(0, 1, 0);
    paddle.motion.degreesPerSecond = degreesPerSecond;
    s.obstacles.push_back(paddle);
    s.fluid.boundaryViscosity = 0.01f;
    s.fluid.viscosity = 0.01f;
    s.time.fps = 50;
    return s;
}

struct Snapshot {
    std::vector<Vec3> x, v; ///< by particle id
    double time = 0;
};

Snapshot snapshot(const Simulation& sim) {
    Snapshot out;
    const FluidParticles& f = sim.fluid();
    out.x.resize(f.size());
    out.v.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
        out.x[f.id[i]] = f.x[i];
        out.v[f.id[i]] = f.v[i];
    }
    out.time = sim.time();
    return out;
}

void expectBitIdentical(const Snapshot& a, const Snapshot& b) {
    ASSERT_EQ(a.x.size(), b.x.size());
    EXPECT_EQ(a.time, b.time);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.x.size(); ++i)
        if (std::memcmp(a.x[i].data(), b.x[i].data(), sizeof(float) * 3) != 0 ||
            std::memcmp(a.v[i].data(), b.v[i].data(), sizeof(float) * 3) != 0)
            if (differ++ < 5)
                ADD_FAILURE() << "particle id " << i << ": " << a.x[i].transpose() << " vs "
                              << b.x[i].transpose();
    EXPECT_EQ(differ, 0u);
}

bool lessXyz(const Vec3& a, const Vec3& b) {
    return std::make_tuple(a[0], a[1], a[2]) < std::make_tuple(b[0], b[1], b[2]);
}

TEST(MovingObstacle, BoundaryParticlesAreWhereThePosePutsThem) {
    Scene s = paddleTank(0.0f);
    s.obstacles[0].motion = Motion();
    s.obstacles[0].motion.kind = Motion::Kind::Oscillation;
    s.obstacles[0].motion.direction = Vec3(1, 0, 0);
    s.obstacles[0].motion.amplitude = 0.03f;
    s.obstacles[0].motion.frequency = 2.0f;
    Simulation sim(s);
    ASSERT_TRUE(sim.obstaclesMove());
    for (int f = 0; f < 3; ++f)
        sim.advanceFrame();
    const double t = sim.time();
    EXPECT_DOUBLE_EQ(t, 0.06);
    std::vector<int> owner;
    const std::vector<Vec3> body = sampleBoundary(s, &owner);
    const geometry::RigidMotion motion = motionOf(s.obstacles[0].motion);
    const geometry::Pose pose = motion.pose(t);
    std::vector<Vec3> want;
    for (std::size_t k = 0; k < body.size(); ++k)
        want.push_back(owner[k] < 0 ? body[k] : pose.apply(body[k]));
    std::vector<Vec3> got = sim.boundary().x;
    ASSERT_EQ(got.size(), want.size());
    std::sort(want.begin(), want.end(), lessXyz);
    std::sort(got.begin(), got.end(), lessXyz);
    EXPECT_TRUE(want == got);
    // Velocities: A 2 pi f cos(2 pi f t) along x on the paddle, zero on the walls; the
    // paddle's particles found by their exact positions.
    const float speed = float(0.03 * 2 * kPi * 2 * std::cos(2 * kPi * 2 * t));
    const float accel = float(-0.03 * std::pow(2 * kPi * 2, 2) * std::sin(2 * kPi * 2 * t));
    std::vector<Vec3> paddle;
    for (std::size_t k = 0; k < body.size(); ++k)
        if (owner[k] == 0)
            paddle.push_back(pose.apply(body[k]));
    std::sort(paddle.begin(), paddle.end(), lessXyz);
    std::size_t onPaddle = 0;
    for (std::size_t i = 0; i < sim.boundary().size(); ++i) {
        const Vec3 x = sim.boundary().x[i], v = sim.boundary().v[i];
        if (std::binary_search(paddle.begin(), paddle.end(), x, lessXyz)) {
            ++onPaddle;
            EXPECT_NEAR((v - Vec3(speed, 0, 0)).norm(), 0.0f, 1e-5f);
            EXPECT_NEAR((sim.boundary().a[i] - Vec3(accel, 0, 0)).norm(), 0.0f, 1e-4f);
        } else {
            EXPECT_EQ(v, Vec3::Zero());
            EXPECT_EQ(sim.boundary().a[i], Vec3::Zero());
        }
    }
    EXPECT_EQ(onPaddle, paddle.size());
    EXPECT_GT(onPaddle, 100u);
    EXPECT_EQ(sim.obstaclePoses().size(), 1u);
    EXPECT_EQ(sim.obstaclePoses()[0].offset, pose.offset);
}

Snapshot runPaddle(int threads, int frames) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    Scene s = paddleTank(180.0f);
    s.fluid.surfaceTensionModel = SurfaceTensionModel::Akinci2013;
    s.fluid.surfaceTension = 0.2f;
    s.fluid.adhesion = 0.3f;
    Simulation sim(s);
    for (int f = 0; f < frames; ++f)
        sim.advanceFrame();
    return snapshot(sim);
}

TEST(MovingObstacle, OneAndTwoThreadsBitIdentical) {
    const Snapshot one = runPaddle(1, 3), two = runPaddle(2, 3);
    ASSERT_GT(one.x.size(), 1500u); // more than the parallel loops' grain sizes
    expectBitIdentical(one, two);
}

TEST(MovingObstacle, RestoredRunContinuesBitIdentically) {
    const Scene s = paddleTank(180.0f);
    Simulation whole(s);
    whole.advanceFrame();
    const SimulationState mid = whole.state();
    whole.advanceFrame();
    whole.advanceFrame();
    Simulation resumed(s);
    resumed.restore(mid);
    resumed.advanceFrame();
    resumed.advanceFrame();
    expectBitIdentical(snapshot(whole), snapshot(resumed));
}

// A paddle turning at 180 degrees/s for 0.6 s: the fluid turns the same way about the axis,
// none of it is inside the paddle, none has left the container.
TEST(MovingObstacle, RotatingPaddleStirsTheFluidAndKeepsItOut) {
    const Scene s = paddleTank(180.0f);
    Simulation sim(s);
    for (int f = 0; f < 30; ++f)
        sim.advanceFrame();
    const FluidParticles& fl = sim.fluid();
    const geometry::PosedSolid paddle(solidOf(s.obstacles[0]), sim.obstaclePoses()[0]);
    double angular = 0, inertia = 0;
    std::size_t inside = 0, outside = 0;
    for (std::size_t i = 0; i < fl.size(); ++i) {
        const Vec3 r = fl.x[i] - Vec3(0.15f, 0, 0.15f);
        angular += r[2] * fl.v[i][0] - r[0] * fl.v[i][2]; // y component of r x v
        inertia += r[0] * r[0] + r[2] * r[2];
        inside += paddle.signedDistance(fl.x[i]) < -0.25f * s.particleSpacing;
        outside += !s.container.contains(fl.x[i]);
    }
    const double omegaFluid = angular / inertia, omegaPaddle = kPi;
    EXPECT_GT(omegaFluid, 0.05 * omegaPaddle) << omegaFluid;
    EXPECT_LT(omegaFluid, omegaPaddle) << omegaFluid;
    EXPECT_EQ(inside, 0u);
    EXPECT_EQ(outside, 0u);
}

// Fluid and obstacle moving together at 0.2 m/s without gravity: nothing moves relative to
// the obstacle, so its wall terms (pressure mirror, artificial and wall viscosity, friction)
// leave the fluid alone. A wall term with the obstacle's velocity left out would brake the
// fluid at its faces by metres per second squared.
TEST(MovingObstacle, FluidMovingWithTheObstacleIsLeftAlone) {
    Scene s;
    s.particleSpacing = 0.02f;
    s.gravity = Vec3::Zero();
    s.container = Box{Vec3(0, 0, 0), Vec3(0.8f, 0.4f, 0.4f)};
    s.fluid.initialPressure = InitialPressure::Zero;
    s.fluid.boundaryViscosity = 0.05f;
    s.fluid.artificialViscosity = 0.1f;
    FluidBlock b;
    b.shape.box = Box{Vec3(0.1f, 0.1f, 0.1f), Vec3(0.3f, 0.3f, 0.3f)};
    const Vec3 u(0.2f, 0, 0);
    b.velocity = u;
    s.fluidBlocks.push_back(b);
    Shape cube;
    cube.box = Box{Vec3(0.16f, 0.16f, 0.16f), Vec3(0.24f, 0.24f, 0.24f)};
    cube.motion.kind = Motion::Kind::Keyframes;
    cube.motion.times = {0, 1};
    cube.motion.translations = {Vec3::Zero(), u};
    cube.motion.pivot = Vec3(0.2f, 0.2f, 0.2f);
    s.obstacles.push_back(cube);
    s.time.fps = 20;
    Simulation sim(s);
    const Snapshot start = snapshot(sim);
    for (int f = 0; f < 5; ++f)
        sim.advanceFrame();
    const Snapshot end = snapshot(sim);
    const float t = float(sim.time());
    float worst = 0;
    for (std::size_t i = 0; i < end.x.size(); ++i)
        worst = std::max(worst, (end.x[i] - (start.x[i] + u * t)).norm());
    float worstV = 0;
    for (const Vec3& v : end.v)
        worstV = std::max(worstV, (v - u).norm());
    EXPECT_LT(worst, 0.05f * s.particleSpacing);
    EXPECT_LT(worstV, 0.01f);
}

// A keyframed motion whose keys do not move runs the moving-boundary path (placed and sorted
// every sub-step, relative velocities, the moving pressure mirror) on a resting pool with a
// submerged box: it must agree with the still obstacle's run to rounding.
TEST(MovingObstacle, MotionlessKeysAgreeWithAStillObstacle) {
    Scene s;
    s.particleSpacing = 0.02f;
    s.container = Box{Vec3(0, 0, 0), Vec3(0.2f, 0.3f, 0.2f)};
    FluidBlock b;
    b.shape.box = Box{Vec3(0, 0, 0), Vec3(0.2f, 0.2f, 0.2f)};
    s.fluidBlocks.push_back(b);
    Shape cube;
    cube.box = Box{Vec3(0.06f, 0.04f, 0.06f), Vec3(0.14f, 0.1f, 0.14f)};
    s.obstacles.push_back(cube);
    s.fluid.boundaryViscosity = 0.01f;
    s.time.fps = 25;
    Simulation still(s);
    s.obstacles[0].motion.kind = Motion::Kind::Keyframes;
    s.obstacles[0].motion.times = {0, 1};
    s.obstacles[0].motion.pivot = Vec3(0.1f, 0.07f, 0.1f);
    Simulation keyed(s);
    ASSERT_TRUE(keyed.obstaclesMove());
    // Twenty sub-steps: long enough for every term to act, short of the chaotic growth of
    // rounding differences in a WCSPH pool (a boundary particle placed by the identity pose,
    // (x - pivot) + pivot, may differ from x in the last bit).
    for (int k = 0; k < 20; ++k) {
        still.step(1.0);
        keyed.step(1.0);
    }
    ASSERT_EQ(still.time(), keyed.time());
    const Snapshot a = snapshot(still), b2 = snapshot(keyed);
    ASSERT_EQ(a.x.size(), b2.x.size());
    float worstX = 0, worstV = 0, maxV = 0;
    for (std::size_t i = 0; i < a.x.size(); ++i) {
        worstX = std::max(worstX, (a.x[i] - b2.x[i]).norm());
        worstV = std::max(worstV, (a.v[i] - b2.v[i]).norm());
        maxV = std::max(maxV, a.v[i].norm());
    }
    std::printf("still against motionless keys after 20 sub-steps: |dx| %.3g m, |dv| %.3g m/s "
                "(max |v| %.3g m/s)\n", worstX, worstV, maxV);
    EXPECT_GT(maxV, 1e-3f); // the pool moves (the comparison is not of two frozen states)
    EXPECT_LT(worstX, 1e-5f * s.particleSpacing);
    EXPECT_LT(worstV, 1e-3f * maxV);
}

} // namespace
