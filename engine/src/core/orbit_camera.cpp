#include <tangent/orbit_camera.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace tangent {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kPitchLimit = kPi / 2.0 - 0.01;
}  // namespace

OrbitCamera OrbitCamera::from_camera(const CameraDesc& camera, double target_distance) {
    OrbitCamera o;
    const glm::dmat4 inv = glm::inverse(camera.view);
    const glm::dvec3 eye(inv[3]);
    const glm::dvec3 forward = glm::normalize(-glm::dvec3(inv[2]));
    o.distance = std::clamp(target_distance, o.min_distance, o.max_distance);
    o.target = eye + forward * o.distance;
    // eye = target + distance * (cos(pitch) sin(yaw), sin(pitch), cos(pitch) cos(yaw))
    const glm::dvec3 back = -forward;
    o.pitch = std::clamp(std::asin(std::clamp(back.y, -1.0, 1.0)), -kPitchLimit, kPitchLimit);
    o.yaw = std::atan2(back.x, back.z);
    const double p11 = camera.projection[1][1];
    if (std::isfinite(p11) && p11 > 0.0) {
        o.fov_y = 2.0 * std::atan(1.0 / p11);
    }
    return o;
}

void OrbitCamera::rotate(double dx, double dy, int viewport_height) {
    if (!std::isfinite(dx) || !std::isfinite(dy)) {
        return;
    }
    const double per_pixel = kPi / double(std::max(viewport_height, 1));
    yaw = std::remainder(yaw - dx * per_pixel, 2.0 * kPi);
    pitch = std::clamp(pitch + dy * per_pixel, -kPitchLimit, kPitchLimit);
}

void OrbitCamera::zoom(double steps) {
    if (!std::isfinite(steps)) {
        return;
    }
    distance = std::clamp(distance * std::pow(0.9, steps), min_distance, max_distance);
}

glm::dvec3 OrbitCamera::eye() const {
    return target + distance * glm::dvec3(std::cos(pitch) * std::sin(yaw), std::sin(pitch),
                                          std::cos(pitch) * std::cos(yaw));
}

CameraDesc OrbitCamera::camera(double aspect) const {
    CameraDesc c;
    c.view = glm::lookAt(eye(), target, glm::dvec3(0.0, 1.0, 0.0));
    c.projection = glm::perspective(fov_y, std::max(aspect, 1e-6), distance * 0.01,
                                    distance * 100.0 + distance);
    return c;
}

}  // namespace tangent
