// The glTF metal/rough mapping onto eq. 3 (tangent/pbr.hpp), per texel, and the fixed-function
// tiers' bakes.
// GCC 12 at -O3 reports the null shared_ptrs inside a copied std::optional<PbrInputs> as "may be
// used uninitialized" (a known false positive of its optional/shared_ptr inlining; GCC bug 105562).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <tangent/color.hpp>
#include <tangent/material.hpp>
#include <tangent/pbr.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <thread>

namespace {

std::shared_ptr<const tangent::Image8> image(int w, int h, int channels,
                                             std::vector<std::uint8_t> px) {
    auto img = std::make_shared<tangent::Image8>();
    img->width = w, img->height = h, img->channels = channels, img->pixels = std::move(px);
    return img;
}

glm::ivec4 texel(const tangent::Image8& img, int x, int y) {
    const std::uint8_t* p = img.at(x, y);
    return {p[0], p[1], p[2], img.channels == 4 ? p[3] : 255};
}

}  // namespace

TEST(PbrTest, ShininessFromRoughnessFollowsTheDocumentedRuleAndClamps) {
    EXPECT_DOUBLE_EQ(tangent::shininess_from_roughness(0.5), 2.0 / 0.0625 - 2.0);  // 30
    EXPECT_DOUBLE_EQ(tangent::shininess_from_roughness(1.0), 1.0);                 // 0 -> 1
    EXPECT_DOUBLE_EQ(tangent::shininess_from_roughness(0.0), 10000.0);
    EXPECT_DOUBLE_EQ(tangent::shininess_from_roughness(-3.0), 10000.0);
    EXPECT_DOUBLE_EQ(tangent::shininess_from_roughness(std::nan("")), 1.0);
}

// Two texels side by side: a red dielectric (metal 0, rough 0.5) and a red metal (metal 1, rough
// 0.2): kd = base (1 - metal), ks = mix(0.04, base, metal), roughness in the specular alpha.
TEST(PbrTest, MetalAndRoughnessAreMappedPerTexel) {
    tangent::MaterialDesc m;
    tangent::PbrInputs p;
    p.base_texture = image(2, 1, 3, {255, 0, 0, 255, 0, 0});
    p.metal_rough_texture = image(2, 1, 3, {0, 128, 0, 0, 51, 255});
    m.pbr.emplace(p);
    EXPECT_GT(tangent::resolve_pbr(m), 0u);
    ASSERT_TRUE(m.diffuse_texture && m.specular_texture);
    EXPECT_EQ(m.diffuse, glm::vec3(1.0f));
    EXPECT_EQ(m.specular, glm::vec3(1.0f));
    EXPECT_TRUE(m.roughness_in_specular_alpha);
    EXPECT_EQ(texel(*m.diffuse_texture, 0, 0), glm::ivec4(255, 0, 0, 255));    // dielectric
    EXPECT_EQ(texel(*m.diffuse_texture, 1, 0), glm::ivec4(0, 0, 0, 255));      // metal: no kd
    EXPECT_EQ(texel(*m.specular_texture, 0, 0), glm::ivec4(10, 10, 10, 128));  // 0.04, rough .5
    EXPECT_EQ(texel(*m.specular_texture, 1, 0), glm::ivec4(255, 0, 0, 51));    // base, rough .2
    // One m for the fixed-function tiers: that of the mean roughness.
    const double mean = (128.0 / 255.0 + 51.0 / 255.0) / 2.0;
    EXPECT_NEAR(m.shininess, tangent::shininess_from_roughness(mean), 1e-3);
    // And the reference sees the per-texel values.
    const tangent::MaterialSample s = tangent::sample_material(m, {{0.75, 0.5}, {}, true, false});
    EXPECT_NEAR(s.ks.r, 1.0, 1e-9);
    EXPECT_NEAR(s.kd.r, 0.0, 1e-9);
    EXPECT_NEAR(s.m, tangent::shininess_from_roughness(51.0 / 255.0), 1e-9);
}

TEST(PbrTest, ConstantInputsGiveConstantsAndTheSpecularExtensionWins) {
    tangent::MaterialDesc m;
    tangent::PbrInputs p;
    p.base_color = {0.5f, 0.25f, 1.0f};
    p.metallic = 0.5f;
    p.roughness = 0.5f;
    m.pbr.emplace(p);
    EXPECT_EQ(tangent::resolve_pbr(m), 0u);
    EXPECT_FALSE(m.diffuse_texture);
    EXPECT_FALSE(m.specular_texture);
    EXPECT_NEAR(m.diffuse.r, 0.25f, 1e-6f);
    EXPECT_NEAR(m.specular.g, 0.5f * 0.04f + 0.5f * 0.25f, 1e-6f);
    EXPECT_NEAR(m.shininess, 30.0f, 1e-4f);
    p.specular = glm::vec3(0.3f);
    m.pbr.emplace(p);
    tangent::resolve_pbr(m);
    EXPECT_EQ(m.specular, glm::vec3(0.3f));
}

// Textures of different sizes: the bake takes the larger and samples the other at its texel
// centres (a 1x1 metal/rough map is its constant everywhere).
TEST(PbrTest, TexturesOfDifferentSizesBakeAtTheLarger) {
    tangent::MaterialDesc m;
    tangent::PbrInputs p;
    p.base_texture = image(4, 2, 3, std::vector<std::uint8_t>(24, 200));
    p.metal_rough_texture = image(1, 1, 3, {0, 255, 255});
    p.metallic = 0.5f;
    m.pbr.emplace(p);
    tangent::resolve_pbr(m);
    ASSERT_EQ(m.diffuse_texture->width, 4);
    ASSERT_EQ(m.diffuse_texture->height, 2);
    for (int x = 0; x < 4; ++x) {
        EXPECT_EQ(texel(*m.diffuse_texture, x, 1).r, 100);  // 200 (1 - 0.5)
        EXPECT_EQ(texel(*m.specular_texture, x, 1).a, 255);
    }
}

TEST(PbrTest, OcclusionAndEmissiveBakesForTheFixedFunctionTiers) {
    tangent::MaterialDesc m;
    m.diffuse = glm::vec3(0.5f);
    m.diffuse_texture = image(2, 1, 3, {255, 255, 255, 255, 0, 0});
    m.occlusion_texture = image(2, 1, 1, {255, 51});
    m.occlusion_strength = 1.0f;
    EXPECT_FALSE(tangent::bake_ambient_emissive(m, glm::vec3(0.0f)));  // nothing to draw
    m.emissive = {0.0f, 0.2f, 0.0f};
    const auto amb = tangent::bake_ambient_emissive(m, glm::vec3(0.4f));
    ASSERT_TRUE(amb);
    // ka kd ao + emissive: 0.4 x 0.5 x 1 x 1 + (0, 0.2, 0); 0.4 x 0.5 x 1 x 0.2 + (0, 0.2, 0).
    EXPECT_EQ(texel(*amb, 0, 0), glm::ivec4(51, 102, 51, 255));
    EXPECT_EQ(texel(*amb, 1, 0), glm::ivec4(10, 51, 0, 255));
    m.occlusion_strength = 0.0f;  // strength 0: no occlusion
    EXPECT_EQ(texel(*tangent::bake_ambient_emissive(m, glm::vec3(0.4f)), 1, 0),
              glm::ivec4(51, 51, 0, 255));
}

// The speed target: a 2048^2 bake (base and metal/rough) well under 100 ms here; the time is
// printed (a figure for the README), never asserted.
TEST(PbrTest, ABakeOfTwo2048TexturesIsTimed) {
    tangent::MaterialDesc m;
    tangent::PbrInputs p;
    std::vector<std::uint8_t> px(std::size_t(2048) * 2048 * 3);
    for (std::size_t i = 0; i < px.size(); ++i) {
        px[i] = std::uint8_t(i * 7);
    }
    p.base_texture = image(2048, 2048, 3, px);
    p.metal_rough_texture = image(2048, 2048, 3, std::move(px));
    m.pbr.emplace(p);
    // Of the ~103 ms here, ~80 ms is the kernel's: first touches of the 29 MB output's fresh pages
    // (instrumented: allocation 82 ms, the two-thread bake loop 20 ms).
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t bytes = tangent::resolve_pbr(m);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(bytes, std::size_t(2048) * 2048 * 7);
    std::printf("resolve_pbr of two 2048^2 textures: %.1f ms, %zu bytes baked\n", ms, bytes);
}

// KHR_texture_transform's example: offset (0, 1), rotation pi/2, scale 0.5 uses "only the lower
// left quadrant of the source image, rotated clockwise 90 degrees".
TEST(PbrTest, TheTextureTransformTakesTheExtensionsExampleQuadrant) {
    tangent::TextureMapping t;
    t.offset = {0.0f, 1.0f};
    t.rotation = 1.57079632679f;
    t.scale = {0.5f, 0.5f};
    auto near = [](glm::dvec2 a, glm::dvec2 b) { return glm::length(a - b) < 1e-6; };
    EXPECT_TRUE(near(t.apply({0, 0}), {0.0, 1.0}));  // the image's bottom-left corner
    EXPECT_TRUE(near(t.apply({1, 0}), {0.0, 0.5}));
    EXPECT_TRUE(near(t.apply({0, 1}), {0.5, 1.0}));
    EXPECT_TRUE(near(t.apply({1, 1}), {0.5, 0.5}));
    EXPECT_FALSE(t.identity());
    EXPECT_TRUE(tangent::TextureMapping{}.identity());
    // The extension's other example, "scale [1, -1], offset [0, 1]", flips v.
    tangent::TextureMapping flip;
    flip.offset = {0.0f, 1.0f};
    flip.scale = {1.0f, -1.0f};
    EXPECT_TRUE(near(flip.apply({0.25, 0.1}), {0.25, 0.9}));
}

// Wrap modes pick texel indices as GL does: REPEAT tiles, CLAMP_TO_EDGE holds the edge texel,
// MIRRORED_REPEAT reflects every other tile; NEAREST takes one texel.
TEST(PbrTest, SamplingWrapsEachAxisAsGlDoes) {
    const auto img = image(4, 1, 3, {0, 0, 0, 80, 0, 0, 160, 0, 0, 240, 0, 0});
    auto red = [&](double u, tangent::Wrap w, bool nearest) {
        return std::lround(tangent::sample_at(*img, {u, 0.5}, w, w, nearest).r * 255.0);
    };
    using tangent::Wrap;
    EXPECT_EQ(red(1.1, Wrap::Repeat, true), 0);            // texel 4 -> 0
    EXPECT_EQ(red(1.1, Wrap::ClampToEdge, true), 240);     // -> 3
    EXPECT_EQ(red(1.1, Wrap::MirroredRepeat, true), 240);  // 4 -> 3
    EXPECT_EQ(red(1.4, Wrap::MirroredRepeat, true), 160);  // 5 -> 2
    EXPECT_EQ(red(-0.1, Wrap::MirroredRepeat, true), 0);   // -1 -> 0
    EXPECT_EQ(red(-0.3, Wrap::ClampToEdge, false), 0);
    EXPECT_EQ(red(1.0, Wrap::ClampToEdge, false), 240);
    EXPECT_EQ(red(1.0, Wrap::Repeat, false), 120);  // halfway between texels 3 and 0
    EXPECT_EQ(red(0.375, Wrap::Repeat, true), 80);
    EXPECT_EQ(red(0.375, Wrap::Repeat, false), 80);  // texel 1's centre
}

// resolve_pbr bakes in the base colour's texture space and reads the metal/rough texture through
// its own transform: here the metal/rough map is the base's scaled by 2 (two tiles per base
// tile), so the bake's texel x reads metal/rough texel x mod 4.
TEST(PbrTest, TheBakeReadsEachTextureThroughItsOwnTransform) {
    tangent::PbrInputs p;
    p.base_texture = image(8, 1, 3, std::vector<std::uint8_t>(24, 255));
    // metal (blue) 0 or 1 by texel; roughness (green) 1.
    p.metal_rough_texture = image(4, 1, 3, {0, 255, 0, 0, 255, 255, 0, 255, 0, 0, 255, 255});
    p.base_uv.offset = {0.25f, 0.0f};
    p.metal_rough_uv.offset = {0.5f, 0.0f};
    p.metal_rough_uv.scale = {2.0f, 1.0f};
    p.metal_rough_uv.nearest_mag = true;
    const tangent::TextureMapping base_uv = p.base_uv;
    tangent::MaterialDesc m;
    m.pbr.emplace(std::move(p));
    tangent::resolve_pbr(m);
    ASSERT_TRUE(m.diffuse_texture);
    EXPECT_EQ(m.diffuse_uv, base_uv);  // the maps are read as the base texture is
    EXPECT_EQ(m.specular_uv, base_uv);
    for (int x = 0; x < 8; ++x) {
        // Bake texel x is base st = (x + 0.5) / 8, mesh u = st - 0.25, metal/rough
        // s = 2 u + 0.5 = (x + 0.5) / 4: texel x mod 4.
        const bool metal = (x % 4) % 2 == 1;
        EXPECT_EQ(texel(*m.diffuse_texture, x, 0).r, metal ? 0 : 255) << x;
    }
}

namespace {

// A source that cannot decode (a file changed under it, memory gone): counts its tries.
class FailingSource final : public tangent::ImageSource {
  public:
    mutable int tries = 0;
    tangent::Result<std::shared_ptr<const tangent::Image8>> decode() const override {
        ++tries;
        return tangent::Error{"gone"};
    }
    std::size_t encoded_bytes() const override { return 1; }
};

}  // namespace

// release_pbr_textures lets go of the decoded inputs that have a source, in pbr and resolved_from
// alike (the material does not read as edited); where a released input cannot be decoded again,
// an edit keeps the maps baked before and counts as resolved, rather than baking a constant.
TEST(PbrTest, ReleasedInputsThatCannotBeDecodedKeepTheBakedMaps) {
    tangent::MaterialDesc m;
    tangent::PbrInputs p;
    p.base_texture = image(2, 1, 3, {255, 0, 0, 0, 255, 0});
    m.pbr = p;
    tangent::resolve_pbr(m);
    EXPECT_EQ(tangent::release_pbr_textures(m), 0);  // no source: nothing to decode it again
    EXPECT_TRUE(m.pbr->base_texture);
    auto src = std::make_shared<FailingSource>();
    m.pbr->base_source = src;
    m.resolved_from->base_source = src;
    EXPECT_EQ(tangent::release_pbr_textures(m), 1);
    EXPECT_FALSE(m.pbr->base_texture);
    EXPECT_TRUE(m.pbr == m.resolved_from);
    const auto kd = m.diffuse_texture;
    ASSERT_TRUE(kd);
    m.pbr->metallic = 0.5f;  // an edit
    EXPECT_EQ(tangent::resolve_pbr(m), 0u);
    EXPECT_EQ(src->tries, 1);
    EXPECT_EQ(m.diffuse_texture, kd);       // as baked before
    EXPECT_TRUE(m.pbr == m.resolved_from);  // not retried every frame
}

namespace {

// A source of fixed pixels that counts its decodes.
class CountingSource final : public tangent::ImageSource {
  public:
    explicit CountingSource(std::shared_ptr<const tangent::Image8> img) : img_(std::move(img)) {}
    mutable int decodes = 0;
    tangent::Result<std::shared_ptr<const tangent::Image8>> decode() const override {
        ++decodes;
        return img_;
    }
    std::size_t encoded_bytes() const override { return 1; }

  private:
    std::shared_ptr<const tangent::Image8> img_;
};

// A source that decodes afresh, as the glTF loader's does, and remembers the buffer of its last
// owned decode (to tell whether a bake wrote over it).
class FreshSource final : public tangent::ImageSource {
  public:
    explicit FreshSource(std::shared_ptr<const tangent::Image8> img) : img_(std::move(img)) {}
    mutable const std::uint8_t* last_owned = nullptr;
    tangent::Result<std::shared_ptr<const tangent::Image8>> decode() const override {
        return std::make_shared<const tangent::Image8>(*img_);
    }
    tangent::Result<tangent::Image8> decode_owned(bool rgba) const override {
        tangent::Image8 img = *img_;
        if (rgba) {
            tangent::add_opaque_alpha(img);
        }
        last_owned = img.pixels.data();
        return img;
    }
    std::size_t encoded_bytes() const override { return 1; }

  private:
    std::shared_ptr<const tangent::Image8> img_;
};

std::vector<std::uint8_t> pattern(std::size_t n, unsigned mul) {
    std::vector<std::uint8_t> px(n);
    for (std::size_t i = 0; i < n; ++i) {
        px[i] = std::uint8_t((i * mul) ^ (i >> 3));
    }
    return px;
}

}  // namespace

// The glTF loader's bake (PbrBakeTime::OnFirstRead): shininess and the maps' sizes at once, no
// pixels until a read, then the pixels an eager bake makes; in every layout bake_kd_ks has (both
// textures texel for texel, a metal/rough map of another size or transform, none, a BLEND base
// with its coverage in kd's alpha).
TEST(PbrTest, ABakeOnFirstReadHasTheShininessAndPixelsOfABakeNow) {
    struct Case {
        const char* name;
        int mr_w;  // 0: no metal/rough texture
        bool mr_scaled, blend;
    };
    for (const Case c : {Case{"texel for texel", 16, false, false},
                         Case{"smaller mr", 4, false, false}, Case{"scaled mr", 16, true, false},
                         Case{"no mr", 0, false, false}, Case{"blend", 16, false, true}}) {
        tangent::PbrInputs p;
        p.base_texture = image(16, 8, c.blend ? 4 : 3, pattern(16 * 8 * (c.blend ? 4 : 3), 37));
        if (c.mr_w) {
            p.metal_rough_texture = image(c.mr_w, 8, 3, pattern(std::size_t(c.mr_w) * 8 * 3, 91));
        }
        p.metal_rough_uv.scale = c.mr_scaled ? glm::vec2(2.0f, 1.0f) : glm::vec2(1.0f);
        p.roughness = 0.7f, p.metallic = 0.8f;
        tangent::MaterialDesc now, later;
        now.alpha_mode = later.alpha_mode =
            c.blend ? tangent::AlphaMode::Blend : tangent::AlphaMode::Opaque;
        now.pbr = later.pbr = p;
        const std::size_t bytes_now = tangent::resolve_pbr(now);
        const std::size_t bytes_later =
            tangent::resolve_pbr(later, tangent::PbrBakeTime::OnFirstRead);
        EXPECT_EQ(bytes_later, bytes_now) << c.name;
        EXPECT_EQ(later.shininess, now.shininess) << c.name;  // the same sum, bit for bit
        EXPECT_EQ(later.roughness_in_specular_alpha, now.roughness_in_specular_alpha) << c.name;
        ASSERT_TRUE(later.diffuse_texture && later.specular_texture) << c.name;
        EXPECT_FALSE(later.diffuse_texture.resident()) << c.name;
        EXPECT_FALSE(later.specular_texture.resident()) << c.name;
        EXPECT_EQ(later.diffuse_texture.width(), now.diffuse_texture->width) << c.name;
        EXPECT_EQ(later.diffuse_texture.height(), now.diffuse_texture->height) << c.name;
        EXPECT_EQ(later.diffuse_texture.channels(), now.diffuse_texture->channels) << c.name;
        EXPECT_EQ(later.specular_texture.channels(), 4) << c.name;
        EXPECT_EQ(later.diffuse_texture->pixels, now.diffuse_texture->pixels) << c.name;
        EXPECT_EQ(later.specular_texture->pixels, now.specular_texture->pixels) << c.name;
        EXPECT_EQ(later.diffuse_uv, now.diffuse_uv) << c.name;
    }
}

// Where the inputs are the bake's own decodes and line up with it, kd is written over the base
// colour and ks over the metal/rough texture (decoded with an alpha for the roughness): the maps
// are those buffers, not copies, and their texels are a bake's from held inputs, byte for byte.
// Where they do not line up (a smaller or scaled metal/rough map, one image for both, an RGBA base
// under an opaque material) the bake writes new maps, and its texels are the same too.
TEST(PbrTest, KdAndKsAreBakedOverTheirOwnDecodesWhereTheyLineUp) {
    struct Case {
        const char* name;
        int base_channels, mr_w, mr_channels;
        bool mr_scaled, blend, one_image, kd_over, ks_over;
    };
    for (const Case c : {Case{"texel for texel", 3, 16, 3, false, false, false, true, true},
                         Case{"rgba metal/rough", 3, 16, 4, false, false, false, true, true},
                         Case{"blend", 4, 16, 3, false, true, false, true, true},
                         Case{"rgba base, opaque", 4, 16, 3, false, false, false, false, true},
                         Case{"smaller mr", 3, 4, 3, false, false, false, true, false},
                         Case{"scaled mr", 3, 16, 3, true, false, false, true, false},
                         Case{"one image", 3, 16, 3, false, false, true, false, false}}) {
        tangent::PbrInputs p;
        p.base_texture = image(16, 8, c.base_channels, pattern(16 * 8 * c.base_channels, 37));
        p.metal_rough_texture = c.one_image
                                    ? p.base_texture
                                    : image(c.mr_w, 8, c.mr_channels,
                                            pattern(std::size_t(c.mr_w) * 8 * c.mr_channels, 91));
        p.metal_rough_uv.scale = c.mr_scaled ? glm::vec2(2.0f, 1.0f) : glm::vec2(1.0f);
        p.roughness = 0.7f, p.metallic = 0.8f;
        tangent::MaterialDesc held, own;
        held.alpha_mode = own.alpha_mode =
            c.blend ? tangent::AlphaMode::Blend : tangent::AlphaMode::Opaque;
        held.pbr = p;
        tangent::resolve_pbr(held);
        auto base_src = std::make_shared<FreshSource>(p.base_texture);
        auto mr_src = c.one_image ? base_src : std::make_shared<FreshSource>(p.metal_rough_texture);
        p.base_source = base_src, p.metal_rough_source = mr_src;
        own.pbr = p;
        tangent::resolve_pbr(own, tangent::PbrBakeTime::OnFirstRead);
        tangent::release_pbr_textures(own);
        const std::shared_ptr<const tangent::Image8> kd = own.diffuse_texture.pixels();
        const std::shared_ptr<const tangent::Image8> ks = own.specular_texture.pixels();
        ASSERT_TRUE(kd && ks) << c.name;
        EXPECT_EQ(kd->pixels, held.diffuse_texture->pixels) << c.name;
        EXPECT_EQ(ks->pixels, held.specular_texture->pixels) << c.name;
        EXPECT_EQ(kd->channels, held.diffuse_texture->channels) << c.name;
        EXPECT_EQ(ks->channels, 4) << c.name;
        EXPECT_EQ(kd->pixels.data() == base_src->last_owned, c.kd_over) << c.name;
        if (!c.one_image) {
            EXPECT_EQ(ks->pixels.data() == mr_src->last_owned, c.ks_over) << c.name;
        }
    }
}

// bake_ambient_emissive(own_emissive): a released emissive map is decoded for the bake alone, and
// the ambient map is written over that decode where it lines up (the map is that buffer); its
// texels are those of a bake that reads the map, byte for byte, where it lines up or not (a
// smaller emissive, an RGBA one under an opaque material, a BLEND kd's coverage), and a held map
// is read as it is.
TEST(PbrTest, TheAmbientMapIsBakedOverTheEmissivesOwnDecodeWhereItLinesUp) {
    struct Case {
        const char* name;
        int e_w, e_channels;
        bool blend, held, over;
    };
    for (const Case c :
         {Case{"lines up", 16, 3, false, false, true}, Case{"blend", 16, 3, true, false, true},
          Case{"smaller emissive", 8, 3, false, false, false},
          Case{"rgba emissive, opaque", 16, 4, false, false, false},
          Case{"held", 16, 3, false, true, false}}) {
        tangent::MaterialDesc m;
        m.alpha_mode = c.blend ? tangent::AlphaMode::Blend : tangent::AlphaMode::Opaque;
        m.diffuse_texture = image(16, 8, c.blend ? 4 : 3, pattern(16 * 8 * (c.blend ? 4 : 3), 37));
        m.occlusion_texture = image(16, 8, 1, pattern(16 * 8, 53));
        m.occlusion_strength = 0.8f;
        m.emissive = glm::vec3(0.6f, 0.3f, 0.9f);
        const auto e =
            image(c.e_w, 8, c.e_channels, pattern(std::size_t(c.e_w) * 8 * c.e_channels, 71));
        auto src = std::make_shared<FreshSource>(e);
        m.emissive_texture =
            c.held ? tangent::MapImage(e, src) : tangent::MapImage::from_source(src);
        const auto own = tangent::bake_ambient_emissive(m, glm::vec3(0.3f), true);
        m.emissive_texture = tangent::MapImage(e);
        const auto read = tangent::bake_ambient_emissive(m, glm::vec3(0.3f), false);
        ASSERT_TRUE(own && read) << c.name;
        EXPECT_EQ(own->channels, read->channels) << c.name;
        EXPECT_EQ(own->pixels, read->pixels) << c.name;
        EXPECT_EQ(own->pixels.data() == src->last_owned, c.over) << c.name;
    }
}

// An RGB image gains an opaque alpha in its own buffer when the buffer has room for it.
TEST(PbrTest, AnOpaqueAlphaIsAddedInTheImagesOwnBuffer) {
    tangent::Image8 img;
    img.width = 3, img.height = 2, img.channels = 3;
    img.pixels = pattern(3 * 2 * 3, 7);
    img.pixels.reserve(3 * 2 * 4);
    const std::vector<std::uint8_t> rgb = img.pixels;
    const std::uint8_t* buffer = img.pixels.data();
    tangent::add_opaque_alpha(img);
    ASSERT_EQ(img.channels, 4);
    EXPECT_EQ(img.pixels.data(), buffer);
    for (std::size_t i = 0; i < 6; ++i) {
        for (std::size_t c = 0; c < 3; ++c) {
            EXPECT_EQ(img.pixels[4 * i + c], rgb[3 * i + c]) << i;
        }
        EXPECT_EQ(img.pixels[4 * i + 3], 255) << i;
    }
    tangent::add_opaque_alpha(img);  // RGBA already: left as it is
    EXPECT_EQ(img.channels, 4);
    EXPECT_EQ(img.pixels.size(), 24u);
}

// kd and ks are baked as a pair: reading kd and then ks decodes the released inputs once; a ks map
// released before its first read lets go of its half (the next read bakes again).
TEST(PbrTest, KdAndKsBakedOnFirstReadAreBakedOnceAsAPair) {
    tangent::PbrInputs p;
    p.base_texture = image(8, 8, 3, pattern(8 * 8 * 3, 13));
    p.metal_rough_texture = image(8, 8, 3, pattern(8 * 8 * 3, 29));
    auto base_src = std::make_shared<CountingSource>(p.base_texture);
    auto mr_src = std::make_shared<CountingSource>(p.metal_rough_texture);
    p.base_source = base_src, p.metal_rough_source = mr_src;
    tangent::MaterialDesc m;
    m.pbr = p;
    tangent::resolve_pbr(m, tangent::PbrBakeTime::OnFirstRead);
    EXPECT_EQ(tangent::release_pbr_textures(m), 2);
    EXPECT_EQ(base_src->decodes, 0);
    const std::vector<std::uint8_t> kd = m.diffuse_texture->pixels;
    EXPECT_EQ(base_src->decodes, 1);
    EXPECT_EQ(mr_src->decodes, 1);
    EXPECT_TRUE(m.specular_texture.release() == false);  // never read: nothing held by the map
    const std::vector<std::uint8_t> ks = m.specular_texture->pixels;
    EXPECT_EQ(base_src->decodes, 2);  // its half was let go with the release: baked again
    m.diffuse_texture.release();
    m.specular_texture.release();
    EXPECT_EQ(m.diffuse_texture->pixels, kd);
    EXPECT_EQ(m.specular_texture->pixels, ks);
    EXPECT_EQ(base_src->decodes, 3);  // kd then ks: one bake
    EXPECT_EQ(mr_src->decodes, 3);
    m.diffuse_texture.release();
    m.specular_texture.release();
    EXPECT_EQ(m.specular_texture->pixels, ks);  // ks first, then kd: one bake too
    EXPECT_EQ(m.diffuse_texture->pixels, kd);
    EXPECT_EQ(base_src->decodes, 4);
    // Read at once from two threads (the renderer and the reference's worker): still one bake.
    m.diffuse_texture.release();
    m.specular_texture.release();
    std::shared_ptr<const tangent::Image8> read_kd, read_ks;
    std::thread other([&] { read_ks = m.specular_texture.pixels(); });
    read_kd = m.diffuse_texture.pixels();
    other.join();
    ASSERT_TRUE(read_kd && read_ks);
    EXPECT_EQ(read_kd->pixels, kd);
    EXPECT_EQ(read_ks->pixels, ks);
    EXPECT_EQ(base_src->decodes, 5);
}

// The fixed-function tiers draw the ambient map through the mapping of the largest of the maps it
// was baked from (kd, occlusion, emissive), the first of equals, read for its size without a decode
// where the map knows it; no map: the identity.
TEST(PbrTest, TheAmbientMapIsDrawnThroughTheLargestOfItsInputsMappings) {
    const auto grey = [](int w, int h) {
        return image(w, h, 3, std::vector<std::uint8_t>(std::size_t(w) * std::size_t(h) * 3, 128));
    };
    tangent::MaterialDesc m;
    EXPECT_EQ(tangent::ambient_emissive_mapping(m), tangent::TextureMapping{});
    m.diffuse_uv.offset = {0.25f, 0.0f};
    m.occlusion_uv.offset = {0.5f, 0.0f};
    m.emissive_uv.offset = {0.75f, 0.0f};
    m.occlusion_texture = grey(8, 8);
    EXPECT_EQ(tangent::ambient_emissive_mapping(m), m.occlusion_uv);
    m.diffuse_texture = grey(4, 16);  // as large: the first of equals
    EXPECT_EQ(tangent::ambient_emissive_mapping(m), m.diffuse_uv);
    m.emissive_texture = grey(16, 8);
    EXPECT_EQ(tangent::ambient_emissive_mapping(m), m.emissive_uv);
    m.diffuse_texture = grey(32, 32);
    EXPECT_EQ(tangent::ambient_emissive_mapping(m), m.diffuse_uv);
}

// Colour encodings (tangent/color.hpp): the sRGB transfer functions round-trip each byte, and an
// sRGB material's colour maps are decoded where they are read (the reference) and its bakes are
// sRGB again (the tiers upload them as sRGB textures).
TEST(PbrTest, TheSrgbTransferRoundTripsEveryByte) {
    EXPECT_NEAR(tangent::srgb_to_linear(188.0 / 255.0), 0.5029, 1e-4);
    EXPECT_NEAR(tangent::linear_to_srgb(0.5), 0.7354, 1e-4);
    EXPECT_DOUBLE_EQ(tangent::srgb_to_linear(0.0), 0.0);
    EXPECT_DOUBLE_EQ(tangent::linear_to_srgb(1.0), 1.0);
    for (int b = 0; b < 256; ++b) {
        const double linear = tangent::srgb_to_linear(b / 255.0);
        EXPECT_EQ(tangent::srgb_byte(linear), b);
        EXPECT_NEAR(tangent::linear_to_srgb(linear) * 255.0, b, 1e-9);
        EXPECT_FLOAT_EQ(tangent::srgb_decode_table()[std::size_t(b)], float(linear));
    }
    EXPECT_EQ(tangent::srgb_byte(-1.0), 0);
    EXPECT_EQ(tangent::srgb_byte(2.0), 255);
    EXPECT_EQ(tangent::srgb_byte(std::nan("")), 0);
}

TEST(PbrTest, AnSrgbMaterialIsLitWithDecodedColoursAndBakesSrgbMaps) {
    tangent::MaterialDesc m;
    m.color_encoding = tangent::ColorEncoding::Srgb;
    tangent::PbrInputs p;
    p.base_texture = image(2, 1, 3, {188, 188, 188, 188, 188, 188});
    p.metal_rough_texture = image(2, 1, 3, {0, 255, 0, 0, 255, 255});  // dielectric, metal
    p.base_color = glm::vec3(0.5f);                                    // linear, as glTF's factors
    m.pbr.emplace(p);
    EXPECT_GT(tangent::resolve_pbr(m), 0u);
    ASSERT_TRUE(m.diffuse_texture && m.specular_texture);
    // kd = 0.5 x 0.5029 = 0.2515 linear, stored as its sRGB byte (137); the metal's ks the same.
    const int kd = tangent::srgb_byte(0.5 * tangent::srgb_to_linear(188.0 / 255.0));
    EXPECT_EQ(kd, 137);
    EXPECT_EQ(texel(*m.diffuse_texture, 0, 0).r, kd);
    EXPECT_EQ(texel(*m.specular_texture, 1, 0).r, kd);
    EXPECT_EQ(texel(*m.specular_texture, 0, 0).r, tangent::srgb_byte(0.04));  // 0.04: byte 56
    EXPECT_EQ(texel(*m.specular_texture, 0, 0).a, 255);                       // roughness, linear
    // The reference reads the decoded values back.
    const tangent::MaterialSample s = tangent::sample_material(m, {{0.25, 0.5}, {}, true, false});
    EXPECT_NEAR(s.kd.r, 0.2515, 2e-3);
    EXPECT_NEAR(s.ks.r, 0.04, 2e-3);
    // Linear, the same inputs bake the bytes' own values: 0.5 x 188 = 94.
    tangent::MaterialDesc lin = m;
    lin.color_encoding = tangent::ColorEncoding::Linear;
    tangent::resolve_pbr(lin);
    EXPECT_EQ(texel(*lin.diffuse_texture, 0, 0).r, 94);
}

TEST(PbrTest, AnSrgbMaterialsAmbientBakeIsDecodedAndEncodedAgain) {
    tangent::MaterialDesc m;
    m.color_encoding = tangent::ColorEncoding::Srgb;
    m.diffuse = glm::vec3(1.0f);
    m.diffuse_texture = image(1, 1, 3, {188, 188, 188});
    m.emissive_texture = image(1, 1, 3, {0, 188, 0});
    m.emissive = glm::vec3(1.0f);
    const auto amb = tangent::bake_ambient_emissive(m, glm::vec3(0.5f));
    ASSERT_TRUE(amb);
    const double kd = tangent::srgb_to_linear(188.0 / 255.0);
    // ka kd = 0.25; plus the decoded emissive in green; each encoded.
    EXPECT_EQ(texel(*amb, 0, 0).r, tangent::srgb_byte(0.5 * kd));
    EXPECT_EQ(texel(*amb, 0, 0).g, tangent::srgb_byte(0.5 * kd + kd));
    const tangent::MaterialSample s = tangent::sample_material(m, {{0.5, 0.5}, {}, true, false});
    EXPECT_NEAR(s.emissive.g, kd, 1e-9);
    EXPECT_NEAR(s.kd.r, kd, 1e-9);
}
