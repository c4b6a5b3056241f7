#include <tangent/frame_reference.hpp>
#include <tangent/lighting.hpp>
#include <tangent/pbr.hpp>
#include <tangent/texture_math.hpp>
#include <tangent/transform.hpp>

#include "reference_common.hpp"

#include <algorithm>
#include <cmath>

namespace tangent {
namespace {

struct WorldMesh {
    std::vector<glm::dvec3> p, n, t;
    std::vector<double> w;
    const Mesh* mesh = nullptr;
    const MaterialDesc* material = nullptr;
    std::vector<std::uint32_t> lights;
    bool mirrored = false;
    glm::dvec3 lo{1e300}, hi{-1e300};
    std::size_t item = 0;  // index in FrameDesc::items
};

// Bilinear sample with GL_REPEAT and texel centres at (i + 0.5) / w, channels 0..2 in [0, 1].
bool ray_box(glm::dvec3 o, glm::dvec3 inv_d, glm::dvec3 lo, glm::dvec3 hi, double tmax) {
    double t0 = 0.0, t1 = tmax;
    for (int a = 0; a < 3; ++a) {
        double n = (lo[a] - o[a]) * inv_d[a], f = (hi[a] - o[a]) * inv_d[a];
        if (n > f) {
            std::swap(n, f);
        }
        t0 = std::max(t0, n);
        t1 = std::min(t1, f);
        if (t0 > t1) {
            return false;
        }
    }
    return true;
}
struct Hit {
    const WorldMesh* mesh = nullptr;
    std::size_t item = 0;
    std::uint32_t tri = 0;
    double b1 = 0, b2 = 0;
    double dist = 1e300;
};

// The world-space copy of every item the lookups know.
std::vector<WorldMesh> build_world(
    const FrameDesc& f, const std::function<const PreparedMesh*(MeshHandle)>& meshes,
    const std::function<const MaterialDesc*(MaterialHandle)>& materials, double& triangles) {
    std::vector<WorldMesh> world;
    for (const DrawItem& item : f.items) {
        const PreparedMesh* pm = meshes(item.mesh);
        const MaterialDesc* md = materials(item.material);
        if (!pm || !md) {
            continue;
        }
        WorldMesh w;
        w.item = std::size_t(&item - f.items.data());
        w.mesh = &pm->mesh;
        w.material = md;
        const glm::dmat3 a(item.world);
        const glm::dmat3 nm = normal_matrix(item.world);
        w.mirrored = glm::determinant(a) < 0.0;
        for (std::size_t v = 0; v < pm->mesh.positions.size(); ++v) {
            const glm::dvec3 p =
                glm::dvec3(item.world * glm::dvec4(glm::dvec3(pm->mesh.positions[v]), 1.0));
            w.p.push_back(p);
            w.lo = glm::min(w.lo, p);
            w.hi = glm::max(w.hi, p);
            w.n.push_back(glm::normalize(nm * glm::dvec3(pm->mesh.normals[v])));
            w.t.push_back(a * glm::dvec3(glm::vec3(pm->mesh.tangents[v])));
            w.w.push_back(world_handedness(pm->mesh.tangents[v].w, item.world));
        }
        if (item.all_lights) {
            for (std::uint32_t j = 0; j < f.lights.size(); ++j) {
                w.lights.push_back(j);
            }
        } else {
            w.lights.assign(item.lights.begin(), item.lights.end());
        }
        triangles += double(pm->mesh.triangle_count());
        world.push_back(std::move(w));
    }
    return world;
}

// The nearest front-facing (or double-sided) triangle along the ray.
// MASK: whether the hit on triangle `t` at barycentrics (b1, b2) is drawn, as the tiers test it:
// alpha x the diffuse texture's alpha >= the cutoff. Rays pass through what is not.
bool covered(const WorldMesh& w, std::uint32_t t, double b1, double b2) {
    const MaterialDesc& m = *w.material;
    if (m.alpha_mode != AlphaMode::Mask) {
        return true;
    }
    double a = m.alpha;
    const auto& uvs = w.mesh->uvs;
    if (m.diffuse_texture && uvs.size() == w.mesh->positions.size()) {
        const auto& idx = w.mesh->indices;
        const glm::dvec2 uv = (1.0 - b1 - b2) * glm::dvec2(uvs[idx[t]]) +
                              b1 * glm::dvec2(uvs[idx[t + 1]]) + b2 * glm::dvec2(uvs[idx[t + 2]]);
        a *= sample_bilinear(*m.diffuse_texture, uv).a;
    }
    return a >= m.alpha_cutoff;
}

Hit closest_hit(const std::vector<WorldMesh>& world, glm::dvec3 o, glm::dvec3 d) {
    const glm::dvec3 inv_d(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
    Hit h;
    for (const WorldMesh& w : world) {
        if (!ray_box(o, inv_d, w.lo, w.hi, h.dist)) {
            continue;
        }
        const auto& idx = w.mesh->indices;
        for (std::uint32_t t = 0; t + 2 < idx.size(); t += 3) {
            const glm::dvec3 &p0 = w.p[idx[t]], &p1 = w.p[idx[t + 1]], &p2 = w.p[idx[t + 2]];
            const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
            const glm::dvec3 pv = glm::cross(d, e2);
            const double det = glm::dot(e1, pv);
            if (std::abs(det) < 1e-300) {
                continue;
            }
            // Back faces (as GL winds them, mirrored items reversed) are culled unless the
            // material is double-sided.
            const bool front = w.mirrored ? det < 0.0 : det > 0.0;
            if (!front && !w.material->double_sided) {
                continue;
            }
            const double id = 1.0 / det;
            const glm::dvec3 tv = o - p0;
            const double b1 = glm::dot(tv, pv) * id;
            if (b1 < 0.0 || b1 > 1.0) {
                continue;
            }
            const glm::dvec3 qv = glm::cross(tv, e1);
            const double b2 = glm::dot(d, qv) * id;
            if (b2 < 0.0 || b1 + b2 > 1.0) {
                continue;
            }
            const double dist = glm::dot(e2, qv) * id;
            if (dist > 1e-9 && dist < h.dist && covered(w, t, b1, b2)) {
                h = {&w, w.item, t, b1, b2, dist};
            }
        }
    }
    return h;
}

}  // namespace

Result<Image8> render_frame_reference(
    const FrameDesc& f, const std::function<const PreparedMesh*(MeshHandle)>& meshes,
    const std::function<const MaterialDesc*(MaterialHandle)>& materials,
    const FrameReferenceDesc& desc) {
    double triangles = 0;
    const std::vector<WorldMesh> world = build_world(f, meshes, materials, triangles);
    if (double(f.width) * f.height * triangles > desc.max_work) {
        return Error{"frame reference: " + std::to_string(long(triangles)) + " triangles at " +
                     std::to_string(f.width) + "x" + std::to_string(f.height) +
                     " is too much for the brute-force reference"};
    }
    Image8 img;
    img.width = f.width;
    img.height = f.height;
    img.channels = 4;
    img.pixels.resize(std::size_t(f.width) * f.height * 4);
    const glm::dmat4 inv = glm::inverse(f.camera.projection * f.camera.view);
    const glm::dvec3 eye = glm::dvec3(glm::inverse(f.camera.view)[3]);
    if (desc.hit_items) {
        desc.hit_items->assign(std::size_t(f.width) * f.height, -1);
    }
    for (int y = 0; y < f.height; ++y) {
        for (int x = 0; x < f.width; ++x) {
            const detail::Ray ray = detail::pixel_ray(inv, x, y, f.width, f.height);
            const glm::dvec3 o = ray.origin, d = ray.direction;
            const Hit found = closest_hit(world, o, d);
            const WorldMesh* hit = found.mesh;
            const std::uint32_t tri = found.tri;
            const double hb1 = found.b1, hb2 = found.b2, best = found.dist;
            glm::dvec3 col(f.clear_color);
            if (hit && desc.hit_items) {
                (*desc.hit_items)[std::size_t(y) * f.width + x] = std::int32_t(found.item);
            }
            if (hit) {
                const auto& idx = hit->mesh->indices;
                const std::uint32_t i0 = idx[tri], i1 = idx[tri + 1], i2 = idx[tri + 2];
                const double b0 = 1.0 - hb1 - hb2;
                const glm::dvec3 p = o + d * best;
                glm::dvec3 ng =
                    glm::normalize(glm::cross(hit->p[i1] - hit->p[i0], hit->p[i2] - hit->p[i0]));
                if (hit->mirrored) {
                    ng = -ng;
                }
                glm::dvec3 n =
                    glm::normalize(b0 * hit->n[i0] + hb1 * hit->n[i1] + hb2 * hit->n[i2]);
                const MaterialDesc& m = *hit->material;
                const bool uvs = hit->mesh->uvs.size() == hit->mesh->positions.size();
                glm::dvec2 uv(0.0);
                if (uvs) {
                    uv = b0 * glm::dvec2(hit->mesh->uvs[i0]) +
                         hb1 * glm::dvec2(hit->mesh->uvs[i1]) +
                         hb2 * glm::dvec2(hit->mesh->uvs[i2]);
                }
                if (m.normal_map && uvs) {
                    glm::dvec3 t = b0 * hit->t[i0] + hb1 * hit->t[i1] + hb2 * hit->t[i2];
                    t = t - n * glm::dot(n, t);
                    if (glm::length(t) > 0.0) {
                        t = glm::normalize(t);
                        const double w = hit->w[i0] < 0.0 ? -1.0 : 1.0;
                        const glm::dvec3 bt = glm::cross(n, t) * w;
                        const glm::dvec3 c = glm::dvec3(sample_bilinear(*m.normal_map, uv)) * 255.0;
                        glm::dvec3 tn = glm::max((c - 128.0) / 127.0, glm::dvec3(-1.0));
                        tn.x *= m.normal_scale;
                        tn.y *= m.normal_scale;
                        if (glm::length(tn) > 1e-6) {
                            tn = glm::normalize(tn);
                            n = glm::normalize(t * tn.x + bt * tn.y + n * tn.z);
                        }
                    }
                }
                if (m.double_sided && glm::dot(ng, eye - p) < 0.0) {
                    n = -n;
                    ng = -ng;
                }
                const MaterialSample ms = sample_material(m, uv, uvs);
                col = ms.emissive + glm::dvec3(f.ambient) * ms.kd * ms.ao;
                for (std::uint32_t j : hit->lights) {
                    if (j >= f.lights.size()) {
                        continue;
                    }
                    const LightDesc& l = f.lights[j];
                    const glm::dvec3 to_light =
                        l.kind == LightKind::Point ? l.position - p : l.direction;
                    const LightingTerms lt = blinn_phong(n, ng, to_light, eye - p, ms.m);
                    const glm::dvec3 lc =
                        glm::dvec3(l.color) * double(l.intensity) * spot_attenuation(l, to_light);
                    if (desc.diffuse && m.diffuse_enabled) {
                        col += lt.diffuse * ms.kd * lc;
                    }
                    if (desc.specular && m.specular_enabled) {
                        col += lt.specular * ms.ks * lc;
                    }
                }
            }
            detail::store_rgb(img, x, y, col);
        }
    }
    return img;
}

std::optional<PickResult> pick_item(
    const FrameDesc& f, const std::function<const PreparedMesh*(MeshHandle)>& meshes,
    const std::function<const MaterialDesc*(MaterialHandle)>& materials, double x, double y) {
    if (f.width <= 0 || f.height <= 0 || x < 0.0 || y < 0.0 || x >= f.width || y >= f.height) {
        return std::nullopt;
    }
    double triangles = 0;
    const std::vector<WorldMesh> world = build_world(f, meshes, materials, triangles);
    const detail::Ray ray = detail::pixel_ray(glm::inverse(f.camera.projection * f.camera.view),
                                              int(x), int(y), f.width, f.height);
    const Hit h = closest_hit(world, ray.origin, ray.direction);
    if (!h.mesh) {
        return std::nullopt;
    }
    return PickResult{h.item, f.items[h.item].material, h.dist};
}

}  // namespace tangent
