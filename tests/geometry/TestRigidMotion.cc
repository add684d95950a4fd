// Rigid motion: poses against closed forms (rotation, oscillation, keys), the velocity of a
// point against the finite difference of its path for every kind, smooth keys continuous.
#include <geometry/Errors.h>
#include <geometry/RigidMotion.h>

#include <gtest/gtest.h>

using namespace sph;
using namespace sph::geometry;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The central difference of the path of the point that starts at @a x0.
Vec3 pathVelocity(const RigidMotion& m, const Vec3& x0, double t) {
    const double e = 1e-3; // positions are floats: a smaller step measures their rounding
    return ((m.pose(t + e).apply(x0).cast<double>() - m.pose(t - e).apply(x0).cast<double>()) /
            (2 * e))
        .cast<float>();
}

void expectVelocitiesMatchPaths(const RigidMotion& m, double t0, double t1) {
    const Vec3 points[] = {Vec3(0.3f, 0.1f, -0.2f), Vec3(1, 1, 1), Vec3(-0.5f, 0.2f, 0.7f)};
    for (int k = 1; k < 20; ++k) {
        const double t = t0 + (t1 - t0) * k / 20.0;
        for (const Vec3& x0 : points) {
            const Vec3 x = m.pose(t).apply(x0);
            EXPECT_TRUE(m.velocityAt(x, t).isApprox(pathVelocity(m, x0, t), 2e-3f))
                << "t " << t << ": " << m.velocityAt(x, t).transpose() << " against "
                << pathVelocity(m, x0, t).transpose();
        }
    }
}

} // namespace

TEST(RigidMotion, StillIsTheIdentity) {
    const RigidMotion m;
    EXPECT_FALSE(m.moves());
    EXPECT_EQ(m.pose(3.0).apply(Vec3(1, 2, 3)), Vec3(1, 2, 3));
    EXPECT_EQ(m.velocityAt(Vec3(1, 2, 3), 3.0), Vec3::Zero());
}

TEST(RigidMotion, RotationAboutAnAxisThroughAPoint) {
    // 90 degrees a second about +y through (1, 0, 0): +x turns to -z.
    const RigidMotion m = RigidMotion::rotation(Vec3(1, 0, 0), Vec3(0, 2, 0), 90.0);
    EXPECT_TRUE(m.pose(1.0).apply(Vec3(2, 0, 0)).isApprox(Vec3(1, 0, -1), 1e-6f));
    EXPECT_TRUE(m.pose(4.0).apply(Vec3(2, 5, 0)).isApprox(Vec3(2, 5, 0), 1e-5f));
    EXPECT_TRUE(m.velocityAt(Vec3(2, 0, 0), 0.0).isApprox(Vec3(0, 0, float(-kPi / 2)), 1e-6f));
    expectVelocitiesMatchPaths(m, 0, 2);
}

TEST(RigidMotion, OscillationAlongADirection) {
    const RigidMotion m = RigidMotion::oscillation(Vec3(0, 0, 3), 0.1, 2.0, 0.0);
    EXPECT_TRUE(m.pose(0.125).offset.isApprox(Vec3(0, 0, 0.1f), 1e-6f)); // a quarter period
    EXPECT_NEAR(m.pose(0.25).offset.z(), 0.0f, 1e-7f);
    EXPECT_NEAR(m.velocityAt(Vec3::Zero(), 0.0).z(), float(0.1 * 4 * kPi), 1e-5f);
    expectVelocitiesMatchPaths(m, 0, 1);
}

TEST(RigidMotion, LinearKeysMoveAtConstantRates) {
    using K = RigidMotion::Key;
    const RigidMotion m = RigidMotion::keyframes(
        {K{1.0, Vec3::Zero(), Vec3(0, 0, 1), 0.0}, K{3.0, Vec3(2, 0, 0), Vec3(0, 0, 1), 90.0}},
        RigidMotion::Interpolation::Linear, Vec3(0.5f, 0, 0));
    // Held before the first key and after the last.
    EXPECT_EQ(m.pose(0.0).apply(Vec3(1, 0, 0)), Vec3(1, 0, 0));
    EXPECT_TRUE(m.pose(9.0).apply(Vec3(1, 0, 0)).isApprox(Vec3(2.5f, 0.5f, 0), 1e-6f));
    // Half way: half the offset, 45 degrees about the pivot.
    const Vec3 half = m.pose(2.0).apply(Vec3(1, 0, 0));
    const float c = std::sqrt(0.5f) * 0.5f;
    EXPECT_TRUE(half.isApprox(Vec3(1.5f + c, c, 0), 1e-6f)) << half.transpose();
    EXPECT_EQ(m.velocityAt(Vec3(1, 0, 0), 0.5), Vec3::Zero());
    expectVelocitiesMatchPaths(m, 1.0, 3.0);
}

TEST(RigidMotion, SmoothKeysPassThroughEveryKeyWithAContinuousVelocity) {
    using K = RigidMotion::Key;
    const RigidMotion m = RigidMotion::keyframes(
        {K{0.0, Vec3(0, 0, 0)}, K{1.0, Vec3(1, 0, 0)}, K{2.0, Vec3(1, 1, 0)}, K{4.0, Vec3(0, 1, 0)}},
        RigidMotion::Interpolation::Smooth, Vec3::Zero());
    EXPECT_TRUE(m.pose(1.0).offset.isApprox(Vec3(1, 0, 0)));
    EXPECT_TRUE(m.pose(2.0).offset.isApprox(Vec3(1, 1, 0)));
    // At an inner key the velocity is the Catmull-Rom tangent from both sides.
    const Vec3 before = m.velocityAt(m.pose(1.0 - 1e-6).apply(Vec3::Zero()), 1.0 - 1e-6);
    const Vec3 after = m.velocityAt(m.pose(1.0 + 1e-6).apply(Vec3::Zero()), 1.0 + 1e-6);
    EXPECT_TRUE(before.isApprox(Vec3(0.5f, 0.5f, 0), 1e-4f)) << before.transpose();
    EXPECT_TRUE(after.isApprox(before, 1e-4f)) << after.transpose();
    expectVelocitiesMatchPaths(m, 0.0, 4.0);
}

TEST(RigidMotion, KeysMustBeInOrder) {
    using K = RigidMotion::Key;
    EXPECT_THROW(RigidMotion::keyframes({K{1.0}, K{1.0}}, RigidMotion::Interpolation::Linear,
                                        Vec3::Zero()),
                 GeometryError);
    EXPECT_THROW(RigidMotion::keyframes({}, RigidMotion::Interpolation::Linear, Vec3::Zero()),
                 GeometryError);
}

namespace {

/// The central difference of the velocity along the path of the point that starts at @a x0.
Vec3 pathAcceleration(const RigidMotion& m, const Vec3& x0, double t) {
    const double e = 1e-3;
    const Vec3 ahead = m.pose(t + e).apply(x0), behind = m.pose(t - e).apply(x0);
    return ((m.velocityAt(ahead, t + e).cast<double>() - m.velocityAt(behind, t - e).cast<double>()) /
            (2 * e))
        .cast<float>();
}

void expectAccelerationsMatchPaths(const RigidMotion& m, double t0, double t1, float tol) {
    const Vec3 points[] = {Vec3(0.3f, 0.1f, -0.2f), Vec3(1, 1, 1), Vec3(-0.5f, 0.2f, 0.7f)};
    for (int k = 1; k < 20; ++k) {
        const double t = t0 + (t1 - t0) * k / 20.0;
        for (const Vec3& x0 : points) {
            const Vec3 x = m.pose(t).apply(x0);
            const Vec3 want = pathAcceleration(m, x0, t);
            EXPECT_LT((m.accelerationAt(x, t) - want).norm(), tol * std::max(1.0f, want.norm()))
                << "t " << t << ": " << m.accelerationAt(x, t).transpose() << " against "
                << want.transpose();
        }
    }
}

} // namespace

TEST(RigidMotion, ARampedOscillationStartsAtRestAndReachesItsStroke) {
    // Amplitude 0.1 m at 2 Hz rising over 0.75 s as (1 - cos(pi t / 0.75)) / 2.
    const RigidMotion m = RigidMotion::oscillation(Vec3(0, 0, 3), 0.1, 2.0, 0.0, 0.75);
    EXPECT_EQ(m.pose(0.0).offset, Vec3::Zero());
    EXPECT_NEAR(m.velocityAt(Vec3::Zero(), 0.0).norm(), 0.0f, 1e-7f); // from rest
    // At 0.375 s, half the ramp: r = 1/2, sin(2 pi 2 0.375) = -1.
    EXPECT_NEAR(m.pose(0.375).offset.z(), -0.05f, 1e-6f);
    // From the ramp's end on, the plain oscillation (a quarter period after 1 s: +A).
    EXPECT_TRUE(m.pose(1.125).offset.isApprox(Vec3(0, 0, 0.1f), 1e-6f));
    const RigidMotion plain = RigidMotion::oscillation(Vec3(0, 0, 3), 0.1, 2.0, 0.0);
    for (double t : {0.75, 0.9, 1.3})
        EXPECT_TRUE(
            m.velocityAt(Vec3::Zero(), t).isApprox(plain.velocityAt(Vec3::Zero(), t), 1e-5f));
    // Velocities and accelerations are the derivatives of the path, through the ramp too.
    expectVelocitiesMatchPaths(m, 0, 1.49);
    expectAccelerationsMatchPaths(m, 0.01, 1.5, 2e-3f);
}

TEST(RigidMotion, AccelerationsMatchTheDifferenceOfVelocities) {
    // Turning: the centripetal omega^2 r towards the axis.
    const RigidMotion spin = RigidMotion::rotation(Vec3(0.1f, 0, 0), Vec3(0, 0, 1), 90);
    const Vec3 x(1.1f, 0, 0.5f);
    EXPECT_TRUE(spin.accelerationAt(x, 0).isApprox(Vec3(-float(kPi * kPi / 4), 0, 0), 1e-5f))
        << spin.accelerationAt(x, 0).transpose();
    expectAccelerationsMatchPaths(spin, 0, 2, 2e-3f);
    // Oscillating: -A w^2 sin(w t + phase) along the direction.
    const RigidMotion wave = RigidMotion::oscillation(Vec3(0, 2, 0), 0.05, 1.5, 0.3);
    expectAccelerationsMatchPaths(wave, 0, 1, 2e-3f);
    // Smooth keys: the second derivative of the spline within each segment, and the
    // centripetal part of the slerp's turning.
    std::vector<RigidMotion::Key> keys(4);
    for (int k = 0; k < 4; ++k) {
        keys[k].time = 0.5 * k;
        keys[k].offset = Vec3(0.1f * k * k, 0.05f * (k % 2), 0);
        keys[k].axis = Vec3(0, 1, 0);
        keys[k].degrees = 30.0 * k;
    }
    const RigidMotion smooth =
        RigidMotion::keyframes(keys, RigidMotion::Interpolation::Smooth, Vec3(0, 0.5f, 0));
    for (int s = 0; s < 3; ++s)
        expectAccelerationsMatchPaths(smooth, 0.5 * s + 0.01, 0.5 * s + 0.49, 5e-3f);
    // Linear keys: no acceleration of the pivot within a segment.
    const RigidMotion linear =
        RigidMotion::keyframes(keys, RigidMotion::Interpolation::Linear, Vec3(0, 0.5f, 0));
    expectAccelerationsMatchPaths(linear, 0.51, 0.99, 5e-3f);
    EXPECT_EQ(RigidMotion().accelerationAt(x, 1), Vec3::Zero());
}
