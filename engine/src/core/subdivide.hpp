#pragma once
// Midpoint subdivision, for dot3's items whose triangles are too large for per-vertex half vectors
// (the renderer's smear bound, renderer_impl.hpp). Pure CPU.
#include <tangent/mesh.hpp>

namespace tangent {

// Each triangle into four by its edges' midpoints, `levels` times (an edge shared by two triangles
// is split once, so the copy stays as connected as the mesh); every attribute interpolated at the
// midpoints (normals and tangents' xyz renormalized, tangents' w taken from the edge's first end).
// The original vertices come first, in their order. The full mesh only: its levels of detail are
// left out.
Mesh subdivide_mesh(const Mesh& m, int levels);

// The longest triangle edge of `m` (0 without triangles).
double longest_edge(const Mesh& m);

// dot3's smear bound: the half vectors at a triangle's corners differ by more than this (radians)
// and the per-vertex interpolation smears a highlight over the triangle (a near light over large
// flat tiles), so the item is drawn from a subdivided copy of its mesh.
inline constexpr double kMaxHalfVectorSpread = 0.2;
inline constexpr int kMaxSubdivisionLevels = 4;
inline constexpr std::size_t kMaxSubdividedTriangles = 65536;
// How far H turns across a triangle of longest edge `edge` (world units) for a point light and an
// eye at those distances from the item's nearest surface: L turns by about edge / light distance,
// V by edge / eye distance, H by half their sum; at most pi.
double half_vector_spread(double edge, double light_distance, double eye_distance);
// The levels subdivide_mesh needs to bring `spread` within kMaxHalfVectorSpread (each halves the
// edges), at most kMaxSubdivisionLevels and kMaxSubdividedTriangles for a mesh of `triangles`.
int subdivision_levels(double spread, std::size_t triangles);

}  // namespace tangent
