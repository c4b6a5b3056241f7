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
    std::vector<glm::vec2> uvs1;  // TEXCOORD_1 (empty: none), for textures that name texCoord 1
    // COLOR_0 (empty: none): linear RGBA multiplying the base colour (kd) and the coverage.
    std::vector<glm::vec4> colors;
    std::vector<glm::vec4> tangents;
    std::vector<std::uint32_t> indices;  // triangle list
    // Levels of detail authored with the mesh (glTF MSFT_lod, a generator's coarser copies),
    // finest first: triangle lists over these same vertex arrays, where each level's own vertices
    // follow the full mesh's (prepare_mesh_with_lods puts them there). Empty: the renderer
    // simplifies the mesh itself where levels are asked for (tangent/mesh_lod.hpp).
    std::vector<std::vector<std::uint32_t>> lods;

    std::size_t vertex_count() const { return positions.size(); }
    std::size_t triangle_count() const { return indices.size() / 3; }
};

// UV sphere centred at the origin: P(u,v) = r (sinθ cosφ, cosθ, -sinθ sinφ) with φ = 2πu, θ = πv,
// so v = 0 is the north pole (+Y, the image's top row) and T = dP/du points east. `segments` around
// the equator (>= 3), `rings` pole to pole (>= 2). Normals and tangents are analytic (w = +1); the
// seam column is duplicated so UVs stay continuous; pole vertices take their column's tangent.
Mesh make_uv_sphere(float radius, int segments, int rings);

// Torus around +Y: major radius R, minor radius r; u along the major circle, v around the tube.
Mesh make_torus(float major_radius, float minor_radius, int segments, int sides);

// Square in the XY plane facing +Z, side `size`, `divisions` quads per side (>= 1). u = +X, v = -Y.
Mesh make_plane(float size, int divisions);

// Axis-aligned cube of side `size`: 24 vertices (4 per face, flat normals), each face's UVs span
// [0,1]^2 upright when the face is viewed from outside with +Y (or -Z for the top/bottom) up.
Mesh make_cube(float size);

}  // namespace tangent
