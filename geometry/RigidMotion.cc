#include "RigidMotion.h"

#include "Errors.h"

#include <cmath>

namespace sph::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Quaterniond keyRotation(const RigidMotion::Key& k) {
    if (k.degrees == 0.0)
        return Eigen::Quaterniond::Identity();
    return Eigen::Quaterniond(
        Eigen::AngleAxisd(k.degrees * kPi / 180.0, k.axis.cast<double>().normalized()));
}

/// The rotation vector (axis times angle, the shorter way) of unit quaternion @a q.
Eigen::Vector3d rotationVector(Eigen::Quaterniond q) {
    if (q.w() < 0)
        q.coeffs() = -q.coeffs();
    const Eigen::AngleAxisd aa(q);
    return aa.axis() * aa.angle();
}

} // namespace

RigidMotion RigidMotion::keyframes(std::vector<Key> keys, Interpolation interpolation,
                                   const Vec3& pivot) {
    if (keys.empty())
        throw GeometryError("a keyframed motion needs at least one key");
    for (std::size_t k = 1; k < keys.size(); ++k)
        if (!(keys[k].time > keys[k - 1].time))
            throw GeometryError("key times must increase");
    RigidMotion m;
    m.mKind = Kind::Keyframes;
    m.mInterpolation = interpolation;
    m.mPivot = pivot;
    for (const Key& k : keys) {
        Eigen::Quaterniond q = keyRotation(k);
        // The shorter way from the previous key.
        if (!m.mRotations.empty() && m.mRotations.back().dot(q) < 0)
            q.coeffs() = -q.coeffs();
        m.mRotations.push_back(q);
    }
    m.mKeys = std::move(keys);
    return m;
}

RigidMotion RigidMotion::rotation(const Vec3& center, const Vec3& axis, double degreesPerSecond) {
    RigidMotion m;
    m.mKind = Kind::Rotation;
    m.mPivot = center;
    m.mAxis = axis.normalized();
    m.mRate = degreesPerSecond * kPi / 180.0;
    return m;
}

RigidMotion RigidMotion::oscillation(const Vec3& direction, double amplitude, double frequency,
                                     double phase, double ramp) {
    RigidMotion m;
    m.mKind = Kind::Oscillation;
    m.mAxis = direction.normalized();
    m.mRate = amplitude;
    m.mFrequency = frequency;
    m.mPhase = phase;
    m.mRamp = ramp > 0.0 ? ramp : 0.0;
    return m;
}

Eigen::Vector3d RigidMotion::ramp(double t) const {
    if (!(mRamp > 0.0) || t >= mRamp)
        return Eigen::Vector3d(1.0, 0.0, 0.0);
    if (t <= 0.0)
        return Eigen::Vector3d::Zero();
    const double a = kPi / mRamp;
    return Eigen::Vector3d(0.5 * (1.0 - std::cos(a * t)), 0.5 * a * std::sin(a * t),
                           0.5 * a * a * std::cos(a * t));
}

Eigen::Vector3d RigidMotion::tangent(std::size_t i) const {
    // Catmull-Rom: the slope between the neighbours, one-sided at the ends, in m/s.
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < mKeys.size() ? i + 1 : i;
    return (mKeys[b].offset - mKeys[a].offset).cast<double>() / (mKeys[b].time - mKeys[a].time);
}

std::size_t RigidMotion::segment(double t) const {
    // The k with keys[k].time <= t < keys[k + 1].time (t inside the keys' span).
    std::size_t lo = 0, hi = mKeys.size() - 1;
    while (hi - lo > 1) {
        const std::size_t mid = (lo + hi) / 2;
        (mKeys[mid].time <= t ? lo : hi) = mid;
    }
    return lo;
}

Pose RigidMotion::pose(double t) const {
    Pose p;
    p.pivot = mPivot;
    switch (mKind) {
    case Kind::Still:
        break;
    case Kind::Rotation:
        p.rotation = Eigen::Quaternionf(Eigen::AngleAxisf(float(mRate * t), mAxis));
        break;
    case Kind::Oscillation:
        p.offset = mAxis * float(ramp(t)(0) * mRate * std::sin(2 * kPi * mFrequency * t + mPhase));
        break;
    case Kind::Keyframes: {
        if (t <= mKeys.front().time || mKeys.size() == 1) {
            p.offset = mKeys.front().offset;
            p.rotation = mRotations.front().cast<float>();
            break;
        }
        if (t >= mKeys.back().time) {
            p.offset = mKeys.back().offset;
            p.rotation = mRotations.back().cast<float>();
            break;
        }
        const std::size_t k = segment(t);
        const double t0 = mKeys[k].time, t1 = mKeys[k + 1].time, h = t1 - t0;
        const double s = (t - t0) / h;
        const Eigen::Vector3d p0 = mKeys[k].offset.cast<double>(),
                              p1 = mKeys[k + 1].offset.cast<double>();
        Eigen::Vector3d offset;
        if (mInterpolation == Interpolation::Linear) {
            offset = p0 + s * (p1 - p0);
        } else {
            // Cubic Hermite with Catmull-Rom tangents (one-sided at the ends), in time units.
            const double s2 = s * s, s3 = s2 * s;
            offset = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * tangent(k) +
                     (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * h * tangent(k + 1);
        }
        p.offset = offset.cast<float>();
        p.rotation = mRotations[k].slerp(s, mRotations[k + 1]).cast<float>();
        break;
    }
    }
    return p;
}

void RigidMotion::rates(double t, Eigen::Vector3d& linear, Eigen::Vector3d& angular) const {
    linear.setZero();
    angular.setZero();
    switch (mKind) {
    case Kind::Still:
        return;
    case Kind::Rotation:
        angular = mAxis.cast<double>() * mRate;
        return;
    case Kind::Oscillation: {
        const double w = 2 * kPi * mFrequency, arg = w * t + mPhase;
        const Eigen::Vector3d r = ramp(t);
        linear = mAxis.cast<double>() * (mRate * (r(1) * std::sin(arg) + r(0) * w * std::cos(arg)));
        return;
    }
    case Kind::Keyframes: {
        if (mKeys.size() == 1 || t < mKeys.front().time || t >= mKeys.back().time)
            return;
        const std::size_t k = segment(t);
        const double t0 = mKeys[k].time, t1 = mKeys[k + 1].time, h = t1 - t0;
        const double s = (t - t0) / h;
        const Eigen::Vector3d p0 = mKeys[k].offset.cast<double>(),
                              p1 = mKeys[k + 1].offset.cast<double>();
        if (mInterpolation == Interpolation::Linear) {
            linear = (p1 - p0) / h;
        } else {
            const double s2 = s * s;
            linear = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * h * tangent(k) +
                      (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * h * tangent(k + 1)) /
                     h;
        }
        // Slerp turns at a constant rate about a fixed axis within a segment.
        angular = rotationVector(mRotations[k + 1] * mRotations[k].conjugate()) / h;
        return;
    }
    }
}

RigidMotion::Kinematics RigidMotion::kinematics(double t) const {
    Kinematics k;
    rates(t, k.linear, k.angular);
    // The pivot's image moves with the offset; the body turns about it.
    k.centre = (mPivot + pose(t).offset).cast<double>();
    k.linearAcceleration = linearAcceleration(t);
    return k;
}

Vec3 RigidMotion::velocityAt(const Vec3& x, double t) const {
    return kinematics(t).velocity(x);
}

Eigen::Vector3d RigidMotion::linearAcceleration(double t) const {
    switch (mKind) {
    case Kind::Still:
    case Kind::Rotation:
        break;
    case Kind::Oscillation: {
        const double w = 2 * kPi * mFrequency, arg = w * t + mPhase;
        const Eigen::Vector3d r = ramp(t);
        return mAxis.cast<double>() *
               (mRate * (r(2) * std::sin(arg) + 2.0 * r(1) * w * std::cos(arg) -
                         r(0) * w * w * std::sin(arg)));
    }
    case Kind::Keyframes: {
        if (mInterpolation == Interpolation::Linear || mKeys.size() == 1 ||
            t < mKeys.front().time || t >= mKeys.back().time)
            break;
        const std::size_t k = segment(t);
        const double h = mKeys[k + 1].time - mKeys[k].time;
        const double s = (t - mKeys[k].time) / h;
        const Eigen::Vector3d p0 = mKeys[k].offset.cast<double>(),
                              p1 = mKeys[k + 1].offset.cast<double>();
        return ((12 * s - 6) * p0 + (6 * s - 4) * h * tangent(k) + (-12 * s + 6) * p1 +
                (6 * s - 2) * h * tangent(k + 1)) /
               (h * h);
    }
    }
    return Eigen::Vector3d::Zero();
}

Vec3 RigidMotion::accelerationAt(const Vec3& x, double t) const {
    return kinematics(t).acceleration(x);
}

} // namespace sph::geometry
