#include <tangent/transform.hpp>

#include <algorithm>
#include <cmath>

namespace tangent {
namespace {

double max_abs(const glm::dmat3& m) {
    double r = 0.0;
    for (int c = 0; c < 3; ++c) {
        for (int k = 0; k < 3; ++k) {
            r = std::max(r, std::abs(m[c][k]));
        }
    }
    return r;
}

glm::dmat3 cofactor(const glm::dmat3& m) {
    // Columns of the cofactor matrix are cross products of the columns: cof(M) = det(M) M^-T.
    return glm::dmat3(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
}

}  // namespace

ObjectFrame decompose_world(const glm::dmat4& world) {
    ObjectFrame f;
    f.translation = glm::dvec3(world[3]);
    const glm::dmat3 a(world);
    const double norm = max_abs(a);
    if (!(norm > 0.0) || !std::isfinite(norm)) {
        f.singular = true;
        return f;
    }
    // Work on A / norm so 1e-20 and 1e20 scales iterate like 1.
    const glm::dmat3 an = a / norm;
    const double det = glm::determinant(an);
    if (!(std::abs(det) > 1e-14) || !std::isfinite(det)) {
        f.singular = true;
        return f;
    }
    f.mirrored = det < 0.0;
    // Higham's Newton iteration for the orthogonal polar factor, with determinant scaling.
    glm::dmat3 r = an;
    for (int i = 0; i < 60; ++i) {
        const glm::dmat3 rinvt = glm::transpose(glm::inverse(r));
        const double g = std::cbrt(std::abs(glm::determinant(r)));
        const glm::dmat3 next = 0.5 * (r / g + rinvt * g);
        const double change = max_abs(next - r);
        r = next;
        if (change < 1e-15) {
            break;
        }
    }
    glm::dmat3 p = glm::transpose(r) * an;  // symmetric positive definite
    p = 0.5 * (p + glm::transpose(p));
    const double pdet = glm::determinant(p);
    const double s = std::cbrt(pdet);
    f.rotation = r;
    f.stretch = p / s;
    f.scale = s * norm;
    f.uniform = max_abs(f.stretch - glm::dmat3(1.0)) < 1e-9;
    if (f.uniform) {
        f.stretch = glm::dmat3(1.0);
    }
    return f;
}

glm::dvec3 world_point_to_baked(const ObjectFrame& f, glm::dvec3 p) {
    return glm::transpose(f.rotation) * (p - f.translation) / f.scale;
}

glm::dvec3 world_direction_to_baked(const ObjectFrame& f, glm::dvec3 d) {
    const glm::dvec3 b = glm::transpose(f.rotation) * d;
    const double len = glm::length(b);
    return len > 0.0 && std::isfinite(len) ? b / len : glm::dvec3(0.0, 0.0, 1.0);
}

Mesh bake_stretch(const Mesh& mesh, const glm::dmat3& stretch) {
    Mesh out = mesh;
    const glm::dmat3 inv = glm::inverse(stretch);
    for (std::size_t i = 0; i < out.positions.size(); ++i) {
        out.positions[i] = glm::vec3(stretch * glm::dvec3(mesh.positions[i]));
    }
    for (std::size_t i = 0; i < out.normals.size(); ++i) {
        const glm::dvec3 n = glm::normalize(inv * glm::dvec3(mesh.normals[i]));
        out.normals[i] = glm::vec3(n);
        if (i < out.tangents.size()) {
            glm::dvec3 t = stretch * glm::dvec3(glm::vec3(mesh.tangents[i]));
            t -= n * glm::dot(n, t);
            const double len = glm::length(t);
            if (len > 0.0 && std::isfinite(len)) {
                out.tangents[i] = glm::vec4(glm::vec3(t / len), mesh.tangents[i].w);
            }
        }
    }
    return out;
}

glm::dmat3 normal_matrix(const glm::dmat4& world) {
    const glm::dmat3 a(world);
    const double norm = max_abs(a);
    if (!(norm > 0.0) || !std::isfinite(norm)) {
        return glm::dmat3(1.0);
    }
    const glm::dmat3 an = a / norm;
    glm::dmat3 c = cofactor(an);  // det(an) an^-T: no division, so no overflow
    if (glm::determinant(an) < 0.0) {
        c = -c;
    }
    const double cn = max_abs(c);
    return cn > 0.0 ? c / cn : glm::dmat3(1.0);
}

}  // namespace tangent
