// tangent-make-test-assets' glTF files (metal and dielectric spheres, an occlusion-heavy crevice,
// MASK foliage, a BLEND pane, a transformed tile with TEXCOORD_1 and COLOR_0, an animated
// hierarchy, a spot light), loaded as a game would and drawn in every tier against the CPU
// reference of the same frame. GltfValidatorTest runs the Khronos validator on them.
#include "headless_gl.hpp"
#include "scratch.hpp"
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
    static const fs::path dir = [] {
        const fs::path d = testutil::scratch_folder("tangent-test-assets");
        const auto r =
            testutil::run("", testutil::bin("tangent-make-test-assets") + " " + d.string());
        EXPECT_EQ(r.exit_code, 0) << r.output;
        return d;
    }();
    return dir;
}

struct Drawn {
    tangent::Image8 image, reference;
    std::vector<std::string> warnings;
};

// Asset `name` in `tier` at animation time `t` (its first animation, when it has one).
Drawn draw(const std::string& name, Tier tier, double t = 0.0) {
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
// the order perpixel, dot3, gouraud. What the fixed-function tiers approximate shows: the bands of
// roughness of the spheres under one m per material, dot3's per-vertex spot, gouraud's per-vertex
// lighting.
struct Budget {
    const char* asset;
    double perpixel, dot3, gouraud;
};
constexpr Budget kBudgets[] = {{"spheres", 0.004, 0.22, 0.19}, {"crevice", 0.002, 0.006, 0.028},
                               {"foliage", 0.01, 0.09, 0.032}, {"pane", 0.002, 0.083, 0.063},
                               {"tile", 0.002, 0.105, 0.051},  {"hierarchy", 0.002, 0.034, 0.002},
                               {"spot", 0.002, 0.125, 0.108}};

double budget(const Budget& b, Tier t) {
    return t == Tier::PerPixel ? b.perpixel : t == Tier::Dot3 ? b.dot3 : b.gouraud;
}

}  // namespace

TEST(TestAssetsGLTest, EveryAssetLoadsCleanlyAndDrawsNearItsReferenceInEveryTier) {
    for (const Budget& b : kBudgets) {
        for (Tier tier : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
            SCOPED_TRACE(std::string(b.asset) + " in " + std::string(tangent::tier_name(tier)));
            const Drawn d = draw(b.asset, tier);
            EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
            const double err = rmse(d.image, d.reference);
            std::printf("test asset %s, %s: RMSE %.4f against the reference\n", b.asset,
                        std::string(tangent::tier_name(tier)).c_str(), err);
            EXPECT_LT(err, budget(b, tier));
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
