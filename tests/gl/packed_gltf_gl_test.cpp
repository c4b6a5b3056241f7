// glTF as the pipeline tools write it (issue 30, DESIGN §15): the generated test assets run
// through Debian's gltfpack (quantized: KHR_mesh_quantization with its dequantization in the node
// transforms and KHR_texture_transform on the UVs; -noq; -cc: EXT_meshopt_compression, as .gltf
// and .glb) draw as the original does, in every tier.
#include "generated_assets.hpp"
#include "headless_gl.hpp"
#include "subprocess.hpp"

#include <tangent/gltf.hpp>
#include <tangent/scene.hpp>
#include <tangent/scene_assembly.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using tangent::Tier;

namespace {

constexpr int kW = 160, kH = 120;

const fs::path& assets() {
    static const fs::path dir = testutil::generated_assets("tangent-packed-assets");
    return dir;
}

// gltfpack's variant of asset `name` with `flags`, beside the original (gltfpack keeps image URIs
// as they are); its path.
fs::path packed(const std::string& name, const std::string& flags, const std::string& out) {
    const fs::path dir = assets() / name;
    const fs::path to = dir / out;
    const auto r = testutil::run("", "gltfpack " + flags + " -i " +
                                         (dir / (name + ".gltf")).string() + " -o " + to.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return to;
}

// draco_transcoder's Draco-compressed variant of asset `name`, beside the original.
fs::path transcoded(const std::string& name, const std::string& out) {
    const fs::path dir = assets() / name;
    const fs::path to = dir / out;
    const auto r = testutil::run(
        "", "draco_transcoder -i " + (dir / (name + ".gltf")).string() + " -o " + to.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return to;
}

struct Drawn {
    tangent::Image8 image;
    std::vector<std::string> warnings;
    std::vector<std::string> extensions;
    tangent::CameraDesc camera;
};

// `camera`: the view to draw from instead of the file's (draco_transcoder drops cameras).
Drawn draw(const fs::path& file, Tier tier, const tangent::CameraDesc* camera = nullptr) {
    Drawn d;
    testutil::HeadlessGl gl({kW, kH});
    auto g = tangent::load_gltf(file.string());
    EXPECT_TRUE(g) << (g ? "" : g.error());
    if (!gl.ctx || !g) {
        return d;
    }
    d.warnings = g->warnings;
    d.extensions = g->extensions_used;
    auto r = gl.renderer_for(tier);
    tangent::Scene scene;
    tangent::instantiate_gltf(*g, *r, scene);
    scene.update();
    tangent::FrameDesc f = scene.frame(kW, kH);
    if (camera) {
        f.camera = *camera;
    }
    d.camera = f.camera;
    f.ambient = glm::vec3(0.15f);
    r->render(f);
    d.image = gl.ctx->read_pixels();
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    return d;
}

bool uses(const Drawn& d, const std::string& ext) {
    return std::find(d.extensions.begin(), d.extensions.end(), ext) != d.extensions.end();
}

}  // namespace

// Goal: each variant within RMSE 0.005 of the original in every tier. Draco's variant is drawn from
// the original's camera (draco_transcoder 1.5.5 drops the file's cameras).
TEST(PackedGltfGLTest, GltfpacksVariantsDrawAsTheOriginalInEveryTier) {
    const struct {
        const char* flags;  // gltfpack's; "draco": draco_transcoder
        const char* out;
        const char* extension;  // one the variant must use
    } variants[] = {{"draco", "draco.gltf", "KHR_draco_mesh_compression"},
                    {"", "quantized.gltf", "KHR_mesh_quantization"},
                    {"-noq", "noq.gltf", ""},
                    {"-cc", "meshopt.gltf", "EXT_meshopt_compression"},
                    {"-cc", "meshopt.glb", "EXT_meshopt_compression"}};
    for (const char* name : {"tile", "spheres", "crevice", "foliage"}) {
        for (const auto& v : variants) {
            const fs::path file = std::string(v.flags) == "draco" ? transcoded(name, v.out)
                                                                  : packed(name, v.flags, v.out);
            for (const Tier tier : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
                SCOPED_TRACE(std::string(name) + " " + v.out + " in " +
                             std::string(tangent::tier_name(tier)));
                const Drawn original = draw(assets() / name / (std::string(name) + ".gltf"), tier);
                const Drawn variant = draw(file, tier, &original.camera);
                ASSERT_EQ(variant.image.width, kW);
                EXPECT_TRUE(variant.warnings.empty()) << variant.warnings.front();
                if (*v.extension) {
                    EXPECT_TRUE(uses(variant, v.extension));
                }
                const double rmse = tangent::compare_images(variant.image, original.image).rmse;
                std::printf("%s %s, %s: RMSE %.4f against the original\n", name, v.out,
                            std::string(tangent::tier_name(tier)).c_str(), rmse);
                EXPECT_LT(rmse, 0.005);
            }
        }
    }
}
