// The host's contract (DESIGN §13): Tangent as a guest in a host's context. Core profiles run
// perpixel on buffers and say why the fixed-function tiers are unavailable.
#include "budgets.hpp"

#include <tangent/platform.hpp>
#include <tangent/three_spheres_draw.hpp>

#include <gtest/gtest.h>

#include <memory>

using tangent::Tier;

namespace {

constexpr int kW = 320, kH = 180;

struct Gl {
    std::unique_ptr<tangent::HeadlessContext> ctx;
    tangent::Capabilities caps;
    explicit Gl(tangent::GlProfile profile) {
        tangent::HeadlessDesc d{kW, kH, true};
        d.profile = profile;
        auto c = tangent::HeadlessContext::create(d);
        EXPECT_TRUE(c) << c.error();
        if (c) {
            ctx = std::move(c).value();
            caps = tangent::probe_capabilities();
            tangent::enable_gl_debug_output(caps);
        }
    }
    std::unique_ptr<tangent::Renderer> renderer(tangent::CapabilityMask mask = {}) {
        tangent::RendererDesc d;
        d.mask = mask;
        auto r = tangent::Renderer::create(caps, d);
        EXPECT_TRUE(r) << r.error();
        return std::move(r).value();
    }
};

double sphere_error(const tangent::ThreeSphereScene& scene, const tangent::Image8& img,
                    const tangent::Image8& ref, int i) {
    const auto r = tangent::sphere_screen_rect(scene, i, img.width, img.height);
    return tangent::compare_images(img, ref, 0.1, r.x0, r.y0, r.x1, r.y1).rmse;
}

}  // namespace

TEST(CoreProfileGLTest, PerpixelDrawsThePaperSceneOnBuffersWithinItsBudget) {
    Gl gl(tangent::GlProfile::Core);
    ASSERT_TRUE(gl.ctx);
    EXPECT_TRUE(gl.caps.core_profile) << gl.caps.version_string;
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    auto r = gl.renderer();
    const auto draw = tangent::add_three_spheres(*r, scene);
    for (auto h : draw.materials) {
        ASSERT_EQ(r->material_tier(h)->tier, Tier::PerPixel) << r->material_tier(h)->reason;
    }
    const tangent::FrameStats& st = r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
    EXPECT_EQ(st.passes, 3);
    const tangent::Image8 img = gl.ctx->read_pixels();
    const std::vector<std::string> errors = tangent::drain_gl_errors();
    EXPECT_TRUE(errors.empty()) << errors.front();
    const tangent::Image8 ref = tangent::render_reference(scene, kW, kH);
    for (int i = 0; i < 3; ++i) {
        EXPECT_LT(sphere_error(scene, img, ref, i),
                  budgets::for_material("perpixel", scene.spheres[i].name, 4))
            << scene.spheres[i].name;
    }
    EXPECT_EQ(r->live_gl_objects().vertex_arrays, 1);
    EXPECT_EQ(r->live_gl_objects().buffers, 2);
}

TEST(CoreProfileGLTest, FixedFunctionTiersAreUnavailableWithTheReasonAndNothingErrs) {
    Gl gl(tangent::GlProfile::Core);
    ASSERT_TRUE(gl.ctx);
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    for (const Tier forced : {Tier::Dot3, Tier::Gouraud}) {
        tangent::CapabilityMask m;
        m.technique = forced;
        auto r = gl.renderer(m);
        const auto draw = tangent::add_three_spheres(*r, scene);
        for (auto h : draw.materials) {
            const tangent::TierChoice* c = r->material_tier(h);
            EXPECT_FALSE(c->available);
            EXPECT_NE(c->reason.find("core profile: no fixed-function pipeline"), std::string::npos)
                << c->reason;
            EXPECT_NE(c->reason.find("not drawn"), std::string::npos) << c->reason;
        }
        const tangent::FrameStats& st = r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
        EXPECT_EQ(st.passes, 0);
        const std::vector<std::string> errors = tangent::drain_gl_errors();
        EXPECT_TRUE(errors.empty()) << errors.front();
    }
    // Without GLSL nothing is left on a core profile: the reason names both missing pipelines.
    tangent::CapabilityMask no_glsl;
    no_glsl.max_gl_version = tangent::GlVersion{1, 5};
    no_glsl.disabled_extensions = {"GL_ARB_shader_objects"};
    auto r = gl.renderer(no_glsl);
    const auto draw = tangent::add_three_spheres(*r, scene);
    const std::string& reason = r->material_tier(draw.materials[0])->reason;
    EXPECT_NE(reason.find("perpixel unavailable (no GLSL"), std::string::npos) << reason;
    EXPECT_NE(reason.find("dot3 unavailable (core profile"), std::string::npos) << reason;
    r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

TEST(CoreProfileGLTest, CoreAndCompatibilityPerpixelImagesAgree) {
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    tangent::Image8 images[2];
    for (const auto profile : {tangent::GlProfile::Compatibility, tangent::GlProfile::Core}) {
        Gl gl(profile);
        ASSERT_TRUE(gl.ctx);
        EXPECT_EQ(gl.caps.core_profile, profile == tangent::GlProfile::Core);
        tangent::CapabilityMask m;
        m.technique = Tier::PerPixel;
        auto r = gl.renderer(m);
        const auto draw = tangent::add_three_spheres(*r, scene);
        r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
        images[int(profile)] = gl.ctx->read_pixels();
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
    }
    // Same shader body, same maths: only the matrix product's rounding differs (the host's
    // MVP in double on the CPU against gl_ModelViewProjectionMatrix).
    EXPECT_LT(tangent::compare_images(images[0], images[1], 0.1).rmse, 0.005);
}
