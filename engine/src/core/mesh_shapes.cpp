#include <tangent/mesh.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tangent {

Mesh make_uv_sphere(float radius, int segments, int rings) {
    segments = std::max(segments, 3);
    rings = std::max(rings, 2);
    Mesh m;
    const std::size_t n = std::size_t(segments + 1) * (rings + 1);
    m.positions.reserve(n);
    m.normals.reserve(n);
    m.uvs.reserve(n);
    m.tangents.reserve(n);
    const double pi = std::numbers::pi;
    for (int r = 0; r <= rings; ++r) {
        const double v = double(r) / rings;
        const double theta = v * pi;  // polar angle from +Y
        const double st = std::sin(theta), ct = std::cos(theta);
        for (int s = 0; s <= segments; ++s) {
            const double u = double(s) / segments;
            const double phi = u * 2.0 * pi;
            const double sp = std::sin(phi), cp = std::cos(phi);
            // P(u,v) = r (sinθ cosφ, cosθ, -sinθ sinφ): dP/dφ = r sinθ (-sinφ, 0, -cosφ).
            const glm::dvec3 nrm(st * cp, ct, -st * sp);
            const glm::dvec3 tan(-sp, 0.0, -cp);
            m.positions.emplace_back(glm::vec3(nrm * double(radius)));
            m.normals.emplace_back(glm::vec3(nrm));
            m.uvs.emplace_back(float(u), float(v));
            // B = cross(N, T) * w must point along +dP/dv (towards the south pole, increasing v).
            const glm::dvec3 dpdv(ct * cp, -st, -ct * sp);
            const double w = glm::dot(glm::cross(nrm, tan), dpdv) >= 0.0 ? 1.0 : -1.0;
            m.tangents.emplace_back(glm::vec3(tan), float(w));
        }
    }
    const std::uint32_t stride = std::uint32_t(segments + 1);
    for (int r = 0; r < rings; ++r) {
        for (int s = 0; s < segments; ++s) {
            const std::uint32_t a = std::uint32_t(r) * stride + std::uint32_t(s);
            const std::uint32_t b = a + stride;
            // Counter-clockwise seen from outside.
            if (r != 0) {
                m.indices.insert(m.indices.end(), {a, b, a + 1});
            }
            if (r != rings - 1) {
                m.indices.insert(m.indices.end(), {a + 1, b, b + 1});
            }
        }
    }
    return m;
}

}  // namespace tangent
