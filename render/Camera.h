#pragma once
/// @file Camera.h  An orbit camera around a target point, y up, with a perspective projection.

#include "Mesh.h"

#include <Eigen/Core>

namespace sph {
namespace render {

/// Orbit camera: the eye sits at @c distance from @c target, at @c azimuth degrees around the
/// y axis (0 = on the +z side) and @c elevation degrees above the horizontal plane.
struct Camera {
    Eigen::Vector3f target = Eigen::Vector3f::Zero();
    float azimuth = 30.0f;    ///< degrees around +y, 0 looks from +z towards -z
    float elevation = 25.0f;  ///< degrees above the xz plane, kept within (-89, 89)
    float distance = 3.0f;    ///< eye to target, scene units
    float fovY = 40.0f;       ///< vertical field of view, degrees
    float sceneRadius = 1.0f; ///< size of what is shown; sets the near and far planes

    /// Position of the eye in world space.
    Eigen::Vector3f eye() const;
    /// World-to-eye matrix (OpenGL conventions, column-major).
    Eigen::Matrix4f view() const;
    /// Eye-to-clip perspective matrix for a viewport of the given aspect (width / height).
    Eigen::Matrix4f projection(float aspect) const;
    /// Pixel position of a world point in a width x height image, origin at the top left,
    /// x right, y down. Points behind the eye give NaN.
    Eigen::Vector2f project(const Eigen::Vector3f& p, int width, int height) const;

    /// Keeps direction and angles, moves target and distance so that @a bounds fits the view
    /// with a small margin at the given aspect.
    void frame(const Bounds& bounds, float aspect);
    /// Sets target and the angles/distance from an eye position (eye != target).
    void lookAt(const Eigen::Vector3f& eyePosition, const Eigen::Vector3f& targetPosition);

    /// Turns the eye around the target by the given angles in degrees.
    void orbit(float deltaAzimuth, float deltaElevation);
    /// Multiplies the distance by @a factor (> 0).
    void zoom(float factor);
    /// Moves the target in the view plane by fractions of the visible height.
    void pan(float dx, float dy);
};

} // namespace render
} // namespace sph
