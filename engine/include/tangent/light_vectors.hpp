#pragma once
// The per-frame light-vector kernel of the dot3 tier: for each vertex the tangent-space vector to
// the light (L, fed to the diffuse pass's normalization cube map) and, only when asked, the
// tangent-space half vector (H, for the specular pass).
//
// Layout, chosen by measurement (tangent-bench): the inputs are a structure of arrays (one float
// array per component of position, T, B and N, B precomputed as the paper does) so each vertex's
// maths vectorizes across vertices; the outputs are interleaved xyz per vertex because that is what
// glTexCoordPointer(3, GL_FLOAT, 0, ...) reads. Output vectors are NOT normalized: the cube map
// normalizes per pixel, and an unnormalized L = TBN (light - p) interpolates linearly and exactly
// across a triangle for a point light.
#include <tangent/mesh.hpp>

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace tangent {

// Structure-of-arrays copy of a mesh's positions and orthonormal frames, built once per mesh (and
// again when it changes). Each array holds `count` floats.
struct LightingStreams {
    std::size_t count = 0;
    std::vector<float> px, py, pz;  // position
    std::vector<float> tx, ty, tz;  // tangent T
    std::vector<float> bx, by, bz;  // bitangent B = cross(N, T) * w
    std::vector<float> nx, ny, nz;  // normal N

    // Bytes one full L + H pass reads and writes: 12 floats in, 6 out per vertex.
    std::size_t bytes_per_vertex_lh() const { return (12 + 6) * sizeof(float); }
};
LightingStreams make_lighting_streams(const Mesh& mesh);

// Half-open vertex index range [begin, end).
struct VertexRange {
    std::uint32_t begin = 0;
    std::uint32_t end = 0;
    bool operator==(const VertexRange&) const = default;
};
// The vertices `indices` reference, as sorted maximal runs. Indices >= vertex_count are ignored.
std::vector<VertexRange> referenced_ranges(std::span<const std::uint32_t> indices,
                                           std::size_t vertex_count);

enum class LightKind : std::uint8_t { Point, Directional };

struct LightVectorRequest {
    LightKind kind = LightKind::Point;
    glm::vec3 light{0.0f};  // object space: the light's position, or the direction towards it
    glm::vec3 eye{0.0f};    // object-space eye position; used only when want_half
    bool want_half = true;
};

// Writes, for every vertex in `ranges`, out_l[3i..3i+2] = TBN (light - p_i) (point) or TBN light
// (directional), and when request.want_half, out_h[3i..3i+2] = TBN (L/|L| + V/|V|) with V = eye -
// p_i (length in [0, 2]; zero when L or V is zero). Vertices outside `ranges` are not touched. No
// allocation. Matches compute_light_vectors_reference to within 2e-6 relative to the vector's
// scale.
void compute_light_vectors(const LightingStreams& s, const LightVectorRequest& request,
                           std::span<const VertexRange> ranges, float* out_l, float* out_h);

// The same in double precision, one vertex at a time, straight from the definition.
void compute_light_vectors_reference(const LightingStreams& s, const LightVectorRequest& request,
                                     std::span<const VertexRange> ranges, float* out_l,
                                     float* out_h);

}  // namespace tangent
