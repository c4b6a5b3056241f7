#pragma once
// The environment term as the fixed-function tiers draw it (dot3, gouraud; DESIGN §14): per
// vertex on the CPU, like the light vectors, from the vertex normals (not bumped: the tiers'
// stated approximation). Pure CPU, testable without a context.
#include <tangent/environment.hpp>
#include <tangent/mesh.hpp>
#include <tangent/transform.hpp>

#include <glm/glm.hpp>

#include <vector>

namespace tangent {

// What a vertex sees of the environment: the irradiance E(n) / pi along its world normal (times
// the frame's intensity, as `irradiance` holds it; never negative) in rgb, and the Schlick weight
// (1 - max(n.v, 0))^5 of the view from `eye` in alpha, so that F(ks) = ks + (1 - ks) a.
// `mesh` is what the item draws (baked space), `model` its baked space to world, `frame` its
// decomposition (normals turn by frame.rotation); `from_world` turns world directions into the
// environment's frame (environment_from_world).
struct VertexEnvironmentInputs {
    const Mesh& mesh;
    const ObjectFrame& frame;
    const glm::dmat4& model;
    glm::dvec3 eye;
    const ShIrradiance& irradiance;
    glm::mat3 from_world{1.0f};
    float side = 1.0f;  // -1: the back faces of a double-sided item, their normals negated
};
void environment_at_vertices(const VertexEnvironmentInputs& in, std::vector<glm::vec4>& out);

// The reflection direction's irradiance, for the ambient specular term drawn where a driver has no
// cube maps: E(r) / pi in rgb (r the view's reflection about n), the Schlick weight in alpha.
void ambient_specular_at_vertices(const VertexEnvironmentInputs& in, std::vector<glm::vec4>& out);

// Below this ks (the most of its channels, at normal incidence) a material gets no reflection
// pass in the fixed-function tiers: 1%, a quarter of glTF's dielectric 4%.
inline constexpr float kMinReflectionKs = 0.01f;

}  // namespace tangent
