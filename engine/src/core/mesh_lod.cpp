#include <tangent/mesh_lod.hpp>

#include "surface_distance.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <span>

namespace tangent {
namespace {

bool finite_positions(const Mesh& mesh) {
    return std::all_of(mesh.positions.begin(), mesh.positions.end(), [](const glm::vec3& p) {
        return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    });
}

bool finite(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!std::isfinite(m[c][r])) {
                return false;
            }
        }
    }
    return true;
}

// Whether every triangle faces the way its corners' normals do, to within a little past edge-on:
// the simplifier can fold a triangle over (the 24x12 sphere's 126-triangle level had two), which
// back-face culling shows as a hole. One left standing edge-on is a sliver, and kept.
bool faces_outward(const Mesh& m, std::span<const std::uint32_t> indices) {
    if (m.normals.size() != m.positions.size()) {
        return true;
    }
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        const glm::dvec3 a(m.positions[indices[t]]), b(m.positions[indices[t + 1]]),
            c(m.positions[indices[t + 2]]);
        const glm::dvec3 face = glm::cross(b - a, c - a);
        const glm::dvec3 n = glm::dvec3(m.normals[indices[t]]) +
                             glm::dvec3(m.normals[indices[t + 1]]) +
                             glm::dvec3(m.normals[indices[t + 2]]);
        if (glm::dot(face, n) < -0.1 * glm::length(face) * glm::length(n)) {
            return false;
        }
    }
    return true;
}

// The authored levels (Mesh::lods) that are levels: each measured against the full mesh as a
// simplified one is, and kept where it has fewer triangles than the level before, folds no triangle
// over and strays less than `limit`; the errors grow down the chain. Their count, budget and
// colours are the author's.
std::vector<MeshLod> authored_lods(const Mesh& mesh, double limit) {
    std::vector<MeshLod> lods;
    std::size_t previous = mesh.indices.size();
    for (const std::vector<std::uint32_t>& level : mesh.lods) {
        if (lods.size() >= std::size_t(kMaxLodLevels)) {
            break;
        }
        if (level.size() < 3 || level.size() >= previous || !faces_outward(mesh, level)) {
            continue;
        }
        MeshLod lod{level, sampled_hausdorff(mesh.positions, mesh.indices, level, limit)};
        if (lod.error >= limit) {
            break;
        }
        if (!lods.empty() && lod.error <= lods.back().error) {
            lod.error = std::nextafter(lods.back().error, 1e300);
        }
        previous = level.size();
        lods.push_back(std::move(lod));
    }
    return lods;
}

}  // namespace

std::vector<MeshLod> build_lods(const Mesh& mesh, const LodDesc& desc) {
    std::vector<MeshLod> lods;
    const std::size_t n = mesh.positions.size();
    if (!mesh.lods.empty() && !mesh.indices.empty() && finite_positions(mesh)) {
        return authored_lods(
            mesh, 0.25 * double(meshopt_simplifyScale(&mesh.positions[0].x, n, sizeof(glm::vec3))));
    }
    // COLOR_0 is left whole: a vertex's colour dropped is a colour re-interpolated across a face.
    if (mesh.triangle_count() < desc.min_triangles || n == 0 || !mesh.colors.empty() ||
        !finite_positions(mesh)) {
        return lods;
    }
    const float* positions = &mesh.positions[0].x;
    std::vector<std::uint32_t> out(mesh.indices.size());
    std::size_t previous = mesh.indices.size();
    std::size_t budget = std::size_t(double(mesh.indices.size()) * desc.max_index_fraction);
    // A level further off than a quarter of the mesh's extent is no level; the measure stops there.
    const double limit = 0.25 * double(meshopt_simplifyScale(positions, n, sizeof(glm::vec3)));
    for (float target = 1.0f / 128.0f; target <= 0.25f && lods.size() < kMaxLodLevels;
         target *= 2.0f) {
        const std::size_t count =
            meshopt_simplify(out.data(), mesh.indices.data(), mesh.indices.size(), positions, n,
                             sizeof(glm::vec3), 0, target, meshopt_SimplifyLockBorder, nullptr);
        if (count < 3 || double(count) > desc.ratio * double(previous) || count > budget ||
            !faces_outward(mesh, std::span(out).first(count))) {
            continue;
        }
        MeshLod lod;
        lod.indices.assign(out.begin(), out.begin() + std::ptrdiff_t(count));
        // Measured, not meshoptimizer's estimate (which it undershoots on curved surfaces).
        lod.error = sampled_hausdorff(mesh.positions, mesh.indices, lod.indices, limit);
        if (lod.error >= limit) {
            break;  // coarser ones stray further
        }
        if (!lods.empty() && lod.error <= lods.back().error) {
            lod.error = std::nextafter(lods.back().error, 1e300);  // errors grow down the chain
        }
        lods.push_back(std::move(lod));
        previous = count;
        budget -= count;
    }
    return lods;
}

double lod_pixels_per_unit(const glm::dmat4& model, const glm::dvec3& centre, double radius,
                           const CameraDesc& camera, int viewport_height) {
    if (viewport_height <= 0 || !finite(model) || !finite(camera.view) ||
        !finite(camera.projection) || !std::isfinite(radius)) {
        return 0.0;
    }
    const double scale = max_axis_scale(model);
    const double per_world = std::abs(camera.projection[1][1]) * viewport_height * 0.5;
    if (!(scale > 0.0) || !(per_world > 0.0)) {
        return 0.0;
    }
    if (camera.projection[2][3] == 0.0) {  // orthographic: the same everywhere
        return scale * per_world;
    }
    // Perspective: at the sphere's nearest depth (a distance along the view axis).
    const glm::dvec3 eye = glm::dvec3(camera.view * model * glm::dvec4(centre, 1.0));
    const double depth = -eye.z - radius * scale;
    if (!(depth > 0.0)) {
        return 0.0;
    }
    return scale * per_world / depth;
}

double max_axis_scale(const glm::dmat4& model) {
    return std::max({glm::length(glm::dvec3(model[0])), glm::length(glm::dvec3(model[1])),
                     glm::length(glm::dvec3(model[2]))});
}

bool vertex_lighting_allows_lod(const glm::dvec3& centre, double radius, const glm::dvec3& eye,
                                std::span<const LightDesc> lights,
                                std::span<const std::uint32_t> reaching) {
    const auto far = [&](const glm::dvec3& from) {
        const double d = glm::length(from - centre);
        return std::isfinite(d) && radius <= kVertexLitLodAngle * d;
    };
    if (!std::isfinite(radius) || !far(eye)) {
        return false;
    }
    return std::none_of(reaching.begin(), reaching.end(), [&](std::uint32_t k) {
        if (k >= lights.size()) {
            return false;  // names no light
        }
        const LightDesc& l = lights[k];
        return l.spot || (l.kind == LightKind::Point && !far(l.position));
    });
}

int select_lod(std::span<const MeshLod> lods, double pixels_per_unit, double max_pixels) {
    if (!(max_pixels > 0.0) || !(pixels_per_unit > 0.0)) {
        return 0;
    }
    int level = 0;
    for (std::size_t k = 0; k < lods.size(); ++k) {
        if (lods[k].error * pixels_per_unit > max_pixels) {
            break;
        }
        level = int(k) + 1;
    }
    return level;
}

}  // namespace tangent
