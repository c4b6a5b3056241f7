#include <tangent/frame_reference.hpp>
#include <tangent/lighting.hpp>
#include <tangent/pbr.hpp>
#include <tangent/texture_math.hpp>
#include <tangent/transform.hpp>

#include "reference_common.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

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

// Whether the ray o + t d (inv_d = 1 / d) meets the box [lo, hi] for some t in [0, tmax].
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
// BLEND surfaces one ray composites at most (beyond them what is left shows black).
constexpr int kMaxLayers = 16;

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

// The texture coordinates at barycentrics (b0, b1, b2) of the triangle (i0, i1, i2).
SurfaceUv surface_uv(const Mesh& mesh, std::uint32_t i0, std::uint32_t i1, std::uint32_t i2,
                     double b0, double b1, double b2) {
    SurfaceUv at;
    auto lerp = [&](const std::vector<glm::vec2>& uv) {
        return b0 * glm::dvec2(uv[i0]) + b1 * glm::dvec2(uv[i1]) + b2 * glm::dvec2(uv[i2]);
    };
    at.has0 = mesh.uvs.size() == mesh.positions.size() && !mesh.uvs.empty();
    at.has1 = mesh.uvs1.size() == mesh.positions.size() && !mesh.uvs1.empty();
    if (at.has0) {
        at.uv0 = lerp(mesh.uvs);
    }
    if (at.has1) {
        at.uv1 = lerp(mesh.uvs1);
    }
    if (mesh.colors.size() == mesh.positions.size() && !mesh.colors.empty()) {
        at.color = b0 * glm::dvec4(mesh.colors[i0]) + b1 * glm::dvec4(mesh.colors[i1]) +
                   b2 * glm::dvec4(mesh.colors[i2]);
    }
    return at;
}

// alpha x the diffuse texture's alpha x COLOR_0's: MASK's test and BLEND's weight.
double coverage_at(const MaterialDesc& m, const SurfaceUv& at) {
    double a = std::clamp(double(m.alpha), 0.0, 1.0) * at.color.a;
    if (m.diffuse_texture && at.has0) {
        a *= sample_texture(*m.diffuse_texture, m.diffuse_uv, at.of(m.diffuse_uv)).a;
    }
    return a;
}

// MASK: whether the hit on triangle `t` at barycentrics (b1, b2) is drawn, as the tiers test it:
// alpha x the diffuse texture's alpha >= the cutoff. Rays pass through what is not.
bool covered(const WorldMesh& w, std::uint32_t t, double b1, double b2) {
    const MaterialDesc& m = *w.material;
    if (m.alpha_mode != AlphaMode::Mask) {
        return true;
    }
    const auto& idx = w.mesh->indices;
    const SurfaceUv at = surface_uv(*w.mesh, idx[t], idx[t + 1], idx[t + 2], 1.0 - b1 - b2, b1, b2);
    return coverage_at(m, at) >= m.alpha_cutoff;
}

// The ray o + t d against triangle `t` of `w` (Moller-Trumbore, doubles): whether it hits a face
// the material draws (back faces, as GL winds them, culled unless double-sided; a MASK texel below
// the cutoff let through) beyond `beyond` and nearer than `nearest`, with the hit in `h`.
// `slack` widens the triangle's barycentric bounds (the hit clamped back into it): Embree's
// single-precision test is watertight along shared edges, this one in doubles need not agree on
// which side of the edge a ray passes, and rejecting both would let the ray through the mesh.
bool hit_triangle(const WorldMesh& w, std::uint32_t t, glm::dvec3 o, glm::dvec3 d, double beyond,
                  double nearest, Hit& h, double slack = 0.0) {
    const auto& idx = w.mesh->indices;
    const glm::dvec3 &p0 = w.p[idx[t]], &p1 = w.p[idx[t + 1]], &p2 = w.p[idx[t + 2]];
    const glm::dvec3 e1 = p1 - p0, e2 = p2 - p0;
    const glm::dvec3 pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-300) {
        return false;
    }
    const bool front = w.mirrored ? det < 0.0 : det > 0.0;
    if (!front && !w.material->double_sided) {
        return false;
    }
    const double id = 1.0 / det;
    const glm::dvec3 tv = o - p0;
    double b1 = glm::dot(tv, pv) * id;
    if (b1 < -slack || b1 > 1.0 + slack) {
        return false;
    }
    const glm::dvec3 qv = glm::cross(tv, e1);
    double b2 = glm::dot(d, qv) * id;
    if (b2 < -slack || b1 + b2 > 1.0 + slack) {
        return false;
    }
    if (slack > 0.0) {
        b1 = std::clamp(b1, 0.0, 1.0), b2 = std::clamp(b2, 0.0, 1.0 - b1);
    }
    const double dist = glm::dot(e2, qv) * id;
    if (!(dist > beyond + 1e-9 && dist < nearest && covered(w, t, b1, b2))) {
        return false;
    }
    h = {&w, w.item, t, b1, b2, dist};
    return true;
}

// The nearest hit along the ray by testing every triangle: the test oracle for Embree's
// (FrameReferenceDesc::brute_force). Hits at `beyond` or nearer are skipped (the layers already
// composited).
Hit closest_hit(const std::vector<WorldMesh>& world, glm::dvec3 o, glm::dvec3 d,
                double beyond = 0.0) {
    const glm::dvec3 inv_d(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
    Hit h;
    for (const WorldMesh& w : world) {
        if (!ray_box(o, inv_d, w.lo, w.hi, h.dist)) {
            continue;
        }
        for (std::uint32_t t = 0; t + 2 < w.mesh->indices.size(); t += 3) {
            hit_triangle(w, t, o, d, beyond, h.dist, h);
        }
    }
    return h;
}

// The same query through an Embree 3 BVH of the world (single precision), each candidate hit
// re-tested in doubles by hit_triangle in an intersection filter, so culling, MASK coverage and the
// returned hit are exactly the brute force's; only which of two triangles sharing an edge wins may
// differ.
class EmbreeWorld {
  public:
    explicit EmbreeWorld(const std::vector<WorldMesh>& world) {
        device_ = rtcNewDevice("threads=1");
        scene_ = rtcNewScene(device_);
        // Watertight: a ray through a shared edge hits one of its triangles (without it Embree
        // may miss both, and the ray sees through the mesh).
        rtcSetSceneFlags(scene_, RTC_SCENE_FLAG_ROBUST);
        for (std::size_t k = 0; k < world.size(); ++k) {
            add(world[k], unsigned(k));
        }
        rtcCommitScene(scene_);
    }
    ~EmbreeWorld() {
        rtcReleaseScene(scene_);
        rtcReleaseDevice(device_);
    }
    EmbreeWorld(const EmbreeWorld&) = delete;
    EmbreeWorld& operator=(const EmbreeWorld&) = delete;

    Hit closest(glm::dvec3 o, glm::dvec3 d, double beyond) const {
        Query q;
        q.o = o, q.d = d, q.beyond = beyond;
        rtcInitIntersectContext(&q.context);
        RTCRayHit& rh = q.ray_hit;
        rh.ray.org_x = float(o.x), rh.ray.org_y = float(o.y), rh.ray.org_z = float(o.z);
        rh.ray.dir_x = float(d.x), rh.ray.dir_y = float(d.y), rh.ray.dir_z = float(d.z);
        // A little short of `beyond` (single precision): the filter's double test decides.
        rh.ray.tnear = float(std::max(0.0, beyond - 1e-4 * (1.0 + beyond)));
        rh.ray.tfar = std::numeric_limits<float>::infinity();
        rh.ray.mask = ~0u, rh.ray.flags = 0, rh.ray.time = 0.0f;
        rh.hit.geomID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene_, &q.context, &rh);
        return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? Hit{} : q.best;
    }

  private:
    // The context comes first: the filter finds the query from it.
    struct Query {
        RTCIntersectContext context;
        RTCRayHit ray_hit;
        glm::dvec3 o{0.0}, d{0.0};
        double beyond = 0.0;
        Hit best;
    };

    void add(const WorldMesh& w, unsigned id) {
        RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        const std::size_t nv = w.p.size(), nt = w.mesh->indices.size() / 3;
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
            g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
        for (std::size_t i = 0; i < nv; ++i) {
            v[3 * i] = float(w.p[i].x), v[3 * i + 1] = float(w.p[i].y),
                  v[3 * i + 2] = float(w.p[i].z);
        }
        auto* tri = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
            g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), nt));
        std::copy_n(w.mesh->indices.data(), 3 * nt, tri);
        rtcSetGeometryUserData(g, const_cast<WorldMesh*>(&w));
        rtcSetGeometryIntersectFilterFunction(g, &EmbreeWorld::filter);
        rtcCommitGeometry(g);
        rtcAttachGeometryByID(scene_, g, id);
        rtcReleaseGeometry(g);
    }

    // Accepts Embree's candidate only where the double-precision test hits it nearer than the
    // best so far; the query keeps that hit.
    static void filter(const RTCFilterFunctionNArguments* args) {
        auto* q = reinterpret_cast<Query*>(args->context);
        const auto* w = static_cast<const WorldMesh*>(args->geometryUserPtr);
        const std::uint32_t t = 3 * RTCHitN_primID(args->hit, args->N, 0);
        Hit h;
        if (!hit_triangle(*w, t, q->o, q->d, q->beyond, q->best.dist, h, 1e-4)) {
            args->valid[0] = 0;
            return;
        }
        q->best = h;
    }

    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
};

// The environment's term at a surface of world normal n, seen along unit v (towards the eye):
// ao intensity (kd E(n) + F(ks) R(r, m)), directions turned into the environment's frame.
glm::dvec3 environment_at(const PreparedEnvironment& env, const FrameDesc& f, glm::dvec3 n,
                          glm::dvec3 v, const MaterialSample& ms, bool diffuse, bool specular) {
    const glm::mat3 into = environment_from_world(f.environment_rotation);
    const glm::vec3 ne = glm::normalize(into * glm::vec3(n)),
                    ve = glm::normalize(into * glm::vec3(v));
    glm::dvec3 col(0.0);
    if (diffuse) {
        col += ms.kd * glm::dvec3(env.irradiance.at(ne));
    }
    if (specular) {  // kd 0: the reflection alone
        col += glm::dvec3(
            environment_term(env, ne, ve, glm::vec3(0.0f), glm::vec3(ms.ks), float(ms.m)));
    }
    return col * ms.ao * double(f.environment_intensity);
}

// The colour of the surface at hit `found` of the ray o + t d, and its coverage (1 unless BLEND).
struct Shaded {
    glm::dvec3 colour{0.0};
    double coverage = 1.0;
};
Shaded shade(const FrameDesc& f, const FrameReferenceDesc& desc, const Hit& found, glm::dvec3 o,
             glm::dvec3 d, glm::dvec3 eye) {
    const WorldMesh* hit = found.mesh;
    const std::uint32_t tri = found.tri;
    const double hb1 = found.b1, hb2 = found.b2, best = found.dist;

    const auto& idx = hit->mesh->indices;
    const std::uint32_t i0 = idx[tri], i1 = idx[tri + 1], i2 = idx[tri + 2];
    const double b0 = 1.0 - hb1 - hb2;
    const glm::dvec3 p = o + d * best;
    glm::dvec3 ng = glm::normalize(glm::cross(hit->p[i1] - hit->p[i0], hit->p[i2] - hit->p[i0]));
    if (hit->mirrored) {
        ng = -ng;
    }
    glm::dvec3 n = glm::normalize(b0 * hit->n[i0] + hb1 * hit->n[i1] + hb2 * hit->n[i2]);
    const MaterialDesc& m = *hit->material;
    const SurfaceUv at = surface_uv(*hit->mesh, i0, i1, i2, b0, hb1, hb2);
    if (m.normal_map && at.has0) {
        glm::dvec3 t = b0 * hit->t[i0] + hb1 * hit->t[i1] + hb2 * hit->t[i2];
        t = t - n * glm::dot(n, t);
        if (glm::length(t) > 0.0) {
            t = glm::normalize(t);
            const double w = hit->w[i0] < 0.0 ? -1.0 : 1.0;
            const glm::dvec3 bt = glm::cross(n, t) * w;
            const glm::dvec3 c =
                glm::dvec3(sample_texture(*m.normal_map, m.normal_uv, at.of(m.normal_uv))) * 255.0;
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
    const MaterialSample ms = sample_material(m, at);
    glm::dvec3 col = ms.emissive + glm::dvec3(f.ambient) * ms.kd * ms.ao;
    if (desc.environment) {
        // The reflection as the renderer plans it: where the material has a specular term at all.
        col += environment_at(*desc.environment, f, n, glm::normalize(eye - p), ms,
                              desc.diffuse && m.diffuse_enabled,
                              desc.specular && material_needs(m).specular);
    }
    for (std::uint32_t j : hit->lights) {
        if (j >= f.lights.size()) {
            continue;
        }
        const LightDesc& l = f.lights[j];
        const glm::dvec3 to_light = l.kind == LightKind::Point ? l.position - p : l.direction;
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
    return {col, m.alpha_mode == AlphaMode::Blend ? coverage_at(m, at) : 1.0};
}

}  // namespace

Result<Image8> render_frame_reference(
    const FrameDesc& f, const std::function<const PreparedMesh*(MeshHandle)>& meshes,
    const std::function<const MaterialDesc*(MaterialHandle)>& materials,
    const FrameReferenceDesc& desc) {
    double triangles = 0;
    const std::vector<WorldMesh> world = build_world(f, meshes, materials, triangles);
    if (desc.brute_force && double(f.width) * f.height * triangles > desc.max_work) {
        return Error{"frame reference: " + std::to_string(long(triangles)) + " triangles at " +
                     std::to_string(f.width) + "x" + std::to_string(f.height) +
                     " is too much for the brute-force reference"};
    }
    const std::unique_ptr<EmbreeWorld> bvh =
        desc.brute_force ? nullptr : std::make_unique<EmbreeWorld>(world);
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
            // Front to back through BLEND surfaces: each adds coverage x its colour of what is
            // left, the rest shows what is behind (as the tiers' back-to-front blends do). Each
            // layer is clamped to [0, 1] first, as the framebuffer it is blended over holds it.
            glm::dvec3 col(0.0);
            double through = 1.0, beyond = 0.0;
            for (int layer = 0; layer < kMaxLayers && through > 0.0; ++layer) {
                const Hit found =
                    bvh ? bvh->closest(o, d, beyond) : closest_hit(world, o, d, beyond);
                if (!found.mesh) {
                    col += through * glm::dvec3(f.clear_color);
                    break;
                }
                if (layer == 0 && desc.hit_items) {
                    (*desc.hit_items)[std::size_t(y) * f.width + x] = std::int32_t(found.item);
                }
                const Shaded sh = shade(f, desc, found, o, d, eye);
                col += through * sh.coverage * glm::clamp(sh.colour, 0.0, 1.0);
                through *= 1.0 - sh.coverage;
                beyond = found.dist;
            }
            if (f.output == ColorEncoding::Srgb) {  // blended in linear light, then encoded
                col =
                    glm::dvec3(linear_to_srgb(col.x), linear_to_srgb(col.y), linear_to_srgb(col.z));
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
