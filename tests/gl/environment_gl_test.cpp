// Environment lighting in the renderer (FrameDesc::environment, Renderer::add_environment): a metal
// sphere, black under a point light alone (kd = 0: only a highlight), lit by the studio; perpixel
// against the CPU reference of the same frame; a frame without an environment does no work for
// it; removal and stale handles.
#include "headless_gl.hpp"

#include <tangent/environment.hpp>
#include <tangent/mesh.hpp>
#include <tangent/renderer.hpp>

#include <epoxy/gl.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

namespace {

constexpr int kW = 160, kH = 120;

struct Frame {
    std::vector<tangent::DrawItem> items;
    std::vector<tangent::LightDesc> lights;
    tangent::FrameDesc desc;
};

// A sphere at the origin seen from +Z, `material` on it, one point light up and to the right.
Frame sphere_frame(tangent::Renderer& r, const tangent::MaterialDesc& material) {
    Frame f;
    tangent::DrawItem item;
    item.mesh = r.add_mesh(tangent::make_uv_sphere(1.0f, 48, 24));
    item.material = r.add_material(material);
    f.items.push_back(item);
    tangent::LightDesc light;
    light.position = {3.0, 3.0, 4.0};
    f.lights.push_back(light);
    f.desc.width = kW;
    f.desc.height = kH;
    f.desc.camera.view = glm::lookAt(glm::dvec3(0, 0, 3.2), glm::dvec3(0), glm::dvec3(0, 1, 0));
    f.desc.camera.projection = glm::perspective(0.8, double(kW) / kH, 0.1, 20.0);
    f.desc.items = f.items;
    f.desc.lights = f.lights;
    return f;
}

tangent::MaterialDesc metal() {
    tangent::MaterialDesc m;
    m.name = "metal";
    m.diffuse = glm::vec3(0.0f);  // kd = base (1 - metal): none
    m.specular = glm::vec3(0.9f, 0.8f, 0.6f);
    m.shininess = 200.0f;
    return m;
}

double mean_luminance(const tangent::Image8& img) {
    double sum = 0.0;
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            const std::uint8_t* p = img.at(x, y);
            sum += (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]) / 255.0;
        }
    }
    return sum / (double(img.width) * img.height);
}

using testutil::prepared_studio;

}  // namespace

TEST(EnvironmentGLTest, TheStudioLightsAMetalThatAPointLightLeavesBlack) {
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    auto r = gl.renderer_for(tangent::Tier::PerPixel);
    Frame f = sphere_frame(*r, metal());
    f.desc.clear_color = glm::vec3(0.0f);
    const tangent::FrameStats dark = r->render(f.desc);
    EXPECT_EQ(dark.environment_items, 0u);
    const tangent::Image8 without = gl.ctx->read_pixels();

    const tangent::EnvironmentHandle env = prepared_studio(*r, 64);
    const auto prepared = r->environment(env);
    ASSERT_NE(prepared, nullptr);
    EXPECT_EQ(prepared->name, "studio");
    f.desc.environment = env;
    const tangent::FrameStats lit = r->render(f.desc);
    EXPECT_EQ(lit.environment_items, 1u);
    const tangent::Image8 with = gl.ctx->read_pixels();
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    testutil::save_if_asked("TANGENT_TEST_SHOTS", "environment_metal", with);

    const tangent::Image8 ref = testutil::reference_of(f.desc, *r);
    testutil::save_if_asked("TANGENT_TEST_SHOTS", "environment_metal_reference", ref);
    const double rmse = tangent::compare_images(with, ref).rmse;
    std::printf(
        "metal sphere under the studio: mean luminance %.3f (without %.3f), RMSE against "
        "the reference %.4f\n",
        mean_luminance(with), mean_luminance(without), rmse);
    EXPECT_GT(mean_luminance(with), 4.0 * mean_luminance(without));
    EXPECT_LT(rmse,
              0.005);  // measured 0.0015 (0.0012 before seamless filtering, which the CPU does not)
}

TEST(EnvironmentGLTest, ADiffuseSphereTakesTheIrradianceAndTurnsWithTheEnvironment) {
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    auto r = gl.renderer_for(tangent::Tier::PerPixel);
    tangent::MaterialDesc white;
    white.name = "white";
    white.diffuse = glm::vec3(1.0f);
    white.specular = glm::vec3(0.0f);
    Frame f = sphere_frame(*r, white);
    f.lights.clear();
    f.desc.lights = f.lights;
    f.desc.environment = prepared_studio(*r, 32);
    std::vector<tangent::Image8> turned;
    for (float turn : {0.0f, 2.0f}) {
        f.desc.environment_rotation = turn;
        r->render(f.desc);
        const tangent::Image8 img = gl.ctx->read_pixels();
        turned.push_back(img);
        const double rmse = tangent::compare_images(img, testutil::reference_of(f.desc, *r)).rmse;
        std::printf("white sphere, environment turned %.1f rad: RMSE %.4f\n", turn, rmse);
        EXPECT_LT(rmse, 0.002) << turn;  // measured 0.0000: the same SH on both sides
    }
    // The key light moved round the sphere: the two pictures differ.
    EXPECT_GT(tangent::compare_images(turned[0], turned[1]).rmse, 0.02);
    testutil::save_if_asked("TANGENT_TEST_SHOTS", "environment_white", turned[0]);
}

TEST(EnvironmentGLTest, RemovingAnEnvironmentReleasesItAndItsHandleGoesStale) {
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    auto r = gl.renderer_for(tangent::Tier::PerPixel);
    Frame f = sphere_frame(*r, metal());
    const int before = r->live_gl_objects().textures;
    const tangent::EnvironmentHandle env = prepared_studio(*r, 16);
    f.desc.environment = env;
    r->render(f.desc);
    EXPECT_EQ(r->live_gl_objects().textures, before + 1);
    EXPECT_TRUE(r->remove_environment(env));
    EXPECT_EQ(r->live_gl_objects().textures, before);
    EXPECT_FALSE(r->remove_environment(env));
    EXPECT_EQ(r->environment(env), nullptr);
    const tangent::FrameStats s = r->render(f.desc);  // a stale handle: drawn without, said once
    EXPECT_EQ(s.environment_items, 0u);
    bool said = false;
    for (const std::string& line : r->take_log()) {
        said |= line.find("stale or invalid environment handle") != std::string::npos;
    }
    EXPECT_TRUE(said);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

// A cube of any size (24: its mips 24, 12, 6, 3, 1) is a complete GL texture: the metal sphere
// is lit and matches the reference as at 64; a cube that is not one is an error naming it.
TEST(EnvironmentGLTest, ACubeOfAnySizeDrawsAndABadOneIsRefused) {
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    auto r = gl.renderer_for(tangent::Tier::PerPixel);
    Frame f = sphere_frame(*r, metal());
    f.desc.clear_color = glm::vec3(0.0f);
    f.desc.environment = prepared_studio(*r, 24, "studio24");
    f.desc.environment_intensity = 2.0f;  // the studio's level before sRGB output (0.25)
    ASSERT_TRUE(f.desc.environment.valid());
    r->render(f.desc);
    const tangent::Image8 img = gl.ctx->read_pixels();
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    const double rmse = tangent::compare_images(img, testutil::reference_of(f.desc, *r)).rmse;
    std::printf("metal sphere under a 24^2 studio: mean luminance %.3f, RMSE %.4f\n",
                mean_luminance(img), rmse);
    EXPECT_GT(mean_luminance(img), 0.04);  // an incomplete cube map samples black: 0.003
    // GL holds this chain's widest levels as 3^2 and 1^2 mips, the CPU at 8^2: measured 0.0127.
    EXPECT_LT(rmse, 0.02);

    auto none = r->add_environment(nullptr, "nothing");
    ASSERT_FALSE(none);
    EXPECT_NE(none.error().find("'nothing': no cube"), std::string::npos) << none.error();
    tangent::EnvironmentCube torn = tangent::studio_environment(8);
    torn.faces[2].pop_back();
    auto bad = r->add_environment(std::make_shared<const tangent::EnvironmentCube>(torn), "torn");
    ASSERT_FALSE(bad);
    EXPECT_NE(bad.error().find("a face holds 63 texels, not 8^2"), std::string::npos)
        << bad.error();
}

namespace {

// The metal sphere under the studio in `tier`, and the same frame in perpixel: the fixed-function
// tiers' environment passes (per-vertex Fresnel, the reflection through GL_REFLECTION_MAP texgen,
// not bumped) against perpixel's per-pixel term.
struct TierShot {
    tangent::Image8 without, with, perpixel;
    tangent::FrameStats first, again, moved, none;
};

TierShot metal_in(tangent::Tier tier, const tangent::MaterialDesc& material) {
    testutil::HeadlessGl gl({kW, kH});
    TierShot s;
    if (!gl.ctx) {
        ADD_FAILURE() << "no context";
        return s;
    }
    for (const tangent::Tier t : {tangent::Tier::PerPixel, tier}) {
        auto r = gl.renderer_for(t);
        Frame f = sphere_frame(*r, material);
        f.desc.clear_color = glm::vec3(0.0f);
        s.none = r->render(f.desc);
        s.without = gl.ctx->read_pixels();
        f.desc.environment = prepared_studio(*r, 64);
        s.first = r->render(f.desc);
        (t == tier ? s.with : s.perpixel) = gl.ctx->read_pixels();
        s.again = r->render(f.desc);
        f.items[0].world = glm::translate(glm::dmat4(1.0), glm::dvec3(0.1, 0.0, 0.0));
        f.desc.items = f.items;
        s.moved = r->render(f.desc);
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
    }
    return s;
}

}  // namespace

TEST(EnvironmentGLTest, Dot3AndGouraudDrawTheEnvironmentAsPassesMadeOnlyWhenSomethingMoved) {
    for (const tangent::Tier tier : {tangent::Tier::Dot3, tangent::Tier::Gouraud}) {
        const std::string name(tangent::tier_name(tier));
        const TierShot s = metal_in(tier, metal());
        testutil::save_if_asked("TANGENT_TEST_SHOTS", "environment_metal_" + name, s.with);
        const double rmse = tangent::compare_images(s.with, s.perpixel).rmse;
        std::printf(
            "metal sphere under the studio, %s: mean luminance %.3f (without %.3f, "
            "perpixel %.3f), RMSE against perpixel %.4f\n",
            name.c_str(), mean_luminance(s.with), mean_luminance(s.without),
            mean_luminance(s.perpixel), rmse);
        EXPECT_GT(mean_luminance(s.with), 4.0 * mean_luminance(s.without)) << name;
        EXPECT_LT(rmse, 0.06) << name;
        // No environment: no pass, no vertex; the metal (kd 0) gets the reflection pass alone.
        EXPECT_EQ(s.none.environment_passes, 0u) << name;
        EXPECT_EQ(s.none.environment_vertices, 0u) << name;
        EXPECT_EQ(s.first.environment_passes, 1u) << name;
        EXPECT_EQ(s.first.environment_items, 1u) << name;
        const std::size_t vertices = 49 * 25;
        EXPECT_EQ(s.first.environment_vertices, vertices) << name;
        EXPECT_EQ(s.again.environment_vertices, 0u) << name;  // nothing moved: kept
        EXPECT_EQ(s.again.environment_passes, 1u) << name;
        EXPECT_EQ(s.moved.environment_vertices, vertices) << name;
    }
}

// A white Lambertian sphere: the environment's diffuse pass (the SH per vertex) in both tiers;
// its specular pass off, no reflection pass.
TEST(EnvironmentGLTest, TheFixedFunctionTiersTakeTheIrradiancePerVertex) {
    tangent::MaterialDesc white;
    white.name = "white";
    white.diffuse = glm::vec3(1.0f);
    white.specular = glm::vec3(0.0f);
    for (const tangent::Tier tier : {tangent::Tier::Dot3, tangent::Tier::Gouraud}) {
        const std::string name(tangent::tier_name(tier));
        const TierShot s = metal_in(tier, white);
        const double rmse = tangent::compare_images(s.with, s.perpixel).rmse;
        std::printf(
            "white sphere under the studio, %s: mean luminance %.3f (perpixel %.3f), "
            "RMSE against perpixel %.4f\n",
            name.c_str(), mean_luminance(s.with), mean_luminance(s.perpixel), rmse);
        EXPECT_LT(rmse, 0.03) << name;
        EXPECT_EQ(s.first.environment_passes, 1u) << name;  // diffuse only: ks is 0
    }
}

// Without cube maps (GL 1.2 without GL_ARB_texture_cube_map: gouraud) the reflection is the
// ambient specular term, said once; the metal is still lit.
TEST(EnvironmentGLTest, WithoutCubeMapsTheReflectionIsTheAmbientSpecularTerm) {
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    tangent::CapabilityMask mask;
    mask.max_gl_version = tangent::GlVersion{1, 2};
    mask.disabled_extensions = {"GL_ARB_texture_cube_map"};
    mask.technique = tangent::Tier::Gouraud;
    auto r = gl.renderer(mask);
    Frame f = sphere_frame(*r, metal());
    f.desc.clear_color = glm::vec3(0.0f);
    r->render(f.desc);
    const double without = mean_luminance(gl.ctx->read_pixels());
    f.desc.environment = prepared_studio(*r, 32);
    const tangent::FrameStats s = r->render(f.desc);
    const tangent::Image8 img = gl.ctx->read_pixels();
    testutil::save_if_asked("TANGENT_TEST_SHOTS", "environment_metal_no_cube_maps", img);
    EXPECT_EQ(s.environment_passes, 1u);
    EXPECT_GT(mean_luminance(img), 4.0 * without);
    bool said = false;
    for (const std::string& line : r->take_log()) {
        said |= line.find("reflections drawn as the ambient specular term") != std::string::npos;
    }
    EXPECT_TRUE(said);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

// The environment's capabilities and their fallbacks: without GL_ARB_shader_texture_lod (GL 2.1)
// perpixel reaches the level through textureCube's bias; without a texture LOD clamp (GL 1.1, no
// GL_SGIS_texture_lod) dot3 reflects at the level GL picks, and says so; the seamless filtering a
// frame switches on is off again after it, whether the renderer restores the host's state or not.
TEST(EnvironmentGLTest, ItsCapabilitiesFallBackAndSayWhy) {
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    {
        tangent::CapabilityMask mask;
        mask.max_gl_version = tangent::GlVersion{2, 1};
        mask.disabled_extensions = {"GL_ARB_shader_texture_lod"};
        mask.technique = tangent::Tier::PerPixel;
        auto r = gl.renderer(mask);
        EXPECT_FALSE(r->active().has(tangent::Feature::ShaderTextureLod));
        Frame f = sphere_frame(*r, metal());
        f.desc.clear_color = glm::vec3(0.0f);
        f.desc.environment = prepared_studio(*r, 64);
        r->render(f.desc);
        const tangent::Image8 img = gl.ctx->read_pixels();
        const double rmse = tangent::compare_images(img, testutil::reference_of(f.desc, *r)).rmse;
        std::printf("metal sphere, perpixel by textureCube's bias: RMSE %.4f\n", rmse);
        EXPECT_LT(rmse, 0.015);  // measured 0.0081 (0.0535 with the bias alone, before env_gl_lod)
    }
    {
        tangent::CapabilityMask mask;
        mask.max_gl_version = tangent::GlVersion{1, 1};
        mask.disabled_extensions = {"GL_SGIS_texture_lod"};
        mask.technique = tangent::Tier::Dot3;
        auto r = gl.renderer(mask);
        EXPECT_FALSE(r->active().has(tangent::Feature::TextureLod));
        Frame f = sphere_frame(*r, metal());
        f.desc.clear_color = glm::vec3(0.0f);
        r->render(f.desc);
        const double without = mean_luminance(gl.ctx->read_pixels());
        f.desc.environment = prepared_studio(*r, 32);
        r->render(f.desc);
        EXPECT_GT(mean_luminance(gl.ctx->read_pixels()), 4.0 * without);
        bool said = false;
        for (const std::string& line : r->take_log()) {
            said |= line.find("no texture LOD clamp") != std::string::npos;
        }
        EXPECT_TRUE(said);
    }
    tangent::RendererDesc d;
    d.restore_host_state = false;
    auto r = tangent::Renderer::create(gl.caps, d);
    ASSERT_TRUE(r);
    Frame f = sphere_frame(**r, metal());
    f.desc.environment = prepared_studio(**r, 16);
    (*r)->render(f.desc);
    EXPECT_GT((*r)->last_stats().environment_items, 0u);
    EXPECT_FALSE(glIsEnabled(GL_TEXTURE_CUBE_MAP_SEAMLESS));
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}
