// The gouraud tier: GL 1.1 fixed-function per-vertex lighting. One pass; no normal map, no CPU
// light vectors, no GL objects of its own.
#include "tier_module.hpp"

#include <tangent/lighting.hpp>

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>

namespace tangent {
namespace {

constexpr int kMaxLights = 8;  // GL_LIGHT0..7
const glm::vec4 kBlack(0, 0, 0, 1);

// Light positions are given in eye space, computed in double.
void set_lights(TierContext& ctx, const TierItem& t) {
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
        glEnable(light);
        glLightfv(light, GL_POSITION, glm::value_ptr(p));
        glLightfv(light, GL_AMBIENT, glm::value_ptr(kBlack));
        glLightfv(light, GL_DIFFUSE, glm::value_ptr(t.diffuse ? c : kBlack));
        glLightfv(light, GL_SPECULAR, glm::value_ptr(t.specular ? c : kBlack));
        glLightf(light, GL_CONSTANT_ATTENUATION, 1.0f);
        glLightf(light, GL_LINEAR_ATTENUATION, 0.0f);
        glLightf(light, GL_QUADRATIC_ATTENUATION, 0.0f);
    }
    glPopMatrix();
}

void set_material(TierContext& ctx, const TierItem& t) {
    const MaterialDesc& d = t.desc;
    const GLenum face = d.double_sided ? GL_FRONT_AND_BACK : GL_FRONT;
    glMaterialfv(face, GL_AMBIENT, glm::value_ptr(kBlack));
    glMaterialfv(face, GL_EMISSION, glm::value_ptr(kBlack));
    glMaterialfv(face, GL_DIFFUSE, glm::value_ptr(glm::vec4(d.diffuse, 1.0f)));
    glMaterialfv(face, GL_SPECULAR,
                 glm::value_ptr(t.specular ? glm::vec4(d.specular, 1.0f) : kBlack));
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
        set_lights(ctx, t);
        set_material(ctx, t);
        const MeshArrays& a = t.arrays;
        ctx.bind_array_buffer(a.vertex_buffer);
        glEnableClientState(GL_NORMAL_ARRAY);
        glNormalPointer(GL_FLOAT, 0, a.normals);
        const bool textured = t.diffuse && t.desc.diffuse_texture && a.uvs;
        if (textured) {
            glEnable(GL_TEXTURE_2D);
            glBindTexture(GL_TEXTURE_2D, ctx.diffuse_texture(t.gl, *t.desc.diffuse_texture));
            glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
            glEnableClientState(GL_TEXTURE_COORD_ARRAY);
            glTexCoordPointer(2, GL_FLOAT, 0, a.uvs);
        }
        ctx.draw_triangles(a, a.client_bytes(true, textured, false));
        if (textured) {
            glDisableClientState(GL_TEXTURE_COORD_ARRAY);
            glDisable(GL_TEXTURE_2D);
        }
        glDisableClientState(GL_NORMAL_ARRAY);
        glDisable(GL_LIGHTING);
        glDisable(GL_NORMALIZE);
        return {1, {}};
    }

    Renderer::GlObjects held() const override { return {}; }
    void release(TierContext&) override {}
    bool uses_normal_map() const override { return false; }
};

}  // namespace

std::unique_ptr<TierModule> make_gouraud_tier() {
    return std::make_unique<GouraudTier>();
}

}  // namespace tangent
