// tangent-make-test-assets' glTF files (metal and dielectric spheres, an occlusion-heavy crevice,
// MASK foliage, a BLEND pane, a transformed tile with TEXCOORD_1 and COLOR_0, an animated
// hierarchy, a spot light), loaded as a game would and drawn in every tier against the CPU
// reference of the same frame. GltfValidatorTest runs the Khronos validator on them.
#include "generated_assets.hpp"
#include "headless_gl.hpp"
#include "subprocess.hpp"

#include <tangent/frame_reference.hpp>
#include <tangent/gltf.hpp>
#include <tangent/scene_assembly.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;
using tangent::Tier;

namespace {

constexpr int kW = 160, kH = 120;

const fs::path& assets() {
    static const fs::path dir = testutil::generated_assets("tangent-test-assets");
    return dir;
}

struct Drawn {
    tangent::Image8 image, reference;          // sRGB output, as instantiate_gltf sets it
    tangent::Image8 linear, linear_reference;  // the same frame with linear output (also_linear)
    std::vector<std::string> warnings;
};

// Asset `name` in `tier` at animation time `t` (its first animation, when it has one);
// `also_linear`: drawn a second time with linear output.
Drawn draw(const std::string& name, Tier tier, double t = 0.0, bool also_linear = false) {
    Drawn d;
    testutil::HeadlessGl gl({kW, kH});
    EXPECT_TRUE(gl.ctx);
    auto g = tangent::load_gltf((assets() / name / (name + ".gltf")).string());
    EXPECT_TRUE(g) << (g ? "" : g.error());
    if (!gl.ctx || !g) {
        return d;
    }
    d.warnings = g->warnings;
    auto r = gl.renderer_for(tier);
    tangent::Scene scene;
    const tangent::GltfInstance inst = tangent::instantiate_gltf(*g, *r, scene);
    if (!g->animations.empty()) {
        EXPECT_TRUE(tangent::animate_gltf(*g, inst, scene, 0, t));
    }
    scene.update();
    tangent::FrameDesc f = scene.frame(kW, kH);
    f.ambient = glm::vec3(0.15f);
    r->render(f);
    d.image = gl.ctx->read_pixels();
    d.reference = testutil::reference_of(f, *r);
    if (also_linear) {
        f.output = tangent::ColorEncoding::Linear;
        r->render(f);
        d.linear = gl.ctx->read_pixels();
        d.linear_reference = testutil::reference_of(f, *r);
    }
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    const std::string shot = name + "_" + std::string(tangent::tier_name(tier));
    testutil::save_if_asked("TANGENT_ASSET_SHOTS", shot, d.image);
    testutil::save_if_asked("TANGENT_ASSET_SHOTS", shot + "_reference", d.reference);
    return d;
}

double rmse(const tangent::Image8& a, const tangent::Image8& b) {
    return tangent::compare_images(a, b).rmse;
}

// Budgets per asset and tier: about 1.5x what was measured here (README, "glTF test assets"), in
// the order perpixel, dot3, gouraud, with linear output. What the fixed-function tiers approximate
// shows: the bands of roughness of the spheres under one m per material, dot3's per-vertex spot,
// gouraud's per-vertex lighting. The same frames encoded to sRGB (as glTF scenes are drawn) are
// held to kSrgbBudgets: the encoding's slope near black (12.92) magnifies a dark pixel's
// difference, at silhouettes and the edges of highlights.
struct Budget {
    const char* asset;
    double perpixel, dot3, gouraud;
};
constexpr Budget kBudgets[] = {{"spheres", 0.004, 0.22, 0.19}, {"crevice", 0.002, 0.006, 0.028},
                               {"foliage", 0.01, 0.09, 0.032}, {"pane", 0.002, 0.083, 0.063},
                               {"tile", 0.002, 0.105, 0.051},  {"hierarchy", 0.002, 0.034, 0.002},
                               {"spot", 0.002, 0.125, 0.108}};

constexpr Budget kSrgbBudgets[] = {
    {"spheres", 0.008, 0.23, 0.20},   {"crevice", 0.002, 0.003, 0.016},
    {"foliage", 0.005, 0.045, 0.017}, {"pane", 0.002, 0.042, 0.033},
    {"tile", 0.003, 0.047, 0.019},    {"hierarchy", 0.001, 0.017, 0.001},
    {"spot", 0.0011, 0.083, 0.086}};

double budget(const Budget& b, Tier t) {
    return t == Tier::PerPixel ? b.perpixel : t == Tier::Dot3 ? b.dot3 : b.gouraud;
}

}  // namespace

TEST(TestAssetsGLTest, EveryAssetLoadsCleanlyAndDrawsNearItsReferenceInEveryTier) {
    for (const Budget& b : kBudgets) {
        for (Tier tier : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
            SCOPED_TRACE(std::string(b.asset) + " in " + std::string(tangent::tier_name(tier)));
            const Drawn d = draw(b.asset, tier, 0.0, true);
            EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
            const double err = rmse(d.linear, d.linear_reference);
            const double srgb = rmse(d.image, d.reference);
            std::printf(
                "test asset %s, %s: RMSE %.4f against the reference (linear output), %.4f "
                "(sRGB)\n",
                b.asset, std::string(tangent::tier_name(tier)).c_str(), err, srgb);
            EXPECT_LT(err, budget(b, tier));
            EXPECT_LT(srgb, budget(kSrgbBudgets[&b - kBudgets], tier));
            // Something is drawn: the reference is not the clear colour everywhere.
            tangent::Image8 clear = d.reference;
            for (std::size_t i = 0; i < clear.pixels.size(); i += 4) {
                std::copy_n(clear.pixels.begin(), 4, clear.pixels.begin() + std::ptrdiff_t(i));
            }
            EXPECT_GT(rmse(d.reference, clear), 0.03);
        }
    }
}

// The hierarchy moves with its clock: a pose at t = 1 differs from t = 0, in the tiers and the
// reference alike.
TEST(TestAssetsGLTest, TheAnimatedHierarchyMovesWithItsClock) {
    const Drawn a = draw("hierarchy", Tier::PerPixel, 0.0);
    const Drawn b = draw("hierarchy", Tier::PerPixel, 1.0);
    EXPECT_GT(rmse(a.image, b.image), 0.02);
    EXPECT_GT(rmse(a.reference, b.reference), 0.02);
    EXPECT_LT(rmse(b.image, b.reference), 0.005);  // measured 0.0032
}

namespace {

// Asset `name` lit by instantiate_gltf's default rig (a key light fixed to the view, the studio
// environment), in `tier`, with its CPU reference.
struct Rigged {
    Drawn drawn;
    tangent::FrameDesc frame;
};
// `file`: another glTF than the generated asset `name`'s.
Rigged draw_rigged(const std::string& name, Tier tier, std::string file = {}) {
    Rigged out;
    testutil::HeadlessGl gl({kW, kH});
    EXPECT_TRUE(gl.ctx);
    if (file.empty()) {
        file = (assets() / name / (name + ".gltf")).string();
    }
    auto g = tangent::load_gltf(file);
    EXPECT_TRUE(g) << (g ? "" : g.error());
    if (!gl.ctx || !g) {
        return out;
    }
    auto r = gl.renderer_for(tier);
    tangent::Scene scene;
    tangent::GltfInstanceOptions rig;
    rig.default_lighting = true;
    const tangent::GltfInstance inst = tangent::instantiate_gltf(*g, *r, scene, rig);
    EXPECT_TRUE(scene.alive(inst.default_light) || inst.has_light);
    r->wait_for_environment(inst.default_environment);
    scene.update();
    out.frame = scene.frame(kW, kH);
    r->render(out.frame);
    out.drawn.image = gl.ctx->read_pixels();
    out.drawn.reference = testutil::reference_of(out.frame, *r);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    const std::string shot = name + "_rig_" + std::string(tangent::tier_name(tier));
    testutil::save_if_asked("TANGENT_ASSET_SHOTS", shot, out.drawn.image);
    testutil::save_if_asked("TANGENT_ASSET_SHOTS", shot + "_reference", out.drawn.reference);
    return out;
}

double luminance(const std::uint8_t* p) {
    return (0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]) / 255.0;
}

// The pixels inside the disc a sphere at `centre` of `radius` projects to (by its centre and
// a point `radius` to the side of it in view space).
std::vector<const std::uint8_t*> disc(const tangent::Image8& img, const tangent::FrameDesc& f,
                                      glm::dvec3 centre, double radius) {
    const glm::dvec4 c = f.camera.view * glm::dvec4(centre, 1.0);
    auto pixel = [&](glm::dvec4 v) {
        const glm::dvec4 p = f.camera.projection * v;
        return glm::dvec2((p.x / p.w * 0.5 + 0.5) * img.width,
                          (0.5 - p.y / p.w * 0.5) * img.height);
    };
    const glm::dvec2 at = pixel(c), side = pixel(c + glm::dvec4(radius, 0.0, 0.0, 0.0));
    const double r = glm::length(side - at) * 0.9;  // inside the rim
    std::vector<const std::uint8_t*> out;
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            if (glm::length(glm::dvec2(x + 0.5, y + 0.5) - at) < r) {
                out.push_back(img.at(x, y));
            }
        }
    }
    return out;
}

double mean_luminance(const std::vector<const std::uint8_t*>& px) {
    double sum = 0.0;
    for (const std::uint8_t* p : px) {
        sum += luminance(p);
    }
    return px.empty() ? 0.0 : sum / double(px.size());
}

}  // namespace

// The default rig's level (DESIGN §14: fixed by key_light_intensity's rule and the studio's mean
// radiance, not by these figures): a white Lambertian sphere is bright and clips almost nowhere,
// in every tier.
TEST(TestAssetsGLTest, UnderTheDefaultRigAWhiteLambertianSphereIsBrightAndDoesNotClip) {
    for (Tier tier : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        const Rigged r = draw_rigged("lambert", tier);
        const auto px = disc(r.drawn.image, r.frame, glm::dvec3(0.0), 1.0);
        ASSERT_FALSE(px.empty());
        std::size_t clipped = 0;
        for (const std::uint8_t* p : px) {
            clipped += std::max({p[0], p[1], p[2]}) >= 252 ? 1 : 0;
        }
        const double clip = double(clipped) / double(px.size());
        const double err = rmse(r.drawn.image, r.drawn.reference);
        std::printf(
            "lambert sphere under the default rig, %s: mean %.3f (sRGB), %.2f%% of its "
            "pixels clipped, RMSE %.4f against the reference\n",
            std::string(tangent::tier_name(tier)).c_str(), mean_luminance(px), 100.0 * clip, err);
        // sRGB output (instantiate_gltf's): measured 0.608 in each tier.
        EXPECT_GT(mean_luminance(px), 0.5);
        EXPECT_LT(mean_luminance(px), 0.7);
        EXPECT_LT(clip, 0.01);  // measured 0
    }
}

// The metal/rough spheres grid under the default rig: the fully metallic row is lit in every
// tier (the environment's reflection), the fixed-function tiers stay near perpixel, perpixel near
// the reference (the SH and the prefilter included).
TEST(TestAssetsGLTest, UnderTheDefaultRigTheMetalSpheresAreLitInEveryTier) {
    const Rigged pp = draw_rigged("grid", Tier::PerPixel);
    const double pp_err = rmse(pp.drawn.image, pp.drawn.reference);
    for (Tier tier : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        const Rigged r = tier == Tier::PerPixel ? pp : draw_rigged("grid", tier);
        double metal = 0.0;
        for (int col = 0; col < 5; ++col) {
            metal += mean_luminance(
                         disc(r.drawn.image, r.frame, glm::dvec3(col - 2.0, -2.0, 0.0), 0.4)) /
                     5.0;
        }
        const double to_perpixel = rmse(r.drawn.image, pp.drawn.image);
        const double err = rmse(r.drawn.image, r.drawn.reference);
        std::printf(
            "metal spheres grid under the default rig, %s: metal row mean luminance %.3f, "
            "RMSE %.4f against perpixel, %.4f against the reference\n",
            std::string(tangent::tier_name(tier)).c_str(), metal, to_perpixel, err);
        EXPECT_GT(metal, 0.2);         // measured 0.34 in each tier
        EXPECT_LT(to_perpixel, 0.06);  // measured 0.0047 (dot3), 0.0055 (gouraud)
    }
    EXPECT_LT(pp_err, 0.03);  // measured 0.0047
}

// The goal's helmet-like asset: the showcase (`assets/scenes/panels`: metal/rough panels, metal
// and dielectric, with its own lights) under the rig's studio is bright and nearly nothing of it
// is black, in every tier (sRGB; before the environment its metal panels were black).
TEST(TestAssetsGLTest, UnderTheDefaultRigTheShowcaseAssetIsBrightInEveryTier) {
    const std::string file = std::string(TANGENT_SOURCE_DIR) + "/assets/scenes/panels/asset.gltf";
    for (Tier tier : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        const Rigged r = draw_rigged("panels", tier, file);
        const tangent::Image8& img = r.drawn.image;
        ASSERT_GT(img.width, 0);
        const std::uint8_t* clear = img.at(0, 0);
        std::vector<const std::uint8_t*> px;
        for (int y = 0; y < img.height; ++y) {
            for (int x = 0; x < img.width; ++x) {
                if (!std::equal(img.at(x, y), img.at(x, y) + 3, clear)) {
                    px.push_back(img.at(x, y));
                }
            }
        }
        ASSERT_GT(px.size(), std::size_t(img.width * img.height / 10));
        const double dark =
            double(std::count_if(px.begin(), px.end(),
                                 [](const std::uint8_t* p) { return luminance(p) < 0.05; })) /
            double(px.size());
        std::printf(
            "showcase asset under the default rig, %s: mean luminance %.3f (sRGB), %.2f%% "
            "of its pixels below 0.05, RMSE %.4f against the reference\n",
            std::string(tangent::tier_name(tier)).c_str(), mean_luminance(px), 100.0 * dark,
            rmse(img, r.drawn.reference));
        EXPECT_GE(mean_luminance(px), 0.25);
        EXPECT_LT(dark, 0.05);
    }
}

// KHR_materials_pbrSpecularGlossiness with its textures: the spec/gloss twin of a textured
// metal/rough bottle (diffuse = base (1 - metal), specular = mix(0.04, base, metal), glossiness
// 1 - roughness, per texel) draws as the bottle does in every tier (goal RMSE 0.03); before, its
// diffuseTexture and specularGlossinessTexture were dropped and it drew plain white.
TEST(TestAssetsGLTest, TheSpecGlossTwinDrawsAsItsMetalRoughTwinInEveryTier) {
    for (Tier tier : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        const Drawn mr = draw("bottle", tier);
        const Drawn sg = draw("bottle_sg", tier);
        EXPECT_TRUE(sg.warnings.empty()) << sg.warnings.front();
        const double err = rmse(sg.image, mr.image);
        const double ref = rmse(sg.reference, mr.reference);
        std::printf(
            "spec/gloss bottle, %s: RMSE %.4f against its metal/rough twin (references: "
            "%.4f)\n",
            std::string(tangent::tier_name(tier)).c_str(), err, ref);
        EXPECT_LT(err, 0.03);
        EXPECT_LT(ref, 0.03);
    }
}
