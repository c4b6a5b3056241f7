#pragma once
// How far apart two triangle lists over the same vertices are (mesh_lod.cpp measures each level of
// detail with it): distances from points to the nearest triangle through a uniform grid of the
// triangles' bounds, and a sampled two-sided Hausdorff distance.
#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace tangent {

class TriangleGrid {
  public:
    TriangleGrid(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices);
    // The distance from `p` to the nearest triangle, or `limit` when none is nearer (the search
    // stops there: a far point costs no more than a near one). With `enough`, the search also stops
    // at the first triangle at most that far, and returns its distance: a maximum over points needs
    // no point's exact distance below the maximum so far.
    double distance(const glm::dvec3& p, double limit, double enough = -1.0) const;

  private:
    glm::ivec3 cell_of(const glm::dvec3& p) const;
    double nearest_in(const glm::ivec3& c, const glm::dvec3& p, double best, double enough) const;
    std::span<const glm::vec3> positions_;
    std::span<const std::uint32_t> indices_;
    glm::dvec3 origin_{0.0}, cell_{1.0};
    glm::ivec3 size_{0};
    std::vector<std::uint32_t> first_;      // per cell, into triangles_ (size cells + 1)
    std::vector<std::uint32_t> triangles_;  // triangle numbers, cell by cell
};

// The distance from p to the triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
double point_triangle_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                               const glm::dvec3& c);

// The larger of: the farthest vertex `a` uses from `b`'s surface, and the farthest of `b`'s
// triangles' centroids and edge midpoints from `a`'s surface, up to `limit`. `a` and `b` index
// `positions`.
double sampled_hausdorff(std::span<const glm::vec3> positions, std::span<const std::uint32_t> a,
                         std::span<const std::uint32_t> b, double limit);

}  // namespace tangent
