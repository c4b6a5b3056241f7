#include "budgets.hpp"
#include "headless_gl.hpp"

#include <tangent/platform.hpp>
#include <tangent/texture_math.hpp>
#include <tangent/three_spheres_draw.hpp>

#include <epoxy/gl.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <random>

using tangent::Tier;

namespace {

constexpr int kW = 320, kH = 180;

// The paper's scene in a 320x180 context.
struct Fixture : testutil::HeadlessGl {
    tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    Fixture() : HeadlessGl({kW, kH, true}) {}
};

using testutil::sphere_error;

}  // namespace

TEST(RendererGLTest, EveryTierMeetsItsBudgetAndBumpedErrorsAreOrdered) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    const tangent::Image8 ref = tangent::render_reference(fx.scene, kW, kH);
    double err[3][3] = {};  // [tier][sphere]
    for (Tier t : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        tangent::CapabilityMask m;
        m.technique = t;
        auto r = fx.renderer(m);
        const auto draw = tangent::add_three_spheres(*r, fx.scene);
        for (auto h : draw.materials) {
            ASSERT_EQ(r->material_tier(h)->tier, t);
        }
        r->render(tangent::three_sphere_frame(fx.scene, draw, kW, kH));
        const tangent::Image8 img = fx.ctx->read_pixels();
        EXPECT_TRUE(tangent::drain_gl_errors().empty()) << tangent::tier_name(t);
        for (int i = 0; i < 3; ++i) {
            err[int(t)][i] = sphere_error(fx.scene, img, ref, i);
            EXPECT_LT(err[int(t)][i],
                      budgets::for_material(std::string(tangent::tier_name(t)),
                                            fx.scene.spheres[i].name, fx.caps.max_texture_units))
                << tangent::tier_name(t) << " " << fx.scene.spheres[i].name;
        }
    }
    for (int i : {1, 2}) {  // the bumped spheres
        EXPECT_LT(err[int(Tier::PerPixel)][i], err[int(Tier::Dot3)][i]) << i;
        EXPECT_LT(err[int(Tier::Dot3)][i], err[int(Tier::Gouraud)][i]) << i;
    }
}

TEST(RendererGLTest, PassTogglesRemovePassesAndHalfVectorWork) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    tangent::CapabilityMask m;
    m.technique = Tier::Dot3;
    auto r = fx.renderer(m);
    const auto draw = tangent::add_three_spheres(*r, fx.scene);
    tangent::FrameDesc f = tangent::three_sphere_frame(fx.scene, draw, kW, kH);
    const auto all = r->render(f);
    // Per sphere one diffuse pass, which lays depth too (no depth-only pass); the specular sphere
    // adds one specular pass (8 units: m = 32 by squaring alone, kept in the combiners).
    EXPECT_EQ(all.passes, 1 + 1 + 2);
    EXPECT_GT(all.half_vectors_updated, 0u);
    f.specular = false;
    const auto no_spec = r->render(f);
    EXPECT_EQ(no_spec.passes, 3);
    EXPECT_EQ(no_spec.half_vectors_updated, 0u);
    f.specular = true;
    f.diffuse = false;
    const auto no_diffuse = r->render(f);
    EXPECT_EQ(no_diffuse.passes, 1);  // only the specular sphere: its specular pass lays depth
    f.diffuse = true;
    tangent::MaterialDesc d = *r->material(draw.materials[2]);
    d.specular_enabled = false;  // per material
    ASSERT_TRUE(r->update_material(draw.materials[2], d));
    EXPECT_EQ(r->render(f).passes, 3);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

// Where the units hold the squarings and the colour (8 units, m = 32, no specular map), dot3's
// specular is one pass kept in the combiners; otherwise, and when the host asks for the paper's
// way, it goes through destination alpha. Both draw the same spheres.
TEST(RendererGLTest, Dot3SpecularInOnePassDrawsWhatItsAlphaPassDraws) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    const tangent::Image8 ref = tangent::render_reference(fx.scene, kW, kH);
    struct Drawn {
        int passes = 0;
        tangent::Image8 img;
    };
    auto draw_with = [&](bool fused, std::optional<int> units, bool spec_map) {
        tangent::RendererDesc d;
        d.mask.technique = Tier::Dot3;
        d.mask.max_texture_units = units;
        d.dot3_fused_specular = fused;
        auto r = fx.renderer(d);
        const auto draw = tangent::add_three_spheres(*r, fx.scene);
        if (spec_map) {
            tangent::MaterialDesc m = *r->material(draw.materials[2]);
            tangent::Image8 white;
            white.width = white.height = 4;
            white.channels = 3;
            white.pixels.assign(4 * 4 * 3, 255);
            m.specular_texture = std::make_shared<const tangent::Image8>(white);
            EXPECT_TRUE(r->update_material(draw.materials[2], m));
        }
        Drawn out;
        out.passes = r->render(tangent::three_sphere_frame(fx.scene, draw, kW, kH)).passes;
        out.img = fx.ctx->read_pixels();
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
        return out;
    };
    const Drawn one = draw_with(true, std::nullopt, false);
    const Drawn two = draw_with(false, std::nullopt, false);
    EXPECT_EQ(one.passes, 1 + 1 + 2);
    EXPECT_EQ(two.passes, 1 + 1 + 3);  // N.H^32 into alpha, then the colour by it
    const double moved = tangent::compare_images(one.img, two.img).rmse;
    EXPECT_LT(moved, 0.002);
    // Kept in the combiners, (N.H)^32 skips destination alpha's 8 bits: no further from eq. 3.
    const double e_one = sphere_error(fx.scene, one.img, ref, 2);
    const double e_two = sphere_error(fx.scene, two.img, ref, 2);
    EXPECT_LE(e_one, e_two + 1e-4) << e_one << " " << e_two;
    // A specular map takes the unit the colour needs; 4 units need alpha passes for m = 32.
    EXPECT_EQ(draw_with(true, std::nullopt, true).passes, 1 + 1 + 3);
    EXPECT_EQ(draw_with(true, 4, false).passes, draw_with(false, 4, false).passes);
    EXPECT_EQ(draw_with(true, 4, false).passes, 1 + 1 + 1 + 9);
}

// DESIGN §7's lighting hard cases through perpixel's shader, whose light loop has no branches
// (selects, and divisions guarded so that what a select drops stays finite). Every exponent from 0
// to infinity draws the specular sphere like the CPU reference: within the budget from m = 128 up;
// for m = 0 and 1 the specular steps at the terminator (N.L > 0 gates it while N.H is still large),
// where the 8-bit normal map moves the step by a pixel, so there the check is the mean error and
// the share of pixels off by more than 0.1 (measured: 0.0042 and 0.6% for m = 0, 0.0047 and 0.8%
// for m = 1, an RMSE of 0.040 and 0.018). A light exactly at a vertex (L = 0 there) draws what a
// light a hair in front of it draws, and each sphere within the budget.
TEST(RendererGLTest, PerpixelLightingHardCasesStayFiniteAndMatchTheReference) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    auto draw_scene = [&](const tangent::ThreeSphereScene& scene) {
        auto r = fx.renderer_for(Tier::PerPixel);
        const auto draw = tangent::add_three_spheres(*r, scene);
        r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
        return fx.ctx->read_pixels();
    };
    const double inf = std::numeric_limits<double>::infinity();
    for (const double m : {0.0, 1.0, 128.0, 1e4, 1e6, 1e30, inf}) {
        tangent::ThreeSphereScene scene = fx.scene;
        scene.spheres[2].shininess = m;
        const tangent::Image8 img = draw_scene(scene);
        const tangent::Image8 ref = tangent::render_reference(scene, kW, kH);
        const auto r = tangent::sphere_screen_rect(scene, 2, kW, kH);
        const auto e = tangent::compare_images(img, ref, 0.1, r.x0, r.y0, r.x1, r.y1);
        EXPECT_LT(e.mean_abs, 0.006) << "m = " << m;
        EXPECT_LT(e.share_over, 0.01) << "m = " << m;
        if (m >= 128.0) {
            EXPECT_LT(e.rmse, budgets::kPerPixel) << "m = " << m;
        }
    }
    // The 64x32 sphere has a vertex at its centre + (0, 0, r), facing the eye (u = 0.75, v = 0.5).
    tangent::ThreeSphereScene at = fx.scene;
    const tangent::SceneSphere& s = at.spheres[2];
    at.light_position = s.centre + glm::dvec3(0.0, 0.0, s.radius);
    tangent::ThreeSphereScene near = at;
    near.light_position.z += 1e-3;
    const tangent::Image8 a = draw_scene(at);
    EXPECT_LT(tangent::compare_images(a, draw_scene(near)).rmse, 0.002);
    const tangent::Image8 ref = tangent::render_reference(at, kW, kH);
    for (int i = 0; i < 3; ++i) {
        EXPECT_LT(sphere_error(at, a, ref, i), budgets::kPerPixel) << i;
    }
}

TEST(RendererGLTest, NoSpecularMatchesTheDiffuseOnlyReference) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    const tangent::Image8 ref = tangent::render_reference(fx.scene, kW, kH, true, false);
    auto r = fx.renderer();
    const auto draw = tangent::add_three_spheres(*r, fx.scene);
    auto f = tangent::three_sphere_frame(fx.scene, draw, kW, kH);
    f.specular = false;
    r->render(f);
    const tangent::Image8 img = fx.ctx->read_pixels();
    EXPECT_LT(sphere_error(fx.scene, img, ref, 2), budgets::kPerPixel);
}

TEST(RendererGLTest, StaticSceneReusesLightVectorsAndAMovingLightRecomputes) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    tangent::CapabilityMask m;
    m.technique = Tier::Dot3;
    auto r = fx.renderer(m);
    auto draw = tangent::add_three_spheres(*r, fx.scene);
    const auto first = r->render(tangent::three_sphere_frame(fx.scene, draw, kW, kH));
    EXPECT_EQ(first.pairs_recomputed, 3u);
    EXPECT_GT(first.vertices_updated, 0u);
    const auto second = r->render(tangent::three_sphere_frame(fx.scene, draw, kW, kH));
    EXPECT_EQ(second.pairs_reused, 3u);
    EXPECT_EQ(second.pairs_recomputed, 0u);
    EXPECT_EQ(second.vertices_updated, 0u);
    draw.lights[0].position += glm::dvec3(0.5, 0.0, 0.0);
    const auto moved = r->render(tangent::three_sphere_frame(fx.scene, draw, kW, kH));
    EXPECT_EQ(moved.pairs_recomputed, 3u);
}

TEST(RendererGLTest, MaskChangeRepicksEveryMaterialAndReleasesWhatTheOldTierHeld) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    auto r = fx.renderer();
    const auto draw = tangent::add_three_spheres(*r, fx.scene);
    const auto frame = tangent::three_sphere_frame(fx.scene, draw, kW, kH);
    r->render(frame);
    EXPECT_GT(r->live_gl_objects().programs, 0);
    r->take_log();
    tangent::CapabilityMask no_glsl;
    no_glsl.disabled_extensions = {"GL_ARB_fragment_shader"};
    r->set_mask(no_glsl);
    for (auto h : draw.materials) {
        EXPECT_EQ(r->material_tier(h)->tier, Tier::Dot3);
    }
    EXPECT_EQ(r->live_gl_objects().programs, 0);
    const auto log = r->take_log();
    ASSERT_EQ(log.size(), 3u);
    EXPECT_NE(log[0].find("material 'plain': perpixel unavailable (no GLSL: GL_ARB_fragment_shader "
                          "disabled by mask) -> dot3"),
              std::string::npos)
        << log[0];
    const auto calls_before = r->last_stats().feature_calls.of(tangent::Feature::Glsl);
    r->render(frame);
    EXPECT_EQ(r->last_stats().feature_calls.of(tangent::Feature::Glsl),
              calls_before);  // never called
    const int with_cube = r->live_gl_objects().textures;
    tangent::CapabilityMask no_dot3 = no_glsl;
    no_dot3.disabled_extensions.push_back("GL_ARB_texture_env_dot3");
    r->set_mask(no_dot3);
    for (auto h : draw.materials) {
        EXPECT_EQ(r->material_tier(h)->tier, Tier::Gouraud);
    }
    // The cube map, the spare-unit white texture, the flat normal map of the unbumped sphere and
    // the two normal maps are gone; the three diffuse textures stay (gouraud uses them).
    EXPECT_EQ(with_cube, 8);
    EXPECT_EQ(r->live_gl_objects().textures, 3);
    const auto dot3_before = r->last_stats().feature_calls.of(tangent::Feature::TextureEnvDot3);
    r->render(frame);
    EXPECT_EQ(r->last_stats().feature_calls.of(tangent::Feature::TextureEnvDot3), dot3_before);
    r->set_mask({});  // and back up, live
    for (auto h : draw.materials) {
        EXPECT_EQ(r->material_tier(h)->tier, Tier::PerPixel);
    }
    r->render(frame);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

TEST(RendererGLTest, MirroredInstanceRendersAsTheMirrorImage) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    tangent::ThreeSphereScene scene = fx.scene;
    for (Tier t : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        tangent::CapabilityMask m;
        m.technique = t;
        auto r = fx.renderer(m);
        auto draw = tangent::add_three_spheres(*r, scene);
        draw.items = {draw.items[2]};  // the bumped, specular sphere, centred
        draw.items[0].world = glm::dmat4(1.0);
        draw.lights[0].position = {3.0, 2.0, 5.0};
        r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
        const tangent::Image8 a = fx.ctx->read_pixels();
        draw.items[0].world = glm::scale(glm::dmat4(1.0), glm::dvec3(-1.0, 1.0, 1.0));
        draw.lights[0].position = {-3.0, 2.0, 5.0};
        r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
        const tangent::Image8 b = fx.ctx->read_pixels();
        tangent::Image8 flipped = b;
        for (int y = 0; y < kH; ++y) {
            for (int x = 0; x < kW; ++x) {
                std::copy_n(b.at(kW - 1 - x, y), 4, flipped.at(x, y));
            }
        }
        const auto e = tangent::compare_images(flipped, a, 0.1);
        EXPECT_LT(e.rmse, 0.004) << tangent::tier_name(t);
        EXPECT_LT(e.share_over, 0.002) << tangent::tier_name(t);
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
    }
}

TEST(RendererGLTest, GouraudClampsShininessAbove128AndSaysSo) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    tangent::CapabilityMask m;
    m.technique = Tier::Gouraud;
    auto r = fx.renderer(m);
    tangent::ThreeSphereScene scene = fx.scene;
    scene.spheres[2].shininess = 300.0;
    const auto draw = tangent::add_three_spheres(*r, scene);
    r->take_log();
    r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
    const auto log = r->take_log();
    ASSERT_EQ(log.size(), 1u);
    EXPECT_EQ(log[0],
              "material 'bump_specular': GL_SHININESS 300 clamped to 128 on the gouraud tier");
    r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
    EXPECT_TRUE(r->take_log().empty());  // once
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

TEST(RendererGLTest, UnusableTexturesBecomeVisibleDefaultsWithAWarning) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    auto r = fx.renderer();
    tangent::MaterialDesc d;
    d.name = "broken";
    d.diffuse = {1, 1, 1};
    d.diffuse_texture = std::make_shared<tangent::Image8>();  // 0 x 0
    auto bad_normal = std::make_shared<tangent::Image8>();
    bad_normal->width = 4;  // inconsistent: no pixels
    d.normal_map = bad_normal;
    const auto h = r->add_material(d);
    const auto log = r->take_log();
    ASSERT_GE(log.size(), 3u);
    EXPECT_EQ(log[0],
              "material 'broken': diffuse texture unusable, using the missing-texture checker");
    EXPECT_EQ(log[1], "material 'broken': normal map unusable, using a flat one");
    const auto mesh = r->add_mesh(tangent::make_uv_sphere(1.0f, 32, 16));
    tangent::DrawItem item;
    item.mesh = mesh;
    item.material = h;
    item.id = 1;
    tangent::LightDesc light;
    light.position = {0, 0, 10};
    tangent::FrameDesc f;
    f.width = kW;
    f.height = kH;
    f.camera.view = fx.scene.view();
    f.camera.projection = fx.scene.projection(double(kW) / kH);
    f.lights = std::span(&light, 1);
    f.items = std::span(&item, 1);
    r->render(f);
    const tangent::Image8 img = fx.ctx->read_pixels();
    int magenta = 0;
    for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
            const auto* p = img.at(x, y);
            magenta += (p[0] > 150 && p[1] < 40 && p[2] > 150) ? 1 : 0;
        }
    }
    EXPECT_GT(magenta, 200);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

TEST(RendererGLTest, StaleHandlesAreErrorsNotCrashes) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    auto r = fx.renderer();
    EXPECT_FALSE(r->update_material({99, 1}, {}));
    EXPECT_FALSE(r->force_material_tier({0, 7}, Tier::Dot3));
    EXPECT_EQ(r->material({5, 1}), nullptr);
    tangent::DrawItem bogus;
    bogus.mesh = {42, 1};
    bogus.material = {42, 1};
    tangent::FrameDesc f;
    f.width = kW;
    f.height = kH;
    f.items = std::span(&bogus, 1);
    r->render(f);
    const auto log = r->take_log();
    ASSERT_EQ(log.size(), 1u);
    EXPECT_NE(log[0].find("stale or invalid"), std::string::npos);
}

// What a tier approximates is its own to say: dot3 the exponent it really draws on this many
// units, the tiers that draw eq. 3 as given nothing.
TEST(RendererGLTest, MaterialNoteComesFromItsTier) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    tangent::CapabilityMask two_units;
    two_units.technique = Tier::Dot3;
    two_units.max_texture_units = 2;
    auto r = fx.renderer(two_units);
    const tangent::ThreeSphereDraw draw = tangent::add_three_spheres(*r, fx.scene, {16, 64});
    EXPECT_EQ(r->material_note(draw.materials[0]), "");  // no specular
    EXPECT_EQ(r->material_note(draw.materials[2]),
              "dot3 specular exponent 32 approximated as 8 (0 squarings x 8 passes on 2 units)");
    auto eight = fx.renderer_for(Tier::Dot3);
    const tangent::ThreeSphereDraw on_eight =
        tangent::add_three_spheres(*eight, fx.scene, {16, 64});
    EXPECT_EQ(eight->material_note(on_eight.materials[2]),
              "dot3 specular exponent 32 approximated as 32 (5 squarings x 1 passes on 8 units, in "
              "one pass with its colour)");
    tangent::CapabilityMask gouraud;
    gouraud.technique = Tier::Gouraud;
    r->set_mask(gouraud);
    EXPECT_EQ(r->material_note(draw.materials[2]), "");
    EXPECT_EQ(r->material_note({99, 1}), "");
}

namespace {

// Texel bytes of a full mip chain of a w x h image with `channels` bytes per texel.
std::size_t chain_bytes(int w, int h, int channels) {
    std::size_t bytes = 0;
    for (;;) {
        bytes += std::size_t(w) * std::size_t(h) * std::size_t(channels);
        if (w == 1 && h == 1) {
            return bytes;
        }
        w = std::max(1, w / 2), h = std::max(1, h / 2);
    }
}

}  // namespace

// FrameStats::texture_bytes counts every level of every texture the renderer holds, as handed to
// GL, and drops what a mask change frees: the memory a heavy asset costs is in the report.
TEST(RendererGLTest, TextureBytesCountEveryLevelHeldAndDropWhatIsFreed) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    auto r = fx.renderer();
    const auto draw = tangent::add_three_spheres(*r, fx.scene);
    const auto frame = tangent::three_sphere_frame(fx.scene, draw, kW, kH);
    std::size_t diffuse = 0, normal = 0;
    for (auto h : draw.materials) {
        const tangent::MaterialDesc& d = *r->material(h);
        if (d.diffuse_texture) {
            diffuse += chain_bytes(d.diffuse_texture->width, d.diffuse_texture->height,
                                   d.diffuse_texture->channels == 4 ? 4 : 3);
        }
        if (d.normal_map) {
            normal += chain_bytes(d.normal_map->width, d.normal_map->height, 3);
        }
    }
    ASSERT_GT(diffuse, 0u);
    ASSERT_GT(normal, 0u);
    EXPECT_EQ(r->render(frame).texture_bytes, diffuse + normal);  // perpixel: both maps
    tangent::CapabilityMask gouraud;
    gouraud.technique = Tier::Gouraud;
    r->set_mask(gouraud);
    EXPECT_EQ(r->render(frame).texture_bytes, diffuse);  // the normal maps are freed
    r->set_mask({});
    EXPECT_EQ(r->render(frame).texture_bytes, diffuse + normal);
    EXPECT_GT(r->last_stats().feature_calls.of(tangent::Feature::TextureStorage), 0u);
}

namespace {

// Bytes of a full S3TC mip chain: 8 (DXT1, RGB) or 16 (DXT5, RGBA) bytes per 4x4 block per level.
std::size_t s3tc_chain_bytes(int w, int h, int channels) {
    std::size_t bytes = 0;
    for (;;) {
        bytes += std::size_t((w + 3) / 4) * std::size_t((h + 3) / 4) * (channels == 4 ? 16 : 8);
        if (w == 1 && h == 1) {
            return bytes;
        }
        w = std::max(1, w / 2), h = std::max(1, h / 2);
    }
}

// How many of the context's live textures the driver holds in one of `formats` (level 0).
int textures_held(std::initializer_list<GLint> formats) {
    int n = 0;
    for (GLuint t = 1; t < 256; ++t) {
        if (!glIsTexture(t)) {
            continue;
        }
        GLint format = 0;
        glGetTextureLevelParameteriv(t, 0, GL_TEXTURE_INTERNAL_FORMAT, &format);
        n += std::find(formats.begin(), formats.end(), format) != formats.end();
    }
    return n;
}

int s3tc_textures_held() {
    return textures_held({GL_COMPRESSED_RGB_S3TC_DXT1_EXT, GL_COMPRESSED_RGBA_S3TC_DXT5_EXT});
}
int rgtc_textures_held() {
    return textures_held({GL_COMPRESSED_RG_RGTC2});
}

}  // namespace

namespace {

// The texels of every level of the live texture whose level 0 is w x h, as GL holds them (read
// back as RGB); empty where there is none.
std::vector<std::vector<std::uint8_t>> levels_of(int w, int h) {
    for (GLuint t = 1; t < 256; ++t) {
        GLint tw = 0, th = 0;
        if (!glIsTexture(t)) {
            continue;
        }
        glGetTextureLevelParameteriv(t, 0, GL_TEXTURE_WIDTH, &tw);
        glGetTextureLevelParameteriv(t, 0, GL_TEXTURE_HEIGHT, &th);
        if (tw != w || th != h) {
            continue;
        }
        std::vector<std::vector<std::uint8_t>> levels;
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        for (int k = 0;; ++k) {
            GLint lw = 0, lh = 0;
            glGetTextureLevelParameteriv(t, k, GL_TEXTURE_WIDTH, &lw);
            glGetTextureLevelParameteriv(t, k, GL_TEXTURE_HEIGHT, &lh);
            if (lw < 1 || lh < 1) {
                break;
            }
            std::vector<std::uint8_t> px(std::size_t(lw) * std::size_t(lh) * 3);
            glGetTextureImage(t, k, GL_RGB, GL_UNSIGNED_BYTE, GLsizei(px.size()), px.data());
            levels.push_back(std::move(px));
            if (lw == 1 && lh == 1) {
                break;
            }
        }
        return levels;
    }
    return {};
}

tangent::Image8 noise_rgb(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    tangent::Image8 img;
    img.width = w, img.height = h, img.channels = 3;
    img.pixels.resize(std::size_t(w) * std::size_t(h) * 3);
    for (std::uint8_t& p : img.pixels) {
        p = std::uint8_t(rng() & 255);
    }
    return img;
}

}  // namespace

// Every level GL holds is the CPU chain's, byte for byte: a normal map handed over a band of rows
// at a time as its levels are made (stream_normal_mip_chain), a colour map's levels in bands of
// rows, on sizes whose last band is short and whose levels are odd, with ARB_texture_storage (the
// chain allocated at once) and without it (each level allocated, then filled).
TEST(RendererGLTest, UploadedLevelsAreTheCpuChainsByteForByte) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    const tangent::Image8 normal = noise_rgb(133, 70, 3), colour = noise_rgb(70, 133, 4);
    std::vector<std::vector<std::uint8_t>> want_normal{
        tangent::renormalize_normal_map(normal).pixels};
    const auto chain = tangent::normal_mip_chain(tangent::decode_normal_map(normal));
    for (std::size_t i = 1; i < chain.size(); ++i) {
        want_normal.push_back(tangent::encode_normal_map(chain[i]).pixels);
    }
    std::vector<std::vector<std::uint8_t>> want_colour;
    for (const tangent::Image8& level : tangent::color_mip_chain(colour)) {
        want_colour.push_back(level.pixels);
    }
    for (const bool storage : {true, false}) {
        SCOPED_TRACE(storage ? "texture_storage" : "no texture_storage");
        tangent::RendererDesc desc;
        desc.mask.technique = Tier::PerPixel;
        if (!storage) {
            desc.mask.disabled_extensions = {"GL_ARB_texture_storage"};
        }
        auto r = fx.renderer(desc);
        ASSERT_EQ(r->active().has(tangent::Feature::TextureStorage), storage);
        const auto draw = tangent::add_three_spheres(*r, fx.scene);
        tangent::MaterialDesc m = *r->material(draw.materials[0]);
        m.normal_map = tangent::MapImage(std::make_shared<const tangent::Image8>(normal));
        m.diffuse_texture = tangent::MapImage(std::make_shared<const tangent::Image8>(colour));
        ASSERT_TRUE(r->update_material(draw.materials[0], m));
        r->render(tangent::three_sphere_frame(fx.scene, draw, kW, kH));
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
        EXPECT_EQ(levels_of(133, 70), want_normal);
        EXPECT_EQ(levels_of(70, 133), want_colour);
    }
}

// RendererDesc::compress_textures: in every tier the colour maps are held as S3TC (the driver
// says so), texture_bytes counts their blocks, normal maps stay 8-bit, and the picture stays
// within the compression's error of the uncompressed one. Masked off, nothing is compressed and
// the log says why.
TEST(RendererGLTest, CompressedColourMapsHoldTheirBlocksAndDrawCloseToTheUncompressed) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    for (Tier t : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        SCOPED_TRACE(tangent::tier_name(t));
        tangent::RendererDesc plain;
        plain.mask.technique = t;
        tangent::Image8 want;
        std::size_t plain_bytes = 0;
        {
            auto r = fx.renderer(plain);
            const auto draw = tangent::add_three_spheres(*r, fx.scene);
            plain_bytes =
                r->render(tangent::three_sphere_frame(fx.scene, draw, kW, kH)).texture_bytes;
            want = fx.ctx->read_pixels();
            EXPECT_EQ(s3tc_textures_held(), 0);
        }
        tangent::RendererDesc packed = plain;
        packed.compress_textures = true;
        auto r = fx.renderer(packed);
        const auto draw = tangent::add_three_spheres(*r, fx.scene);
        // perpixel rebuilds z: its normal maps go up as RGTC2 (16 bytes a block) too.
        const bool rg = t == Tier::PerPixel;
        std::size_t expected = 0, uncompressed = 0;
        for (auto h : draw.materials) {
            const tangent::MaterialDesc& d = *r->material(h);
            if (const auto& k = d.diffuse_texture) {
                expected += s3tc_chain_bytes(k->width, k->height, k->channels);
                uncompressed += chain_bytes(k->width, k->height, k->channels == 4 ? 4 : 3);
            }
            if (const auto& n = d.normal_map; n && rg) {
                expected += s3tc_chain_bytes(n->width, n->height, 4);
                uncompressed += chain_bytes(n->width, n->height, 3);
            }
        }
        ASSERT_GT(expected, 0u);
        const tangent::FrameStats& s =
            r->render(tangent::three_sphere_frame(fx.scene, draw, kW, kH));
        const tangent::Image8 img = fx.ctx->read_pixels();
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
        EXPECT_EQ(s.texture_bytes, plain_bytes - uncompressed + expected);
        EXPECT_GT(s.feature_calls.of(tangent::Feature::TextureCompressionS3tc), 0u);
        EXPECT_GT(s3tc_textures_held(), 0);
        EXPECT_EQ(s.feature_calls.of(tangent::Feature::TextureCompressionRgtc) > 0, rg);
        EXPECT_EQ(rgtc_textures_held(), rg ? 2 : 0);  // the two bumped spheres' maps
        const double rmse = tangent::compare_images(img, want).rmse;
        EXPECT_GT(rmse, 0.0);  // lossy: the driver did compress
        EXPECT_LT(rmse, 0.01);
    }
    {  // without RGTC perpixel's normal maps stay 8-bit, its colour maps compressed
        tangent::RendererDesc no_rgtc;
        no_rgtc.compress_textures = true;
        no_rgtc.mask.disabled_extensions = {"GL_ARB_texture_compression_rgtc"};
        auto r = fx.renderer(no_rgtc);
        const auto draw = tangent::add_three_spheres(*r, fx.scene);
        const tangent::FrameStats& s =
            r->render(tangent::three_sphere_frame(fx.scene, draw, kW, kH));
        EXPECT_EQ(s.feature_calls.of(tangent::Feature::TextureCompressionRgtc), 0u);
        EXPECT_EQ(rgtc_textures_held(), 0);
        EXPECT_GT(s3tc_textures_held(), 0);
    }
    tangent::RendererDesc masked;
    masked.compress_textures = true;
    masked.mask.disabled_extensions = {"GL_EXT_texture_compression_s3tc"};
    auto r = fx.renderer(masked);
    const auto draw = tangent::add_three_spheres(*r, fx.scene);
    const tangent::FrameStats& s = r->render(tangent::three_sphere_frame(fx.scene, draw, kW, kH));
    EXPECT_EQ(s.feature_calls.of(tangent::Feature::TextureCompressionS3tc), 0u);
    EXPECT_EQ(s3tc_textures_held(), 0);
    bool said = false;
    for (const std::string& line : r->take_log()) {
        said |= line ==
                "missing GL_EXT_texture_compression_s3tc (core in no GL version): textures are "
                "uploaded uncompressed";
    }
    EXPECT_TRUE(said);
}

// Renderer::set_compress_textures, live: on, every colour map is uploaded again as S3TC and the
// picture is the one a renderer created compressed draws; off, uncompressed again, as at first.
TEST(RendererGLTest, TextureCompressionTurnsOnAndOffLive) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    tangent::RendererDesc packed;
    packed.compress_textures = true;
    tangent::Image8 want;
    std::size_t packed_bytes = 0;
    {
        auto r = fx.renderer(packed);
        const auto draw = tangent::add_three_spheres(*r, fx.scene);
        packed_bytes = r->render(tangent::three_sphere_frame(fx.scene, draw, kW, kH)).texture_bytes;
        want = fx.ctx->read_pixels();
    }
    auto r = fx.renderer();
    const auto draw = tangent::add_three_spheres(*r, fx.scene);
    const auto frame = tangent::three_sphere_frame(fx.scene, draw, kW, kH);
    const std::size_t plain_bytes = r->render(frame).texture_bytes;
    const tangent::Image8 plain = fx.ctx->read_pixels();
    EXPECT_EQ(s3tc_textures_held(), 0);
    r->set_compress_textures(true);
    EXPECT_TRUE(r->desc().compress_textures);
    EXPECT_EQ(r->render(frame).texture_bytes, packed_bytes);
    EXPECT_GT(s3tc_textures_held(), 0);
    EXPECT_LT(tangent::compare_images(fx.ctx->read_pixels(), want).rmse, 1e-6);
    r->set_compress_textures(false);
    EXPECT_EQ(r->render(frame).texture_bytes, plain_bytes);
    EXPECT_EQ(s3tc_textures_held(), 0);
    EXPECT_LT(tangent::compare_images(fx.ctx->read_pixels(), plain).rmse, 1e-6);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

// RendererDesc::lod_pixels must be a finite number >= 0: the error names it.
TEST(RendererGLTest, ABadLodPixelsIsRefusedByName) {
    testutil::HeadlessGl gl({64, 64});
    ASSERT_TRUE(gl.ctx);
    for (const double bad : {-0.5, std::nan(""), std::numeric_limits<double>::infinity()}) {
        tangent::RendererDesc d;
        d.lod_pixels = bad;
        auto r = tangent::Renderer::create(tangent::probe_capabilities(), d);
        ASSERT_FALSE(r) << bad;
        EXPECT_NE(r.error().find("lod_pixels"), std::string::npos) << r.error();
    }
}

namespace {

// A source whose bytes are gone (what a host's own ImageSource may meet).
struct GoneSource final : tangent::ImageSource {
    tangent::Result<std::shared_ptr<const tangent::Image8>> decode() const override {
        return tangent::Error{"its bytes are gone"};
    }
    std::size_t encoded_bytes() const override { return 0; }
};

}  // namespace

// A map whose source cannot decode it is drawn with the missing-texture checker in every tier and
// the renderer says so once, naming the material and the map; nothing errs.
TEST(RendererGLTest, AMapThatCannotBeDecodedIsTheCheckerAndSaidOnce) {
    Fixture fx;
    ASSERT_TRUE(fx.ctx);
    for (Tier t : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        tangent::CapabilityMask m;
        m.technique = t;
        auto r = fx.renderer(m);
        const auto draw = tangent::add_three_spheres(*r, fx.scene);
        tangent::MaterialDesc d = *r->material(draw.materials[0]);
        d.diffuse_texture = tangent::MapImage::from_source(std::make_shared<GoneSource>());
        ASSERT_TRUE(r->update_material(draw.materials[0], d));
        const auto frame = tangent::three_sphere_frame(fx.scene, draw, kW, kH);
        r->take_log();
        r->render(frame);
        r->render(frame);
        const auto log = r->take_log();
        const std::string want = "material '" + d.name +
                                 "': diffuse texture could not be decoded (its bytes are gone), "
                                 "drawn with the missing-texture checker";
        EXPECT_EQ(std::count(log.begin(), log.end(), want), 1) << tangent::tier_name(t);
        EXPECT_EQ(r->material(draw.materials[0])->diffuse_texture.get(),
                  tangent::missing_texture_checker().get());
        EXPECT_TRUE(tangent::drain_gl_errors().empty()) << tangent::tier_name(t);
    }
}
