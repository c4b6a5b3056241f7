// glTF scenes through the demo, every tier: the scene graph plans, the renderer draws.
#include "../unit/gltf_fixture.hpp"
#include "subprocess.hpp"

#include <tangent/image.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace fx = gltf_fixture;

namespace {
const std::string& kClean = testutil::kCleanEnv;
}

TEST(GltfGLTest, TheDemoRendersAGltfSceneThroughEveryTier) {
    const auto d = fx::dir("demo");
    const auto scene = fx::write(d, "scene");
    for (const char* tier : {"perpixel", "dot3", "gouraud"}) {
        const auto png = d / (std::string(tier) + ".png");
        const auto json = d / (std::string(tier) + ".json");
        const auto r = testutil::run(
            kClean,
            testutil::bin("tangent-demo") + " --headless --frames 2 --size 320x240 --scene " +
                scene.string() + " --technique " + tier + " --screenshot " + png.string() +
                " --report " + json.string(),
            true);
        ASSERT_EQ(r.exit_code, 0) << tier << "\n" << r.output;
        std::ifstream in(json);
        const auto j = nlohmann::json::parse(in);
        EXPECT_TRUE(j["gl_errors"].empty()) << tier;
        EXPECT_EQ(j["materials"][0]["name"], "tile");
        EXPECT_EQ(j["materials"][0]["technique"], tier);
        EXPECT_EQ(j["scene"]["nodes"], 4);
        EXPECT_EQ(j["scene"]["lights_used"], 1);
        EXPECT_GE(j["scene"]["nodes_visible"].get<int>(), 1);
        EXPECT_GT(j["materials"][0]["passes"].get<int>(), 0);
        auto img = tangent::load_image8(png.string());
        ASSERT_TRUE(img) << img.error();
        int lit = 0;
        for (int y = 0; y < img->height; ++y) {
            for (int x = 0; x < img->width; ++x) {
                lit += img->at(x, y)[0] > 100 ? 1 : 0;
            }
        }
        EXPECT_GT(lit, 320 * 240 / 20) << tier << ": the quad should be lit";
        // The mirrored instance sits below: its pixels must be drawn (front faces kept).
        int lit_below = 0;
        for (int y = img->height * 9 / 10; y < img->height; ++y) {
            for (int x = 0; x < img->width; ++x) {
                lit_below += img->at(x, y)[0] > 60 ? 1 : 0;
            }
        }
        EXPECT_GT(lit_below, 100) << tier << ": the mirrored node is missing";
    }
    std::filesystem::remove_all(d);
}

TEST(GltfGLTest, ABadSceneIsAnErrorNamingTheFile) {
    const auto d = fx::dir("demobad");
    fx::Quad q;
    q.indices[0] = 99;
    const auto scene = fx::write(d, "broken", q);
    const auto r = testutil::run(
        kClean, testutil::bin("tangent-demo") + " --headless --frames 1 --scene " + scene.string(),
        true);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("broken.gltf"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("index 0 is 99"), std::string::npos) << r.output;
    std::filesystem::remove_all(d);
}
