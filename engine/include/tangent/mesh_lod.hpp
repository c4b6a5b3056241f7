#pragma once
// Levels of detail (DESIGN §12): coarser triangle lists over a mesh's own vertices, made once when
// the mesh is prepared (meshoptimizer's simplifier), and the choice per item and frame of the
// coarsest one whose geometric error, projected at the item's nearest point, stays under a fraction
// of a pixel. The renderer gives levels to perpixel items, and to dot3 items whose lights and eye
// are far (vertex_lighting_allows_lod), never to gouraud's (RendererDesc::lod_pixels). A level
// shares the full mesh's vertex data (its buffers, its light vectors); only the triangles differ,
// so a far item costs the driver fewer vertices and triangles and the image moves by less than the
// bound at its silhouette.
#include <tangent/frame.hpp>
#include <tangent/mesh.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace tangent {

struct MeshLod {
    // A triangle list over the mesh's vertices (an authored level's own among them: Mesh::lods).
    std::vector<std::uint32_t> indices;
    // How far the level's surface strays from the full mesh's, in mesh units: a two-sided
    // Hausdorff distance, sampled at every vertex of the full mesh and at the level's triangles'
    // centroids and edge midpoints.
    double error = 0.0;
};

// The simplifier keeps open borders where they are (so meshes that meet along a border show no
// cracks at any level) and is asked for errors doubling from 1/128 of the mesh's extent up to a
// quarter of it (a level that strays further ends the chain); a result becomes a level when it has
// at most `ratio` of the previous level's triangles (the full mesh's for the first) and the levels'
// indices stay within `max_index_fraction` of the full list's in number (the renderer keeps them
// 16-bit where it can: then half the full list's bytes).
struct LodDesc {
    // Meshes with fewer triangles get no levels: too little to save for a draw's fixed cost.
    std::size_t min_triangles = 128;
    double ratio = 0.6;
    double max_index_fraction = 1.0;
};
inline constexpr int kMaxLodLevels = 6;

// The levels, finest first. A mesh that carries its own (Mesh::lods) gets those, measured the same
// way, each kept where it has fewer triangles than the one before, folds no triangle over and
// strays less than a quarter of the extent. Otherwise simplified ones: none when the mesh is too
// small, does not simplify, has vertex colours (COLOR_0, which a level would re-interpolate across
// its larger faces) or a non-finite position. Texture coordinates and normals are re-interpolated
// across a level's faces too; that is what the tests' image comparisons measure. Each level has
// fewer triangles and a larger error than the one before.
std::vector<MeshLod> build_lods(const Mesh& mesh, const LodDesc& desc = {});

// Pixels per mesh unit at the nearest point of a bounding sphere (`centre`, `radius` in mesh units,
// `model` mesh -> world) seen by `camera` in a viewport `viewport_height` pixels high. 0 when the
// camera is inside the sphere or any input is degenerate (non-finite, a zero-size view): then only
// the full mesh will do.
double lod_pixels_per_unit(const glm::dmat4& model, const glm::dvec3& centre, double radius,
                           const CameraDesc& camera, int viewport_height);
// The longest of `model`'s three axes: how much it scales a bounding sphere's radius.
double max_axis_scale(const glm::dmat4& model);

// Whether an item whose per-vertex lighting is interpolated (dot3's light and half vectors) may
// draw a level: its bounding sphere (world `centre`, `radius`) subtends at most
// kVertexLitLodAngle from the eye and from every point light that reaches it, and no spot does.
// Then the unit vectors to the light and the eye turn by at most that across the item, so a larger
// face interpolates what the full mesh's do, as perpixel's normals are (ScaleGLTest measures both
// pictures); a spot's falloff, taken per vertex, and a near light's highlight would move. Gouraud,
// which lights all of it at the vertices, takes no level (it moved its picture past that test's
// bound).
// `reaching`: the indices into `lights` of those that reach the item (PreparedItem::lights; one
// past the end names none).
inline constexpr double kVertexLitLodAngle = 0.1;  // radians (r / distance)
bool vertex_lighting_allows_lod(const glm::dvec3& centre, double radius, const glm::dvec3& eye,
                                std::span<const LightDesc> lights,
                                std::span<const std::uint32_t> reaching);

// The level to draw: 0 for the full mesh, k >= 1 for lods[k - 1], the coarsest whose error times
// `pixels_per_unit` is at most `max_pixels`. max_pixels <= 0 (or pixels_per_unit <= 0): 0.
int select_lod(std::span<const MeshLod> lods, double pixels_per_unit, double max_pixels);

}  // namespace tangent
