#include <tangent/frame.hpp>
#include <tangent/lighting.hpp>

#include <algorithm>
#include <cmath>

namespace tangent {
namespace {

bool finite3(glm::dvec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Unit vector or zero; never NaN. Scales first so huge and tiny inputs do not over/underflow.
glm::dvec3 unit_or_zero(glm::dvec3 v) {
    if (!finite3(v)) {
        return glm::dvec3(0.0);
    }
    const double m = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    if (!(m > 0.0)) {
        return glm::dvec3(0.0);
    }
    const glm::dvec3 s = v / m;
    return s / glm::length(s);
}

}  // namespace

double sanitize_shininess(double m) {
    if (!(m > 0.0)) {
        return 0.0;  // NaN, negative, zero
    }
    return std::min(m, kMaxShininess);
}

double specular_power(double n_dot_h, double shininess) {
    const double ndh = std::isnan(n_dot_h) ? 0.0 : std::clamp(n_dot_h, 0.0, 1.0);
    if (!(ndh > 0.0)) {
        return 0.0;  // 0^m = 0, including m = 0
    }
    const double m = sanitize_shininess(shininess);
    return m == 0.0 ? 1.0 : std::clamp(std::pow(ndh, m), 0.0, 1.0);
}

glm::dvec3 half_vector(glm::dvec3 to_light, glm::dvec3 to_eye) {
    const glm::dvec3 l = unit_or_zero(to_light), v = unit_or_zero(to_eye);
    if (l == glm::dvec3(0.0) || v == glm::dvec3(0.0)) {
        return glm::dvec3(0.0);
    }
    const glm::dvec3 h = l + v;
    // |l + v| is 2 cos(angle/2): below 1e-12 the direction is rounding noise.
    if (glm::length(h) < 1e-12) {
        return glm::dvec3(0.0);
    }
    return unit_or_zero(h);
}

LightingTerms blinn_phong(glm::dvec3 n, glm::dvec3 ng, glm::dvec3 to_light, glm::dvec3 to_eye,
                          double shininess) {
    LightingTerms out;
    const glm::dvec3 l = unit_or_zero(to_light);
    glm::dvec3 g = unit_or_zero(ng);
    glm::dvec3 s = unit_or_zero(n);
    if (s == glm::dvec3(0.0)) {
        s = g;
    }
    if (l == glm::dvec3(0.0) || s == glm::dvec3(0.0)) {
        return out;
    }
    if (g != glm::dvec3(0.0) && glm::dot(g, l) <= 0.0) {
        return out;  // the geometric surface faces away: self-shadowed
    }
    const double ndl = glm::dot(s, l);
    if (!(ndl > 0.0)) {
        return out;
    }
    out.diffuse = std::min(ndl, 1.0);
    const glm::dvec3 h = half_vector(to_light, to_eye);
    if (h == glm::dvec3(0.0)) {
        return out;
    }
    out.specular = specular_power(glm::dot(s, h), shininess);
    return out;
}

glm::dvec3 perturbed_normal(glm::dvec3 pu, glm::dvec3 pv, double bu, double bv) {
    const glm::dvec3 big_n = glm::cross(pu, pv);
    const glm::dvec3 n = unit_or_zero(big_n);
    return big_n + bu * glm::cross(n, pv) + bv * glm::cross(pu, n);
}

glm::dvec2 spot_scale_offset(const SpotCone& cone) {
    const double scale = 1.0 / std::max(0.001, std::cos(cone.inner) - std::cos(cone.outer));
    return {scale, -std::cos(cone.outer) * scale};
}

double spot_attenuation(const LightDesc& light, glm::dvec3 to_light) {
    const double len = glm::length(to_light);
    if (!light.spot || !(len > 0.0)) {
        return 1.0;
    }
    const glm::dvec2 so = spot_scale_offset(*light.spot);
    const double cd = glm::dot(to_light / len, light.direction);  // the axis is -direction
    const double a = std::clamp(cd * so.x + so.y, 0.0, 1.0);
    return a * a;
}

}  // namespace tangent
