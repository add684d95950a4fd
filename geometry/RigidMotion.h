#pragma once
/// @file RigidMotion.h  How an obstacle moves: a rigid pose at every time, and the velocity of
/// any of its points (what boundary particles carry into pressure, viscosity and friction).
///
/// A pose acts on the obstacle as the scene placed it: x(t) = R(t) (x - pivot) + pivot + d(t).
/// Kinds: still; keyframes (times with an offset d and a rotation about the pivot, linear or
/// smooth between them, held before the first and after the last); a constant rotation about an
/// axis through a point; a sinusoidal oscillation along a direction.

#include "Types.h"

#include <Eigen/Geometry>

#include <vector>

namespace sph::geometry {

/// x_world = rotation (x - pivot) + pivot + offset.
struct Pose {
    Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
    Vec3 pivot = Vec3::Zero();
    Vec3 offset = Vec3::Zero();

    Vec3 apply(const Vec3& x) const { return rotation * (x - pivot) + pivot + offset; }
    /// The point that apply() takes to @a x.
    Vec3 applyInverse(const Vec3& x) const {
        return rotation.conjugate() * (x - pivot - offset) + pivot;
    }
    /// A direction (a normal) as the pose turns it.
    Vec3 turn(const Vec3& n) const { return rotation * n; }
};

class RigidMotion {
public:
    /// The rates of the motion at one time, for the velocity and acceleration of many points.
    struct Kinematics {
        Eigen::Vector3d linear = Eigen::Vector3d::Zero();   ///< velocity of the pivot's image
        Eigen::Vector3d angular = Eigen::Vector3d::Zero();  ///< rad/s, world axes
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();   ///< the pivot's image
        Eigen::Vector3d linearAcceleration = Eigen::Vector3d::Zero();
        /// As RigidMotion::velocityAt() and accelerationAt() at that time.
        Vec3 velocity(const Vec3& x) const {
            return (linear + angular.cross(x.cast<double>() - centre)).cast<float>();
        }
        Vec3 acceleration(const Vec3& x) const {
            const Eigen::Vector3d r = x.cast<double>() - centre;
            return (linearAcceleration + angular.cross(angular.cross(r))).cast<float>();
        }
    };

    enum class Kind { Still, Keyframes, Rotation, Oscillation };
    enum class Interpolation {
        Linear, ///< offsets along straight lines, rotations by slerp, at constant speed a segment
        Smooth, ///< offsets on a Catmull-Rom spline through the keys (velocity continuous)
    };
    struct Key {
        double time = 0;             ///< s
        Vec3 offset = Vec3::Zero();  ///< m
        Vec3 axis = Vec3(0, 1, 0);   ///< of the rotation about the pivot (any length but zero)
        double degrees = 0;          ///< right-handed about axis
    };

    /// Not moving.
    RigidMotion() = default;
    /// Through @a keys (times increasing), rotations about @a pivot.
    static RigidMotion keyframes(std::vector<Key> keys, Interpolation interpolation,
                                 const Vec3& pivot);
    /// Turning at @a degreesPerSecond about the line through @a center along @a axis.
    static RigidMotion rotation(const Vec3& center, const Vec3& axis, double degreesPerSecond);
    /// d(t) = direction amplitude r(t) sin(2 pi frequency t + phase), direction made unit;
    /// r(t) = (1 - cos(pi t / ramp)) / 2 for 0 <= t < @a ramp (s), 1 after (0: no ramp), so
    /// that a wave paddle starts from rest and reaches its full stroke smoothly.
    static RigidMotion oscillation(const Vec3& direction, double amplitude, double frequency,
                                   double phase, double ramp = 0.0);

    Kind kind() const { return mKind; }
    bool moves() const { return mKind != Kind::Still; }
    /// The pose at time @a t (s).
    Pose pose(double t) const;
    /// The velocity at time @a t of the obstacle's point that is at world position @a x then.
    Vec3 velocityAt(const Vec3& x, double t) const;
    /// The acceleration at time @a t of the obstacle's point that is at @a x then: the pivot's
    /// acceleration plus the centripetal part of the turning. Keyframes contribute within a
    /// segment only (a linear path's corners at the keys are velocity jumps, not accelerations;
    /// slerp turns at a constant rate within a segment).
    Vec3 accelerationAt(const Vec3& x, double t) const;
    /// The rates at time @a t (velocityAt() and accelerationAt() of many points at once).
    Kinematics kinematics(double t) const;

private:
    /// Linear velocity of the pivot's image and angular velocity (rad/s, world axes) at t.
    void rates(double t, Eigen::Vector3d& linear, Eigen::Vector3d& angular) const;
    /// The pivot image's acceleration at t (m/s^2).
    Eigen::Vector3d linearAcceleration(double t) const;
    std::size_t segment(double t) const;
    /// The smooth curve's velocity at key @a i.
    Eigen::Vector3d tangent(std::size_t i) const;

    Kind mKind = Kind::Still;
    Interpolation mInterpolation = Interpolation::Linear;
    std::vector<Key> mKeys;
    std::vector<Eigen::Quaterniond> mRotations; ///< of the keys
    Vec3 mPivot = Vec3::Zero();
    Vec3 mAxis = Vec3(0, 1, 0); ///< Rotation, Oscillation (unit)
    double mRate = 0;           ///< Rotation: rad/s; Oscillation: amplitude, m
    double mFrequency = 0, mPhase = 0;
    double mRamp = 0; ///< Oscillation: the amplitude's rise time, s (0: none)
    /// Oscillation: r(t), r'(t), r''(t) of the ramp.
    Eigen::Vector3d ramp(double t) const;
};

} // namespace sph::geometry
