#include "Camera.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph {
namespace render {

namespace {

constexpr float kPi = 3.14159265358979f;
float radians(float degrees) {
    return degrees * kPi / 180.0f;
}
float degrees(float radians) {
    return radians * 180.0f / kPi;
}
constexpr float kMaxElevation = 89.0f;

} // namespace

Eigen::Vector3f Camera::eye() const {
    const float az = radians(azimuth), el = radians(elevation);
    const Eigen::Vector3f dir(std::cos(el) * std::sin(az), std::sin(el),
                              std::cos(el) * std::cos(az));
    return target + distance * dir;
}

Eigen::Matrix4f Camera::view() const {
    const Eigen::Vector3f e = eye();
    const Eigen::Vector3f f = (target - e).normalized();
    const Eigen::Vector3f s = f.cross(Eigen::Vector3f::UnitY()).normalized();
    const Eigen::Vector3f u = s.cross(f);
    Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
    m.block<1, 3>(0, 0) = s.transpose();
    m.block<1, 3>(1, 0) = u.transpose();
    m.block<1, 3>(2, 0) = -f.transpose();
    m(0, 3) = -s.dot(e);
    m(1, 3) = -u.dot(e);
    m(2, 3) = f.dot(e);
    return m;
}

Eigen::Matrix4f Camera::projection(float aspect) const {
    const float nearPlane =
        std::max(1e-4f, std::max(distance - 4.0f * sceneRadius, distance * 0.01f));
    const float farPlane = distance + 8.0f * sceneRadius;
    const float t = 1.0f / std::tan(radians(fovY) * 0.5f);
    Eigen::Matrix4f m = Eigen::Matrix4f::Zero();
    m(0, 0) = t / aspect;
    m(1, 1) = t;
    m(2, 2) = (farPlane + nearPlane) / (nearPlane - farPlane);
    m(2, 3) = 2.0f * farPlane * nearPlane / (nearPlane - farPlane);
    m(3, 2) = -1.0f;
    return m;
}

Eigen::Vector2f Camera::project(const Eigen::Vector3f& p, int width, int height) const {
    const Eigen::Vector4f clip = projection(float(width) / float(height)) * view() *
                                 Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
    if (clip.w() <= 0.0f) {
        return Eigen::Vector2f::Constant(std::numeric_limits<float>::quiet_NaN());
    }
    const float x = clip.x() / clip.w(), y = clip.y() / clip.w();
    return Eigen::Vector2f((x + 1.0f) * 0.5f * float(width), (1.0f - y) * 0.5f * float(height));
}

void Camera::frame(const Bounds& bounds, float aspect) {
    if (bounds.empty())
        return;
    target = bounds.center();
    sceneRadius = std::max(bounds.radius(), 1e-3f);
    const float halfY = radians(fovY) * 0.5f;
    const float halfX = std::atan(std::tan(halfY) * aspect);
    distance = 1.05f * sceneRadius / std::sin(std::min(halfX, halfY));
}

void Camera::lookAt(const Eigen::Vector3f& eyePosition, const Eigen::Vector3f& targetPosition) {
    target = targetPosition;
    const Eigen::Vector3f d = eyePosition - targetPosition;
    distance = std::max(d.norm(), 1e-6f);
    elevation = std::clamp(degrees(std::asin(std::clamp(d.y() / distance, -1.0f, 1.0f))),
                           -kMaxElevation, kMaxElevation);
    azimuth = degrees(std::atan2(d.x(), d.z()));
}

void Camera::orbit(float deltaAzimuth, float deltaElevation) {
    azimuth = std::fmod(azimuth + deltaAzimuth, 360.0f);
    elevation = std::clamp(elevation + deltaElevation, -kMaxElevation, kMaxElevation);
}

void Camera::zoom(float factor) {
    if (factor > 0.0f && std::isfinite(factor)) {
        distance = std::clamp(distance * factor, 1e-3f * sceneRadius, 100.0f * sceneRadius);
    }
}

void Camera::pan(float dx, float dy) {
    const Eigen::Matrix4f v = view();
    const Eigen::Vector3f right = v.block<1, 3>(0, 0).transpose();
    const Eigen::Vector3f up = v.block<1, 3>(1, 0).transpose();
    const float visibleHeight = 2.0f * distance * std::tan(radians(fovY) * 0.5f);
    target += (dx * right + dy * up) * visibleHeight;
}

} // namespace render
} // namespace sph
