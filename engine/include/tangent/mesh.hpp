#pragma once
// CPU mesh data: indexed triangles with per-vertex position, normal, UV and tangent frame.
#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace tangent {

// Attributes are separate arrays (one per attribute); the light-vector kernel streams a
// structure-of-arrays copy of them (tangent/light_vectors.hpp).
//
// Conventions (glTF 2.0): UV (0,0) is the image's top-left texel, u to the right, v downwards.
// tangents[i].xyz = T = dP/du (projected perpendicular to N, unit); tangents[i].w = ±1 and the
// bitangent is B = cross(N, T) * w, which points along -dP/dv: towards the image's top, the axis an
// OpenGL-convention (green-up) normal map's green channel measures.
struct Mesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec2> uvs;
    std::vector<glm::vec4> tangents;
    std::vector<std::uint32_t> indices;  // triangle list

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t triangle_count() const { return indices.size() / 3; }
};

// UV sphere centred at the origin. `segments` around the equator (>= 3), `rings` pole to pole (>=
// 2). u runs with longitude (0 at +X, increasing towards -Z ... so that T = dP/du points east), v
// from the north pole (v = 0) to the south pole (v = 1). Normals and tangents are analytic; the
// seam column is duplicated so UVs stay continuous, and pole vertices get a tangent along their
// column's longitude.
Mesh make_uv_sphere(float radius, int segments, int rings);

}  // namespace tangent
