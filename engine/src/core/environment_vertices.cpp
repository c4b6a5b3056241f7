#include "environment_vertices.hpp"

#include <algorithm>
#include <cmath>

namespace tangent {

namespace {

// Calls f(n, v) per vertex with the world normal and the direction to the eye, both unit, in the
// environment's frame.
template <class F>
void each_vertex(const VertexEnvironmentInputs& in, std::vector<glm::vec4>& out, F&& f) {
    const Mesh& m = in.mesh;
    const std::size_t n = m.vertex_count();
    out.resize(n);
    const glm::mat3 turn = in.side * (in.from_world * glm::mat3(in.frame.rotation));
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec3 normal = i < m.normals.size() ? m.normals[i] : glm::vec3(0, 0, 1);
        glm::vec3 nw = turn * normal;
        const float nl = glm::length(nw);
        nw = nl > 1e-20f ? nw / nl : glm::vec3(0.0f, 1.0f, 0.0f);
        const glm::dvec3 p = glm::dvec3(in.model * glm::dvec4(glm::dvec3(m.positions[i]), 1.0));
        glm::dvec3 v = in.eye - p;
        const double vl = glm::length(v);
        v = vl > 1e-30 ? v / vl : glm::dvec3(nw);
        out[i] = f(nw, glm::normalize(in.from_world * glm::vec3(v)));
    }
}

float schlick_weight(glm::vec3 n, glm::vec3 v) {
    const float c = std::clamp(glm::dot(n, v), 0.0f, 1.0f);
    const float k = 1.0f - c;
    return k * k * k * k * k;
}

}  // namespace

void environment_at_vertices(const VertexEnvironmentInputs& in, std::vector<glm::vec4>& out) {
    each_vertex(in, out, [&](glm::vec3 n, glm::vec3 v) {
        return glm::vec4(glm::max(in.irradiance.at(n), glm::vec3(0.0f)), schlick_weight(n, v));
    });
}

void ambient_specular_at_vertices(const VertexEnvironmentInputs& in, std::vector<glm::vec4>& out) {
    each_vertex(in, out, [&](glm::vec3 n, glm::vec3 v) {
        const glm::vec3 r = 2.0f * glm::dot(n, v) * n - v;
        return glm::vec4(glm::max(in.irradiance.at(glm::normalize(r)), glm::vec3(0.0f)),
                         schlick_weight(n, v));
    });
}

}  // namespace tangent
