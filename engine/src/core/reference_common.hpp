#pragma once
// Pieces the two CPU references (three_spheres.cpp, frame_reference.cpp) share: the camera ray
// through a pixel centre and the 8-bit store, so both sample exactly as GL rasterizes.
#include <tangent/image.hpp>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace tangent::detail {

struct Ray {
    glm::dvec3 origin;
    glm::dvec3 direction;  // unit
};

// The ray through the centre of pixel (x, y), row 0 at the top, for inverse(projection * view).
inline Ray pixel_ray(const glm::dmat4& inverse_view_projection, int x, int y, int width,
                     int height) {
    const double nx = 2.0 * (x + 0.5) / width - 1.0;
    const double ny = 1.0 - 2.0 * (y + 0.5) / height;
    const glm::dvec4 a = inverse_view_projection * glm::dvec4(nx, ny, -1.0, 1.0);
    const glm::dvec4 b = inverse_view_projection * glm::dvec4(nx, ny, 1.0, 1.0);
    const glm::dvec3 o = glm::dvec3(a) / a.w;
    return {o, glm::normalize(glm::dvec3(b) / b.w - o)};
}

inline std::uint8_t unorm8(double v) {
    return std::uint8_t(std::clamp(std::lround(v * 255.0), 0L, 255L));
}

// Stores `rgb` (clamped to [0, 1]) opaque into an RGBA8 image.
inline void store_rgb(Image8& img, int x, int y, glm::dvec3 rgb) {
    std::uint8_t* p = img.at(x, y);
    p[0] = unorm8(rgb.x);
    p[1] = unorm8(rgb.y);
    p[2] = unorm8(rgb.z);
    p[3] = 255;
}

}  // namespace tangent::detail
