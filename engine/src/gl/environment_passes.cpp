#include "environment_passes.hpp"

#include "core/environment_vertices.hpp"

#include <tangent/lighting.hpp>
#include <tangent/pbr.hpp>

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

namespace tangent {

namespace {

std::uint64_t item_hash(std::uint64_t mesh_key, const glm::dmat4& model, bool back) {
    std::uint64_t h = (mesh_key * 2 + (back ? 1 : 0)) * 0x9E3779B97F4A7C15ull;
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            h = (h ^ std::bit_cast<std::uint64_t>(model[c][r])) * 0x100000001B3ull;
        }
    }
    return h;
}

// GL_RGB_SCALE for an intensity: the smallest of 1, 2 and 4 that brings it to 1 or under.
float rgb_scale(float intensity) {
    return intensity <= 1.0f ? 1.0f : intensity <= 2.0f ? 2.0f : 4.0f;
}

// The cube map's level for a Blinn-Phong exponent: as perpixel's shader picks it.
float reflection_level(const FrameEnvironment& env, double shininess) {
    const double m = std::max(sanitize_shininess(shininess), 1e-3);
    return std::clamp(float(std::log2(4096.0 / m) * 0.5), 0.0f, env.last_level);
}

// Whether the environment's diffuse pass reads the kd x ao bake: an occlusion map on the bake's
// own texture-coordinate set (pbr.hpp's ambient_bake_split).
bool baked_kd_ao(const MaterialDesc& d) {
    return d.occlusion_texture && !ambient_bake_split(d).occlusion_apart;
}

// BLEND: the reflection weighted by the diffuse map's alpha too (the coverage), on unit 1: RGB
// passed on, alpha x the map's (`on`), or off again. False where there is nothing to weigh by or
// no unit and combiner to do it with.
bool coverage_unit(TierContext& ctx, const TierItem& t, bool on) {
    const MaterialDesc& d = t.desc;
    const MeshArrays& a = t.arrays;
    if (d.alpha_mode != AlphaMode::Blend || !d.diffuse_texture || !a.uvs ||
        !ctx.active->has(Feature::Multitexture) || !ctx.active->has(Feature::TextureEnvCombine)) {
        return false;
    }
    if (!on) {
        ctx.texture_unit_off(1, a);
        return true;
    }
    ctx.texture_unit_on(1, ctx.diffuse_texture(t.gl, d), a, d.diffuse_uv);
    combine_rgb(ctx, GL_REPLACE, GL_PREVIOUS, GL_PREVIOUS);
    combine_alpha(ctx, GL_MODULATE, GL_PREVIOUS, GL_TEXTURE);
    ctx.active_texture(0);
    ctx.client_active_texture(0);
    return true;
}

void colour_array(TierContext& ctx, const std::vector<glm::vec4>& c) {
    ctx.bind_array_buffer(0);
    glEnableClientState(GL_COLOR_ARRAY);
    glColorPointer(4, GL_FLOAT, 0, c.data());
}

}  // namespace

const EnvironmentPasses::Colours& EnvironmentPasses::colours(TierContext& ctx, const TierItem& t,
                                                             const Key& key) {
    Colours& c = items_[item_hash(key.mesh_key, key.model, key.back)];
    c.last_frame = ctx.frame;
    if (c.key == key && !c.diffuse.empty()) {
        return c;
    }
    c.key = key;
    const FrameEnvironment& env = *ctx.environment;
    ShIrradiance sh;
    sh.coefficients = env.sh;
    const Mesh& mesh = *t.item.mesh;
    VertexEnvironmentInputs in{mesh, t.item.frame, t.item.model, t.eye_world, sh, env.from_world};
    in.side = key.back ? -1.0f : 1.0f;
    std::vector<glm::vec4> seen;
    environment_at_vertices(in, seen);
    std::vector<glm::vec4> along_r;
    if (key.ambient_specular) {
        ambient_specular_at_vertices(in, along_r);
    }
    const std::size_t n = seen.size();
    const bool coloured = mesh.colors.size() == n;
    const float scale = key.scaled ? rgb_scale(env.intensity) : 1.0f;
    c.diffuse.resize(n);
    c.reflect.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec4 vc = coloured ? mesh.colors[i] : glm::vec4(1.0f);
        const float w = seen[i].a;
        const glm::vec3 f = key.ks + (glm::vec3(1.0f) - key.ks) * w;
        c.diffuse[i] = glm::vec4(key.kd * glm::vec3(seen[i]) * glm::vec3(vc), key.alpha * vc.a);
        const glm::vec3 r =
            key.ambient_specular ? f * glm::vec3(along_r[i]) : f * (env.intensity / scale);
        c.reflect[i] = glm::vec4(r, key.alpha * vc.a);
    }
    ctx.stats->environment_vertices += n;
    return c;
}

int EnvironmentPasses::draw(TierContext& ctx, const TierItem& t, bool back) {
    if (!ctx.environment || (!t.diffuse && !t.specular)) {
        return 0;
    }
    const MaterialDesc& d = t.desc;
    const glm::vec3 ks = d.specular * ctx.mean_specular(t.gl, d);
    const bool reflect = t.specular && std::max({ks.r, ks.g, ks.b}) >= kMinReflectionKs;
    // A black kd (a metal: kd = diffuse x the map) has no diffuse part to draw.
    const bool diffuse = t.diffuse && std::max({d.diffuse.r, d.diffuse.g, d.diffuse.b}) > 0.0f;
    if (!diffuse && !reflect) {
        return 0;
    }
    const bool cube = ctx.active->has(Feature::TextureCubeMap);
    if (reflect && !cube) {
        ctx.note("environment: no cube maps (" +
                 ctx.active->why_missing[std::size_t(Feature::TextureCubeMap)] +
                 "): reflections drawn as the ambient specular term F(ks) E(r), per vertex");
    }
    Key key;
    key.mesh_key = t.item.mesh_key;
    key.model = t.item.model;
    key.eye = t.eye_world;
    key.texture = ctx.environment->texture;
    key.sh = ctx.environment->sh;
    key.from_world = ctx.environment->from_world;
    key.kd = baked_kd_ao(d) ? glm::vec3(1.0f) : d.diffuse;  // the bake holds kd itself
    key.ks = ks;
    key.alpha = d.alpha_mode == AlphaMode::Blend ? std::clamp(d.alpha, 0.0f, 1.0f) : 1.0f;
    key.ambient_specular = !cube;
    key.back = back;
    key.scaled = ctx.active->has(Feature::TextureEnvCombine);
    const Colours& c = colours(ctx, t, key);
    ctx.active_texture(0);
    ctx.client_active_texture(0);
    ctx.state.blend(d.alpha_mode == AlphaMode::Blend ? GL_SRC_ALPHA : GL_ONE, GL_ONE);
    ctx.state.depth(GL_EQUAL, false);
    ctx.state.color_mask(true, false);
    int n = 0;
    if (diffuse) {
        n += diffuse_pass(ctx, t, c);
    }
    if (reflect) {
        n += reflection_pass(ctx, t, c, cube);
    }
    glDisableClientState(GL_COLOR_ARRAY);
    glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
    ctx.stats->environment_passes += std::size_t(n);
    if (!back) {
        ++ctx.stats->environment_items;  // a double-sided item once, for both sides
    }
    return n;
}

int EnvironmentPasses::diffuse_pass(TierContext& ctx, const TierItem& t, const Colours& c) {
    const MaterialDesc& d = t.desc;
    const MeshArrays& a = t.arrays;
    colour_array(ctx, c.diffuse);
    // kd: the diffuse map, or with an occlusion map the kd x ao bake (1x1 for constants); an
    // occlusion map on the other texture-coordinate set on unit 1 instead.
    const bool baked = baked_kd_ao(d);
    const GLuint map = baked   ? ctx.environment_map(t.gl, d)
                       : a.uvs ? ctx.diffuse_texture(t.gl, d)
                               : 0;
    const TextureMapping mapping = baked ? ambient_emissive_mapping(d, false) : d.diffuse_uv;
    const GLuint ao =
        !baked && d.occlusion_texture && a.uvs && ctx.active->has(Feature::Multitexture)
            ? ctx.ao_factor_map(t.gl, d)
            : 0;
    if (ao) {
        ctx.texture_unit_on(1, ao, a, d.occlusion_uv);
        ctx.active_texture(0);
        ctx.client_active_texture(0);
    }
    if (map) {
        ctx.texture_unit_on(0, map, a, mapping);
    }
    const std::size_t colours = a.in_buffers() ? 0 : a.vertex_count * 4 * sizeof(float);
    ctx.draw_triangles(a, a.client_bytes(false, map && a.uvs, false, ao != 0) + colours);
    if (ao) {
        ctx.texture_unit_off(1, a);
    }
    if (map) {
        ctx.texture_unit_off(0, a);
    }
    return 1;
}

int EnvironmentPasses::reflection_pass(TierContext& ctx, const TierItem& t, const Colours& c,
                                       bool cube) {
    const MeshArrays& a = t.arrays;
    const FrameEnvironment& env = *ctx.environment;
    colour_array(ctx, c.reflect);
    if (!cube) {  // the ambient specular term: the colours alone
        ctx.draw_triangles(a, a.client_bytes(false, false, false) +
                                  (a.in_buffers() ? 0 : a.vertex_count * 4 * sizeof(float)));
        return 1;
    }
    ctx.count(Feature::TextureCubeMap);
    glEnable(GL_TEXTURE_CUBE_MAP);
    glBindTexture(GL_TEXTURE_CUBE_MAP, env.texture);
    const bool lod = ctx.active->has(Feature::TextureLod);
    if (lod) {
        const float level = reflection_level(env, t.desc.shininess);
        ctx.count(Feature::TextureLod);
        glTexParameterf(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_LOD, level);
        glTexParameterf(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LOD, level);
    } else {
        ctx.note("environment: no texture LOD clamp (" +
                 ctx.active->why_missing[std::size_t(Feature::TextureLod)] +
                 "): reflections at the level GL picks, not the material's");
    }
    for (GLenum coord : {GL_S, GL_T, GL_R}) {
        glTexGeni(coord, GL_TEXTURE_GEN_MODE, GL_REFLECTION_MAP);
    }
    glEnable(GL_TEXTURE_GEN_S);
    glEnable(GL_TEXTURE_GEN_T);
    glEnable(GL_TEXTURE_GEN_R);
    // Texgen's r is in eye space: back to world, then into the environment's frame.
    const glm::mat3 eye_to_env =
        env.from_world * glm::mat3(glm::transpose(glm::dmat3(t.frame.camera.view)));
    glMatrixMode(GL_TEXTURE);
    glLoadMatrixf(glm::value_ptr(glm::mat4(eye_to_env)));
    glMatrixMode(GL_MODELVIEW);
    ctx.bind_array_buffer(a.vertex_buffer);
    glEnableClientState(GL_NORMAL_ARRAY);
    glNormalPointer(GL_FLOAT, 0, a.normals);
    glEnable(GL_NORMALIZE);
    const float scale = rgb_scale(env.intensity);
    const bool scaled = scale > 1.0f && c.key.scaled;
    if (scaled) {
        combine_rgb(ctx, GL_MODULATE, GL_TEXTURE, GL_PRIMARY_COLOR);
        glTexEnvf(GL_TEXTURE_ENV, GL_RGB_SCALE, scale);
        combine_alpha(ctx, GL_REPLACE, GL_PRIMARY_COLOR, GL_PRIMARY_COLOR);
    } else {
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    }
    const bool coverage = coverage_unit(ctx, t, true);
    const std::size_t client = a.in_buffers() ? 0 : a.vertex_count * 4 * sizeof(float);
    ctx.draw_triangles(a, a.client_bytes(true, coverage, false) + client);
    if (coverage) {
        coverage_unit(ctx, t, false);
    }
    if (scaled) {
        glTexEnvf(GL_TEXTURE_ENV, GL_RGB_SCALE, 1.0f);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    }
    glDisable(GL_NORMALIZE);
    glDisableClientState(GL_NORMAL_ARRAY);
    glMatrixMode(GL_TEXTURE);
    glLoadIdentity();
    glMatrixMode(GL_MODELVIEW);
    glDisable(GL_TEXTURE_GEN_S);
    glDisable(GL_TEXTURE_GEN_T);
    glDisable(GL_TEXTURE_GEN_R);
    if (lod) {
        glTexParameterf(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_LOD, -1000.0f);
        glTexParameterf(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LOD, 1000.0f);
    }
    glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
    glDisable(GL_TEXTURE_CUBE_MAP);
    return 1;
}

void EnvironmentPasses::end_frame(std::uint64_t frame, int keep_frames) {
    std::erase_if(items_, [&](const auto& e) {
        return frame - e.second.last_frame > std::uint64_t(std::max(keep_frames, 0));
    });
}

std::size_t EnvironmentPasses::held_bytes() const {
    std::size_t b = 0;
    for (const auto& [h, c] : items_) {
        b += (c.diffuse.capacity() + c.reflect.capacity()) * sizeof(glm::vec4);
    }
    return b;
}

}  // namespace tangent
