#pragma once
// Tangent frames: generation with MikkTSpace semantics (what glTF 2.0 asks for when TANGENT is
// absent), normal generation, and the repairs imported frames need. None of these ever write a NaN:
// where nothing is usable a frame falls back to any orthonormal frame around N.
#include <tangent/mesh.hpp>

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace tangent {

// A unit vector perpendicular to `n` (Duff et al. 2017, branchless and continuous except at
// n.z = -0). A zero, tiny or non-finite `n` is treated as +Z, giving +X.
glm::vec3 any_perpendicular(glm::vec3 n);

// The glTF handedness rule for imported TANGENT.w: finite w < 0 gives -1, anything else (+1, 0, -0,
// 0.5, NaN, inf) gives +1, so B = cross(N, T) * w is always unit.
float sanitize_handedness(float w);

struct TangentReport {
    std::size_t triangles = 0;
    std::size_t degenerate_uv_triangles = 0;        // zero UV area: contribute no tangent
    std::size_t degenerate_position_triangles = 0;  // zero area (coincident/collinear positions)
    std::size_t split_vertices = 0;   // vertices duplicated at mirrored seams (opposite w)
    std::size_t fallback_frames = 0;  // vertex groups with no usable triangle: any_perpendicular
    std::size_t out_of_range_indices = 0;  // triangles skipped because an index was out of range
    // For each vertex appended by a split, in order, the vertex it copies (to carry other
    // attributes, e.g. when rewriting a glTF).
    std::vector<std::uint32_t> split_sources;
};

// Generates tangents and handedness for `mesh` (needs positions, normals, uvs, indices; missing UVs
// make every frame a fallback). MikkTSpace semantics:
//  - per triangle T = dP/du and an orientation w = sign((cross(N, T) . -dP/dv)) against the
//    average of its vertex normals (glTF's v runs down the image, B points up it), so an upright,
//    unmirrored mapping has w = +1 whatever the winding;
//  - each corner projects T perpendicular to its vertex normal and adds it weighted by the corner
//    angle; corners of a vertex are grouped by orientation, and a vertex used by both orientations
//    (a mirrored UV seam) is split: the w = -1 group gets a new vertex appended after the existing
//    ones, in vertex order, and its corners are re-pointed;
//  - degenerate-UV corners join the vertex's majority group without adding a direction;
//  - Gram-Schmidt against N, unit T; groups with nothing usable fall back to any_perpendicular(N).
// The result does not depend on the order of the triangles or the rotation of their corners (up to
// float rounding of the sums).
TangentReport generate_tangents(Mesh& mesh);

// Area-weighted smooth normals (sum of face cross products). A vertex whose triangles all have zero
// area gets +Z. Returns the number of such vertices.
std::size_t generate_smooth_normals(Mesh& mesh);

// Flat normals: every triangle gets three vertices of its own carrying the face normal (zero-area
// faces get +Z); tangents are dropped. glTF asks for this when NORMAL is absent.
void generate_flat_normals(Mesh& mesh);

// Repairs imported frames in place: non-finite or zero normals -> +Z; tangents made perpendicular
// to N and unit (Gram-Schmidt), or any_perpendicular(N) when T is non-finite or parallel to N; w
// through sanitize_handedness. Returns the number of vertices that needed more than rounding.
std::size_t sanitize_frames(Mesh& mesh);

// Exact change of basis for a possibly skewed frame with columns T, B, N (object -> tangent is the
// inverse of [T B N], which equals the TBN rows of the paper's eq. 4 only when the frame is
// orthonormal). Singular frames fall back to an orthonormal frame around N.
struct TangentBasis {
    glm::dmat3 to_object;   // columns T, B, N
    glm::dmat3 to_tangent;  // inverse of to_object
};
TangentBasis make_tangent_basis(glm::dvec3 t, glm::dvec3 b, glm::dvec3 n);

}  // namespace tangent
