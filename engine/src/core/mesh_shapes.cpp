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
            // B = cross(N, T) points north, along -dP/dv: w = +1 everywhere.
            m.tangents.emplace_back(glm::vec3(tan), 1.0f);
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

Mesh make_torus(float major_radius, float minor_radius, int segments, int sides) {
    segments = std::max(segments, 3);
    sides = std::max(sides, 3);
    Mesh m;
    const double pi = std::numbers::pi;
    for (int j = 0; j <= sides; ++j) {
        const double v = double(j) / sides;
        const double psi = v * 2.0 * pi;  // around the tube, 0 = outer equator, then up
        for (int i = 0; i <= segments; ++i) {
            const double u = double(i) / segments;
            const double phi = u * 2.0 * pi;
            // Same longitude convention as the sphere: dP/du points along (-sinφ, 0, -cosφ).
            const glm::dvec3 radial(std::cos(phi), 0.0, -std::sin(phi));
            const glm::dvec3 nrm = radial * std::cos(psi) + glm::dvec3(0, 1, 0) * std::sin(psi);
            const glm::dvec3 pos = radial * double(major_radius) + nrm * double(minor_radius);
            const glm::dvec3 tan(-std::sin(phi), 0.0, -std::cos(phi));
            // dP/dv = r (-radial sinψ + Y cosψ) * 2π; B must point along -dP/dv.
            const glm::dvec3 dpdv = -radial * std::sin(psi) + glm::dvec3(0, 1, 0) * std::cos(psi);
            const double w = glm::dot(glm::cross(nrm, tan), -dpdv) >= 0.0 ? 1.0 : -1.0;
            m.positions.emplace_back(glm::vec3(pos));
            m.normals.emplace_back(glm::vec3(nrm));
            m.uvs.emplace_back(float(u), float(v));
            m.tangents.emplace_back(glm::vec3(tan), float(w));
        }
    }
    const std::uint32_t stride = std::uint32_t(segments + 1);
    for (int j = 0; j < sides; ++j) {
        for (int i = 0; i < segments; ++i) {
            const std::uint32_t a = std::uint32_t(j) * stride + std::uint32_t(i);
            const std::uint32_t b = a + stride;
            // v grows around the tube towards +Y from the outside: (a, a+1, b) faces outwards.
            m.indices.insert(m.indices.end(), {a, a + 1, b, a + 1, b + 1, b});
        }
    }
    return m;
}

Mesh make_plane(float size, int divisions) {
    divisions = std::max(divisions, 1);
    Mesh m;
    const std::uint32_t stride = std::uint32_t(divisions + 1);
    for (int j = 0; j <= divisions; ++j) {
        for (int i = 0; i <= divisions; ++i) {
            const float u = float(i) / float(divisions), v = float(j) / float(divisions);
            m.positions.emplace_back((u - 0.5f) * size, (0.5f - v) * size, 0.0f);
            m.normals.emplace_back(0.0f, 0.0f, 1.0f);
            m.uvs.emplace_back(u, v);
            m.tangents.emplace_back(1.0f, 0.0f, 0.0f, 1.0f);
        }
    }
    for (std::uint32_t j = 0; j < std::uint32_t(divisions); ++j) {
        for (std::uint32_t i = 0; i < std::uint32_t(divisions); ++i) {
            const std::uint32_t a = j * stride + i, b = a + stride;  // a top-left, b below it
            m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    }
    return m;
}

Mesh make_cube(float size) {
    Mesh m;
    const float h = size * 0.5f;
    // Per face: outward normal, the tangent (image right) and the image-up direction.
    const struct {
        glm::vec3 n, right, up;
    } faces[] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
    };
    for (const auto& f : faces) {
        const std::uint32_t base = std::uint32_t(m.positions.size());
        const float corners[4][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};  // (u, v), v down
        for (const auto& c : corners) {
            m.positions.push_back(f.n * h + f.right * ((c[0] - 0.5f) * size) +
                                  f.up * ((0.5f - c[1]) * size));
            m.normals.push_back(f.n);
            m.uvs.emplace_back(c[0], c[1]);
            const float w = glm::dot(glm::cross(f.n, f.right), f.up) >= 0.0f ? 1.0f : -1.0f;
            m.tangents.emplace_back(f.right, w);
        }
        m.indices.insert(m.indices.end(), {base, base + 2, base + 1, base + 1, base + 2, base + 3});
    }
    return m;
}

}  // namespace tangent
