// The gouraud tier: GL 1.1 fixed-function per-vertex lighting. One pass (and the ambient and
// environment passes where the frame has them); no normal map, no CPU light vectors, no GL
// objects of its own.
#include "environment_passes.hpp"
#include "tier_module.hpp"

#include <tangent/lighting.hpp>
#include <tangent/pbr.hpp>

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>

namespace tangent {
namespace {

constexpr int kMaxLights = 8;  // GL_LIGHT0..7
const glm::vec4 kBlack(0, 0, 0, 1);

// A spot in fixed function: GL_SPOT_CUTOFF at the outer cone and a GL_SPOT_EXPONENT e chosen so
// that cos^e matches glTF's smooth falloff halfway between the inner and outer angles (README:
// fixed function has no inner cone, so the edge is softer inside and harder at the cutoff).
void set_spot(GLenum light, const LightDesc& l, const glm::dmat4& view) {
    if (!l.spot) {
        glLightf(light, GL_SPOT_CUTOFF, 180.0f);
        glLightf(light, GL_SPOT_EXPONENT, 0.0f);
        return;
    }
    const glm::vec3 axis(glm::dvec3(view * glm::dvec4(-l.direction, 0.0)));
    glLightfv(light, GL_SPOT_DIRECTION, glm::value_ptr(axis));
    glLightf(light, GL_SPOT_CUTOFF, float(glm::degrees(std::min(l.spot->outer, 1.5707963))));
    const double mid = 0.5 * (l.spot->inner + l.spot->outer);
    const glm::dvec2 so = spot_scale_offset(*l.spot);
    const double a = std::clamp(std::cos(mid) * so.x + so.y, 0.0, 1.0);
    const double target = std::max(a * a, 1e-4), c = std::cos(mid);
    const double e = c > 0.0 && c < 1.0 ? std::log(target) / std::log(c) : 0.0;
    glLightf(light, GL_SPOT_EXPONENT, float(std::clamp(e, 0.0, 128.0)));
}

// Light positions are given in eye space, computed in double.
// With COLOR_0 the material's diffuse follows the vertex colour (GL_COLOR_MATERIAL), so the
// material's diffuse colour moves into each light's: `kd_scale`.
void set_lights(TierContext& ctx, const TierItem& t, glm::vec3 kd_scale) {
    glPushMatrix();
    glLoadIdentity();
    const auto& lights = t.item.lights;
    const int n = std::min<int>(int(lights.size()), kMaxLights);
    if (int(lights.size()) > kMaxLights) {
        ctx.note("gouraud: " + std::to_string(lights.size()) +
                 " lights, only the first 8 are used");
    }
    for (int i = 0; i < kMaxLights; ++i) {
        const GLenum light = GLenum(GL_LIGHT0 + i);
        if (i >= n) {
            glDisable(light);
            continue;
        }
        const LightDesc& l = t.frame.lights[lights[i]];
        const glm::dmat4& view = t.frame.camera.view;
        const glm::vec4 p(l.kind == LightKind::Point ? view * glm::dvec4(l.position, 1.0)
                                                     : view * glm::dvec4(l.direction, 0.0));
        const glm::vec4 c(l.color * l.intensity, 1.0f);
        const glm::vec4 cd(glm::vec3(c) * kd_scale, 1.0f);
        glEnable(light);
        glLightfv(light, GL_POSITION, glm::value_ptr(p));
        glLightfv(light, GL_AMBIENT, glm::value_ptr(kBlack));
        glLightfv(light, GL_DIFFUSE, glm::value_ptr(t.diffuse ? cd : kBlack));
        glLightfv(light, GL_SPECULAR, glm::value_ptr(t.specular ? c : kBlack));
        set_spot(light, l, view);
        glLightf(light, GL_CONSTANT_ATTENUATION, 1.0f);
        glLightf(light, GL_LINEAR_ATTENUATION, 0.0f);
        glLightf(light, GL_QUADRATIC_ATTENUATION, 0.0f);
    }
    glPopMatrix();
}

// The mesh's COLOR_0 as the primary colour (on) or not (off); nothing without one.
void vertex_colours(const MeshArrays& a, bool on) {
    if (!a.colors) {
        return;
    }
    if (on) {
        glEnableClientState(GL_COLOR_ARRAY);
        glColorPointer(4, GL_FLOAT, 0, a.colors);
    } else {
        glDisableClientState(GL_COLOR_ARRAY);
    }
}

// An occlusion map on another texture-coordinate set than the ambient bake (pbr.hpp), on unit 1
// with its own set (`on`), or off again. False where it is not apart or there is no unit 1 (GL
// 1.1: the ambient term is then drawn without it, said once).
bool occlusion_apart(TierContext& ctx, const TierItem& t, bool on) {
    const MaterialDesc& d = t.desc;
    if (!ambient_bake_split(d).occlusion_apart || !t.arrays.uvs) {
        return false;
    }
    if (!ctx.active->has(Feature::Multitexture)) {
        ctx.note("material '" + d.name +
                 "': gouraud without multitexture draws its ambient term without the occlusion "
                 "map on TEXCOORD_" +
                 std::to_string(d.occlusion_uv.texcoord));
        return false;
    }
    if (!on) {
        ctx.texture_unit_off(1, t.arrays);
        return true;
    }
    ctx.active_texture(1);  // the map's upload binds on unit 1, not on the ambient map's unit 0
    ctx.texture_unit_on(1, ctx.ao_factor_map(t.gl, d), t.arrays, d.occlusion_uv);
    ctx.active_texture(0);
    ctx.client_active_texture(0);
    return true;
}

// The ambient-and-emissive term as a second pass where the material has one: its baked map,
// added where the lit pass drew.
int ambient_pass(TierContext& ctx, const TierItem& t) {
    const GLuint map = ctx.ambient_map(t.gl, t.desc, t.frame.ambient);
    if (!map) {
        return 0;
    }
    const MeshArrays& a = t.arrays;
    const TextureMapping mapping = ambient_emissive_mapping(t.desc);
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, map);
    // BLEND: weighted by the coverage (the map's alpha x the material's), added to what the lit
    // pass blended; otherwise added as it is.
    const bool blend = t.desc.alpha_mode == AlphaMode::Blend;
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, blend || a.colors ? GL_MODULATE : GL_REPLACE);
    glColor4f(1.0f, 1.0f, 1.0f, blend ? t.desc.alpha : 1.0f);
    // COLOR_0 multiplies the whole pass (its emissive part too: an approximation, README).
    vertex_colours(a, true);
    if (a.uvs) {
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(2, GL_FLOAT, 0, a.texcoords(mapping.texcoord));
        ctx.texture_matrix(0, &mapping);
    }
    ctx.state.blend(blend ? GL_SRC_ALPHA : GL_ONE, GL_ONE);
    ctx.state.depth(GL_EQUAL, false);
    const bool ao_unit = occlusion_apart(ctx, t, true);
    ctx.draw_triangles(a, a.client_bytes(false, a.uvs != nullptr, false, ao_unit, true));
    if (ao_unit) {
        occlusion_apart(ctx, t, false);
    }
    vertex_colours(a, false);
    if (a.uvs) {
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glDisable(GL_TEXTURE_2D);
    glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
    ctx.reset_texture_matrices();
    return 1;
}

// The emissive apart from the ambient bake (pbr.hpp: a map on the other texture-coordinate set,
// or any emissive where the occlusion is apart): its own pass, the map (where there is one) x the
// emissive colour (BLEND: by the material's alpha), added.
int emissive_pass(TierContext& ctx, const TierItem& t) {
    const MaterialDesc& d = t.desc;
    if (!has_emissive_pass(d)) {
        return 0;
    }
    const MeshArrays& a = t.arrays;
    const GLuint map = a.uvs ? ctx.emissive_map(t.gl, d) : 0;
    if (map) {
        ctx.texture_unit_on(0, map, a, d.emissive_uv);
    }
    const bool blend = d.alpha_mode == AlphaMode::Blend;
    glColor4f(d.emissive.r, d.emissive.g, d.emissive.b, blend ? d.alpha : 1.0f);
    ctx.state.blend(blend ? GL_SRC_ALPHA : GL_ONE, GL_ONE);
    ctx.state.depth(GL_EQUAL, false);
    ctx.draw_triangles(a, a.client_bytes(false, false, false, map != 0));
    if (map) {
        ctx.texture_unit_off(0, a);
    }
    glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
    return 1;
}

void set_material(TierContext& ctx, const TierItem& t) {
    const MaterialDesc& d = t.desc;
    const GLenum face = d.double_sided ? GL_FRONT_AND_BACK : GL_FRONT;
    glMaterialfv(face, GL_AMBIENT, glm::value_ptr(kBlack));
    glMaterialfv(face, GL_EMISSION, glm::value_ptr(kBlack));
    glMaterialfv(face, GL_DIFFUSE, glm::value_ptr(glm::vec4(d.diffuse, d.alpha)));
    // A specular map cannot modulate per-vertex highlights: its mean colour does (README).
    const glm::vec3 ks = d.specular * ctx.mean_specular(t.gl, d);
    glMaterialfv(face, GL_SPECULAR, glm::value_ptr(t.specular ? glm::vec4(ks, 1.0f) : kBlack));
    float shininess = float(sanitize_shininess(d.shininess));
    if (shininess > 128.0f) {
        ctx.note("material '" + d.name + "': GL_SHININESS " +
                 std::to_string(int(std::lround(shininess))) +
                 " clamped to 128 on the gouraud tier");
        shininess = 128.0f;
    }
    glMaterialf(face, GL_SHININESS, shininess);
}

class GouraudTier final : public TierModule {
  public:
    TierDrawn draw(TierContext& ctx, const TierItem& t) override {
        ctx.fixed_function_colour_notes(t.desc);
        glEnable(GL_LIGHTING);
        glEnable(GL_NORMALIZE);  // the modelview may scale
        glShadeModel(GL_SMOOTH);
        glLightModelfv(GL_LIGHT_MODEL_AMBIENT, glm::value_ptr(kBlack));
        glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
        glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, t.desc.double_sided ? GL_TRUE : GL_FALSE);
        if (ctx.active->has(Feature::SeparateSpecular)) {
            // Specular after the texture, so the diffuse texture does not tint highlights.
            glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR);
        }
        const MeshArrays& a = t.arrays;
        set_lights(ctx, t, a.colors ? t.desc.diffuse : glm::vec3(1.0f));
        set_material(ctx, t);
        ctx.bind_array_buffer(a.vertex_buffer);
        glEnableClientState(GL_NORMAL_ARRAY);
        glNormalPointer(GL_FLOAT, 0, a.normals);
        if (a.colors) {  // COLOR_0 as the material's diffuse (and alpha), per vertex
            glColorMaterial(t.desc.double_sided ? GL_FRONT_AND_BACK : GL_FRONT, GL_DIFFUSE);
            glEnable(GL_COLOR_MATERIAL);
            vertex_colours(a, true);
        }
        // kd: the diffuse map (ao weights only the ambient pass, tangent/pbr.hpp).
        const bool coverage = t.desc.alpha_mode != AlphaMode::Opaque;
        const GLuint diffuse =
            (t.diffuse || coverage) && a.uvs ? ctx.diffuse_texture(t.gl, t.desc) : 0;
        const bool textured = diffuse != 0;
        if (textured) {
            glEnable(GL_TEXTURE_2D);
            glBindTexture(GL_TEXTURE_2D, diffuse);
            glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
            glEnableClientState(GL_TEXTURE_COORD_ARRAY);
            glTexCoordPointer(2, GL_FLOAT, 0, a.texcoords(t.desc.diffuse_uv.texcoord));
            ctx.texture_matrix(0, &t.desc.diffuse_uv);
        }
        // MASK: the lit fragment's alpha is the material's x the texture's (GL_MODULATE).
        const bool mask = t.desc.alpha_mode == AlphaMode::Mask;
        if (mask) {
            glEnable(GL_ALPHA_TEST);
            glAlphaFunc(GL_GEQUAL, t.desc.alpha_cutoff);
        }
        // BLEND: the lit colour over what is behind by its alpha (the material's diffuse alpha x
        // the texture's, GL_MODULATE); the framebuffer's alpha is put back at the frame's end.
        if (t.desc.alpha_mode == AlphaMode::Blend) {
            ctx.state.blend(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
            ctx.alpha_scratch = true;
        }
        ctx.draw_triangles(a, a.client_bytes(true, textured, false, false, true));
        if (a.colors) {
            vertex_colours(a, false);
            glDisable(GL_COLOR_MATERIAL);
            glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
        }
        if (mask) {
            glDisable(GL_ALPHA_TEST);
        }
        if (textured) {
            glDisableClientState(GL_TEXTURE_COORD_ARRAY);
            glDisable(GL_TEXTURE_2D);
            ctx.reset_texture_matrices();
        }
        glDisableClientState(GL_NORMAL_ARRAY);
        glDisable(GL_LIGHTING);
        glDisable(GL_NORMALIZE);
        const int n = 1 + ambient_pass(ctx, t) + emissive_pass(ctx, t);
        // The environment per side: the back faces' with the normals negated.
        return {n + each_side(t.desc, [&](bool back) { return environment_.draw(ctx, t, back); }),
                {}};
    }

    Renderer::GlObjects held() const override { return {}; }
    std::size_t held_bytes() const override { return environment_.held_bytes(); }
    void end_frame(TierContext& ctx, int keep_frames) override {
        environment_.end_frame(ctx.frame, keep_frames);
    }
    void forget_mesh(TierContext&, std::uint64_t mesh_id) override {
        environment_.forget_mesh(mesh_id);
    }
    void release(TierContext&) override { environment_.release(); }
    bool uses_normal_map() const override { return false; }

  private:
    EnvironmentPasses environment_;
};

}  // namespace

std::unique_ptr<TierModule> make_gouraud_tier() {
    return std::make_unique<GouraudTier>();
}

}  // namespace tangent
