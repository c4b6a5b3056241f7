// Colour as glTF means it (issue 29, DESIGN §14): an sRGB material's colour maps are decoded, the
// lighting is linear, and a frame with sRGB output is encoded for display, by GL on an
// sRGB-capable framebuffer or by perpixel's shader; the fixed-function tiers without one draw
// unencoded and say so. A texel of byte 188 (0.503 linear) under a white light along the normal
// (N.L = 1) is 188 again with sRGB output and 128 with linear output, in every tier.
#include "headless_gl.hpp"

#include <tangent/color.hpp>
#include <tangent/mesh.hpp>
#include <tangent/renderer.hpp>

#include <epoxy/gl.h>
#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace {

using tangent::ColorEncoding;
using tangent::Tier;

constexpr int kW = 64, kH = 64;

struct Shot {
    int centre = -1;  // the red channel of the centre pixel
    int reference = -1;
    tangent::FrameStats stats;
    std::vector<std::string> log;
};

std::shared_ptr<const tangent::Image8> grey(std::uint8_t v) {
    auto img = std::make_shared<tangent::Image8>();
    img->width = img->height = 4;
    img->channels = 3;
    img->pixels.assign(4 * 4 * 3, v);
    return img;
}

// A plane facing the camera, lit head-on by a white directional light, its diffuse map all `byte`
// in `encoding`; drawn by `tier` with `output`.
Shot draw(const testutil::HeadlessGl& gl, Tier tier, ColorEncoding encoding, ColorEncoding output,
          tangent::CapabilityMask mask = {}) {
    Shot s;
    mask.technique = tier;
    auto r = gl.renderer(mask);
    if (!r) {
        return s;
    }
    tangent::DrawItem item;
    item.mesh = r->add_mesh(tangent::make_plane(2.0f, 4));
    tangent::MaterialDesc m;
    m.name = "grey";
    m.diffuse = glm::vec3(1.0f);
    m.diffuse_texture = grey(188);
    m.color_encoding = encoding;
    item.material = r->add_material(m);
    tangent::LightDesc light;
    light.kind = tangent::LightKind::Directional;
    light.direction = {0.0, 0.0, 1.0};
    tangent::FrameDesc f;
    f.width = kW;
    f.height = kH;
    f.clear_color = glm::vec3(0.0f);
    f.camera.view = glm::lookAt(glm::dvec3(0, 0, 2), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    f.camera.projection = glm::perspective(0.6, 1.0, 0.1, 10.0);
    f.items = std::span(&item, 1);
    f.lights = std::span(&light, 1);
    f.output = output;
    s.stats = r->render(f);
    const tangent::Image8 img = gl.ctx->read_pixels();
    s.centre = img.at(kW / 2, kH / 2)[0];
    s.reference = testutil::reference_of(f, *r).at(kW / 2, kH / 2)[0];
    s.log = r->take_log();
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    return s;
}

bool said(const Shot& s, const std::string& what) {
    return std::any_of(s.log.begin(), s.log.end(),
                       [&](const std::string& l) { return l.find(what) != std::string::npos; });
}

const Tier kTiers[] = {Tier::PerPixel, Tier::Dot3, Tier::Gouraud};

}  // namespace

TEST(ColourGLTest, AnSrgbMapIsDecodedAndAnSrgbFrameEncodedByTheFramebufferInEveryTier) {
    testutil::HeadlessGl gl({kW, kH});  // sRGB-capable (HeadlessDesc::srgb_capable)
    ASSERT_TRUE(gl.ctx);
    for (const Tier t : kTiers) {
        const std::string name(tangent::tier_name(t));
        const Shot srgb = draw(gl, t, ColorEncoding::Srgb, ColorEncoding::Srgb);
        EXPECT_NEAR(srgb.centre, 188, 2) << name;
        EXPECT_NEAR(srgb.reference, 188, 1) << name;
        EXPECT_TRUE(srgb.stats.srgb_framebuffer) << name;
        EXPECT_GT(srgb.stats.feature_calls.calls[std::size_t(tangent::Feature::TextureSrgb)], 0)
            << name;
        // Linear output: the decoded value itself.
        const Shot linear = draw(gl, t, ColorEncoding::Srgb, ColorEncoding::Linear);
        EXPECT_NEAR(linear.centre, 128, 2) << name;
        EXPECT_NEAR(linear.reference, 128, 1) << name;
        EXPECT_FALSE(linear.stats.srgb_framebuffer) << name;
        // A linear material with linear output (the paper's): the bytes are the values.
        const Shot paper = draw(gl, t, ColorEncoding::Linear, ColorEncoding::Linear);
        EXPECT_NEAR(paper.centre, 188, 2) << name;
        EXPECT_NEAR(paper.reference, 188, 1) << name;
    }
}

namespace {

// The host's own framebuffer object, RGBA8 (linear; or `format`) with depth, bound for drawing
// and reading.
struct LinearTarget {
    GLuint fbo = 0, colour = 0, depth = 0;
    explicit LinearTarget(GLenum format = GL_RGBA8) {
        glGenFramebuffers(1, &fbo);
        glBindFramebuffer(GL_FRAMEBUFFER, fbo);
        glGenRenderbuffers(1, &colour);
        glBindRenderbuffer(GL_RENDERBUFFER, colour);
        glRenderbufferStorage(GL_RENDERBUFFER, format, kW, kH);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
        glGenRenderbuffers(1, &depth);
        glBindRenderbuffer(GL_RENDERBUFFER, depth);
        glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, kW, kH);
        glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
        glDrawBuffer(GL_COLOR_ATTACHMENT0);
        glReadBuffer(GL_COLOR_ATTACHMENT0);
        EXPECT_EQ(glCheckFramebufferStatus(GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
    }
    ~LinearTarget() {
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        glDeleteRenderbuffers(1, &colour);
        glDeleteRenderbuffers(1, &depth);
        glDeleteFramebuffers(1, &fbo);
    }
};

}  // namespace

// A host framebuffer that is not sRGB-capable (its own RGBA8 framebuffer object; Mesa's default
// framebuffers are sRGB-capable either way), or a driver without framebuffer sRGB: perpixel
// encodes in its shader (the same pixel); dot3 and gouraud cannot (their passes add up in the
// framebuffer), draw the linear value and say so once.
TEST(ColourGLTest, WithoutAnSrgbFramebufferPerpixelEncodesAndTheFixedFunctionTiersSaySo) {
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    const LinearTarget target;
    const Shot pp = draw(gl, Tier::PerPixel, ColorEncoding::Srgb, ColorEncoding::Srgb);
    EXPECT_NEAR(pp.centre, 188, 2);
    EXPECT_FALSE(pp.stats.srgb_framebuffer);
    EXPECT_FALSE(said(pp, "not sRGB-capable"));
    for (const Tier t : {Tier::Dot3, Tier::Gouraud}) {
        const Shot s = draw(gl, t, ColorEncoding::Srgb, ColorEncoding::Srgb);
        EXPECT_NEAR(s.centre, 128, 2) << tangent::tier_name(t);
        EXPECT_TRUE(said(s, "the framebuffer is not sRGB-capable")) << tangent::tier_name(t);
    }
    // The driver's framebuffer sRGB masked away, on the sRGB-capable default framebuffer.
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    tangent::CapabilityMask mask;
    mask.disabled_extensions = {"GL_ARB_framebuffer_sRGB", "GL_EXT_framebuffer_sRGB"};
    const Shot masked = draw(gl, Tier::PerPixel, ColorEncoding::Srgb, ColorEncoding::Srgb, mask);
    EXPECT_NEAR(masked.centre, 188, 2);
    EXPECT_FALSE(masked.stats.srgb_framebuffer);
    EXPECT_EQ(masked.stats.feature_calls.calls[std::size_t(tangent::Feature::FramebufferSrgb)], 0);
}

// A driver without sRGB textures (GL 2.0, GL_EXT_texture_sRGB removed): perpixel decodes in its
// shader (the same pixel); the fixed-function tiers light with the encoded byte (188 read as 0.737,
// encoded 224) and say why.
TEST(ColourGLTest, WithoutSrgbTexturesPerpixelDecodesInItsShader) {
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    tangent::CapabilityMask mask;
    mask.disabled_extensions = {"GL_EXT_texture_sRGB"};
    const Shot pp = draw(gl, Tier::PerPixel, ColorEncoding::Srgb, ColorEncoding::Srgb, mask);
    EXPECT_NEAR(pp.centre, 188, 2);
    EXPECT_EQ(pp.stats.feature_calls.calls[std::size_t(tangent::Feature::TextureSrgb)], 0);
    const Shot d3 = draw(gl, Tier::Dot3, ColorEncoding::Srgb, ColorEncoding::Srgb, mask);
    EXPECT_NEAR(d3.centre, 224, 3);
    EXPECT_TRUE(said(d3, "GL_EXT_texture_sRGB")) << (d3.log.empty() ? "" : d3.log.front());
    EXPECT_TRUE(said(d3, "light with the encoded bytes of sRGB colour maps"));
}

// Framebuffers as the host binds them (issue 31, item 5): dot3 keeps N.L in destination alpha
// between its passes, so in a framebuffer without alpha (the host's RGB8 object) its materials are
// drawn by gouraud, the choice saying why; bound to one with alpha again, dot3 again.
TEST(ColourGLTest, ATargetWithoutAlphaMovesDot3sMaterialsToGouraudAndSaysWhy) {
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    tangent::CapabilityMask mask;
    mask.technique = Tier::Dot3;  // the best the renderer may pick
    auto r = gl.renderer(mask);
    ASSERT_TRUE(r);
    tangent::DrawItem item;
    item.mesh = r->add_mesh(tangent::make_plane(2.0f, 4));
    tangent::MaterialDesc m;
    m.name = "bumped";
    m.normal_map = tangent::flat_normal_map();
    m.specular = glm::vec3(0.3f);
    item.material = r->add_material(m);
    tangent::LightDesc light;
    light.kind = tangent::LightKind::Directional;
    tangent::FrameDesc f;
    f.width = kW;
    f.height = kH;
    f.camera.view = glm::lookAt(glm::dvec3(0, 0, 2), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    f.camera.projection = glm::perspective(0.6, 1.0, 0.1, 10.0);
    f.items = std::span(&item, 1);
    f.lights = std::span(&light, 1);
    r->render(f);
    ASSERT_EQ(r->material_tier(item.material)->tier, Tier::Dot3);
    (void)r->take_log();
    {
        const LinearTarget rgb(GL_RGB8);
        r->render(f);
        const tangent::TierChoice* c = r->material_tier(item.material);
        EXPECT_EQ(c->tier, Tier::Gouraud);
        EXPECT_NE(c->reason.find("no destination alpha in the framebuffer"), std::string::npos)
            << c->reason;
        EXPECT_GT(gl.ctx->read_pixels().at(kW / 2, kH / 2)[0], 100);  // drawn, lit
        const auto log = r->take_log();
        EXPECT_TRUE(std::any_of(log.begin(), log.end(), [](const std::string& l) {
            return l.find("no destination alpha") != std::string::npos;
        }));
        r->render(f);  // the same target: not chosen again
        EXPECT_TRUE(r->take_log().empty());
    }
    r->render(f);  // the default framebuffer, with alpha
    EXPECT_EQ(r->material_tier(item.material)->tier, Tier::Dot3);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}
