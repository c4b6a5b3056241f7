#include "surface_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tangent {

double point_triangle_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b,
                               const glm::dvec3& c) {
    const glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0.0 && d2 <= 0.0) {
        return glm::length(ap);  // vertex a
    }
    const glm::dvec3 bp = p - b;
    const double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0.0 && d4 <= d3) {
        return glm::length(bp);  // vertex b
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
        return glm::length(p - (a + ab * (d1 / (d1 - d3))));  // edge ab
    }
    const glm::dvec3 cp = p - c;
    const double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0.0 && d5 <= d6) {
        return glm::length(cp);  // vertex c
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
        return glm::length(p - (a + ac * (d2 / (d2 - d6))));  // edge ac
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
        return glm::length(p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))));  // edge bc
    }
    const double sum = va + vb + vc;
    if (!(std::abs(sum) > 0.0)) {  // degenerate: the nearest of its edges' ends
        return std::min({glm::length(ap), glm::length(bp), glm::length(cp)});
    }
    return glm::length(p - (a + ab * (vb / sum) + ac * (vc / sum)));  // inside the face
}

TriangleGrid::TriangleGrid(std::span<const glm::vec3> positions,
                           std::span<const std::uint32_t> indices)
    : positions_(positions), indices_(indices) {
    const std::size_t count = indices.size() / 3;
    if (count == 0) {
        return;
    }
    glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
    for (const std::uint32_t i : indices) {
        lo = glm::min(lo, glm::dvec3(positions[i]));
        hi = glm::max(hi, glm::dvec3(positions[i]));
    }
    // About one triangle per cell, at most 64 cells a side; flat extents get one cell.
    const int side = std::clamp(int(std::ceil(std::cbrt(double(count)))), 1, 64);
    const glm::dvec3 extent = glm::max(hi - lo, glm::dvec3(1e-9));
    const double longest = std::max({extent.x, extent.y, extent.z});
    for (int k = 0; k < 3; ++k) {
        size_[k] = std::max(1, int(std::ceil(side * extent[k] / longest)));
        cell_[k] = extent[k] / size_[k];
    }
    origin_ = lo;
    const std::size_t cells = std::size_t(size_.x) * std::size_t(size_.y) * std::size_t(size_.z);
    std::vector<std::vector<std::uint32_t>> lists(cells);
    for (std::uint32_t t = 0; t < count; ++t) {
        glm::dvec3 a(positions[indices[3 * t]]), b(positions[indices[3 * t + 1]]),
            c(positions[indices[3 * t + 2]]);
        const glm::ivec3 from = cell_of(glm::min(a, glm::min(b, c)));
        const glm::ivec3 to = cell_of(glm::max(a, glm::max(b, c)));
        for (int z = from.z; z <= to.z; ++z) {
            for (int y = from.y; y <= to.y; ++y) {
                for (int x = from.x; x <= to.x; ++x) {
                    lists[(std::size_t(z) * size_.y + std::size_t(y)) * size_.x + std::size_t(x)]
                        .push_back(t);
                }
            }
        }
    }
    first_.reserve(cells + 1);
    for (const auto& l : lists) {
        first_.push_back(std::uint32_t(triangles_.size()));
        triangles_.insert(triangles_.end(), l.begin(), l.end());
    }
    first_.push_back(std::uint32_t(triangles_.size()));
}

glm::ivec3 TriangleGrid::cell_of(const glm::dvec3& p) const {
    const glm::dvec3 f = (p - origin_) / cell_;
    return glm::clamp(glm::ivec3(glm::floor(f)), glm::ivec3(0), size_ - 1);
}

double TriangleGrid::nearest_in(const glm::ivec3& c, const glm::dvec3& p, double best,
                                double enough) const {
    const std::size_t cell =
        (std::size_t(c.z) * std::size_t(size_.y) + std::size_t(c.y)) * std::size_t(size_.x) +
        std::size_t(c.x);
    for (std::uint32_t k = first_[cell]; k < first_[cell + 1] && best > enough; ++k) {
        const std::uint32_t t = triangles_[k];
        best = std::min(best, point_triangle_distance(p, glm::dvec3(positions_[indices_[3 * t]]),
                                                      glm::dvec3(positions_[indices_[3 * t + 1]]),
                                                      glm::dvec3(positions_[indices_[3 * t + 2]])));
    }
    return best;
}

double TriangleGrid::distance(const glm::dvec3& p, double limit, double enough) const {
    double best = limit;
    if (first_.empty()) {
        return best;
    }
    const glm::ivec3 home = cell_of(p);
    const double step = std::min({cell_.x, cell_.y, cell_.z});
    const int rings =
        int(std::min(double(std::max({size_.x, size_.y, size_.z})), limit / step + 2.0));
    // Shell by shell (cells at Chebyshev distance r from p's): anything beyond shell r is at least
    // r cell widths away, so a nearer triangle already found ends the search.
    for (int r = 0; r <= rings && !(best <= double(r - 1) * step) && best > enough; ++r) {
        const glm::ivec3 lo = glm::max(home - r, glm::ivec3(0));
        const glm::ivec3 hi = glm::min(home + r, size_ - 1);
        for (int z = lo.z; z <= hi.z; ++z) {
            for (int y = lo.y; y <= hi.y; ++y) {
                for (int x = lo.x; x <= hi.x; ++x) {
                    const glm::ivec3 c(x, y, z);
                    if (glm::max(glm::abs(c - home).x,
                                 glm::max(glm::abs(c - home).y, glm::abs(c - home).z)) == r) {
                        best = nearest_in(c, p, best, enough);
                    }
                }
            }
        }
    }
    return best;
}

double sampled_hausdorff(std::span<const glm::vec3> positions, std::span<const std::uint32_t> a,
                         std::span<const std::uint32_t> b, double limit) {
    const TriangleGrid to_a(positions, a), to_b(positions, b);
    double worst = 0.0;
    std::vector<bool> seen(positions.size(), false);
    for (const std::uint32_t i : a) {
        if (!seen[i]) {
            seen[i] = true;
            worst = std::max(worst, to_b.distance(glm::dvec3(positions[i]), limit, worst));
        }
    }
    for (std::size_t t = 0; t + 2 < b.size(); t += 3) {
        const glm::dvec3 p(positions[b[t]]), q(positions[b[t + 1]]), r(positions[b[t + 2]]);
        for (const glm::dvec3& s :
             {(p + q + r) / 3.0, (p + q) * 0.5, (q + r) * 0.5, (r + p) * 0.5}) {
            worst = std::max(worst, to_a.distance(s, limit, worst));
        }
    }
    return worst;
}

}  // namespace tangent
