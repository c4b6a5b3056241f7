#pragma once
// An orbit camera for hosts and the demo: drag to turn around a target, wheel to move closer or
// further. Pure CPU; the host feeds it pointer motion in pixels.
#include <tangent/frame.hpp>

#include <glm/glm.hpp>

namespace tangent {

struct OrbitCamera {
    glm::dvec3 target{0.0};
    double distance = 5.0;  // eye to target
    double yaw = 0.0;       // radians about +Y; 0 looks from +Z towards -Z
    double pitch = 0.0;     // radians above the target's horizon, kept inside (-pi/2, pi/2)
    double fov_y = 0.6;     // radians
    double min_distance = 1e-3;
    double max_distance = 1e6;

    // The orbit that reproduces `camera` (a view with no roll): the eye and direction are kept,
    // the target is `target_distance` ahead of the eye.
    static OrbitCamera from_camera(const CameraDesc& camera, double target_distance);

    // A drag of (dx, dy) pixels in a viewport `viewport_height` pixels high: a full-height drag
    // turns by pi. Pitch stops 0.01 rad short of the poles.
    void rotate(double dx, double dy, int viewport_height);
    // Wheel steps (positive: closer); each step scales the distance by 0.9.
    void zoom(double steps);

    glm::dvec3 eye() const;
    // Near and far planes follow the distance (0.01x to 100x plus the far side of the orbit).
    CameraDesc camera(double aspect) const;
};

}  // namespace tangent
