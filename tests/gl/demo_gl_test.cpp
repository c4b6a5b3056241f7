#include "scratch.hpp"
#include "subprocess.hpp"

#include <tangent/environment.hpp>
#include <tangent/gltf.hpp>
#include <tangent/image.hpp>
#include <tangent/three_spheres.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>

namespace fs = std::filesystem;

namespace {
const std::string& kClean = testutil::kCleanEnv;

fs::path scratch(const char* name) {
    return testutil::scratch_folder("tangent-demo-test") / name;
}
}  // namespace

// The benchmark scene and what the report says the driver was handed (DESIGN §9).
TEST(DemoGLTest, ACrowdReportsDrawCallsUploadsAndTheWarmUp) {
    for (const char* tier : {"perpixel", "dot3", "gouraud"}) {
        const fs::path json = scratch((std::string("crowd_") + tier + ".json").c_str());
        const auto r = testutil::run(
            kClean, testutil::bin("tangent-demo") + " --headless --frames 10 --size 320x180" +
                        " --scene crowd:30:10 --technique " + tier + " --report " + json.string());
        ASSERT_EQ(r.exit_code, 0) << r.output;
        std::ifstream in(json);
        const auto j = nlohmann::json::parse(in);
        EXPECT_EQ(j["scene"]["path"], "crowd:30:10");
        ASSERT_EQ(j["materials"].size(), 3u);  // crowd_0..2, all drawn by the forced tier
        for (const auto& m : j["materials"]) {
            EXPECT_EQ(m["technique"], tier) << m.dump();
            EXPECT_GT(m["passes"].get<int>(), 0) << m.dump();
        }
        EXPECT_EQ(j["warmup_frames"], 2);
        EXPECT_GT(j["first_frame_ms"].get<double>(), 0.0);
        EXPECT_GT(j["peak_rss_bytes"].get<double>(), 1e6);
        // A tenth of the 10 frames each: the soak's readings.
        ASSERT_EQ(j["memory_samples"].size(), 10u);
        EXPECT_EQ(j["memory_samples"][9]["frame"], 10);
        EXPECT_GT(j["memory_samples"][9]["rss_anon_bytes"].get<double>(), 1e6);
        EXPECT_GT(j["memory_samples"][9]["gl_objects"].get<int>(), 0);
        const auto& s = j["stats"];
        if (std::string(tier) == "perpixel") {
            EXPECT_EQ(s["draw_calls"].get<int>(), 3);  // one instanced run per material
        } else {
            EXPECT_GE(s["draw_calls"].get<int>(), 30) << tier;
        }
        EXPECT_GT(s["buffer_bytes"].get<std::size_t>(), 0u);
        // The light orbits and 3 of the 30 nodes turn: dot3 streams the recomputed pairs' vectors
        // every frame, perpixel the turned nodes' instance matrices; gouraud hands the driver
        // nothing new after the first frame.
        const std::size_t uploaded = s["bytes_uploaded"];
        EXPECT_EQ(uploaded > 0, std::string(tier) != "gouraud") << uploaded;
        if (std::string(tier) == "perpixel") {
            EXPECT_LE(uploaded, 30u * 16 * sizeof(float));
        }
        EXPECT_TRUE(j["gl_errors"].empty());
    }
}

// A game asset with five textures (tangent-make-asset): the report says what holds its memory. The
// base colour and metal/rough images are decoded at load for the bake's size and roughness and let
// go; kd and ks are baked from them, and the other maps decoded, when first read (an upload); once
// drawn, every map is released
// (RendererDesc::release_uploaded_images: GL holds what was uploaded; the occlusion map, which
// perpixel does not read without an ambient, is never decoded) and only the encoded bytes stay. The
// renderer's textures hold exactly the full mip chains of what perpixel samples without an ambient
// (kd, normal, ks with roughness, emissive).
TEST(DemoGLTest, AHeavyAssetReportsWhatHoldsItsMemory) {
    const fs::path dir = scratch("asset"), json = scratch("asset.json");
    auto made = testutil::run(kClean, testutil::bin("tangent-make-asset") + " " + dir.string() +
                                          " --size 256 --segments 16");
    ASSERT_EQ(made.exit_code, 0) << made.output;
    const auto r = testutil::run(
        kClean, testutil::bin("tangent-demo") + " --headless --frames 5 --size 160x90 --scene " +
                    (dir / "asset.gltf").string() +
                    " --technique perpixel --environment none --report " + json.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(json);
    const auto j = nlohmann::json::parse(in);
    const std::size_t texels = 256 * 256;
    // Without an environment (--environment none: the default rig's key light alone), so that the
    // occlusion map, which weights only the ambient and environment terms, is not read.
    // Nothing decoded is held after the frames; the five PNGs are (less than their pixels: base,
    // metal/rough, normal and emissive RGB, occlusion grey), each once.
    EXPECT_EQ(j["image_bytes"].get<std::size_t>(), 0u);
    EXPECT_GT(j["image_source_bytes"].get<std::size_t>(), 0u);
    EXPECT_LT(j["image_source_bytes"].get<std::size_t>(), texels * (4 * 3 + 1));
    bool found = false;  // the asset's material: its baked kd (RGB) and ks (RGBA) maps, released
    for (const auto& m : j["materials"]) {
        if (m["baked_bytes"].get<std::size_t>() > 0) {
            EXPECT_EQ(m["baked_bytes"].get<std::size_t>(), texels * (3 + 4)) << m.dump();
            found = true;
        }
    }
    EXPECT_TRUE(found) << j["materials"].dump();
    std::size_t chain = 0;  // texels of a full chain
    for (int s = 256; s >= 1; s /= 2) {
        chain += std::size_t(s) * std::size_t(s);
    }
    EXPECT_EQ(j["stats"]["texture_bytes"].get<std::size_t>(), chain * (3 + 3 + 4 + 3));
    // --compress-textures: kd, emissive (DXT1: half a byte a texel), ks (DXT5) and the normal map
    // (RGTC2: a byte each) in blocks; the CPU images released as before.
    const fs::path packed = scratch("asset-packed.json");
    const auto rc = testutil::run(
        kClean, testutil::bin("tangent-demo") + " --headless --frames 5 --size 160x90 --scene " +
                    (dir / "asset.gltf").string() +
                    " --technique perpixel --environment none --compress-textures --report " +
                    packed.string());
    ASSERT_EQ(rc.exit_code, 0) << rc.output;
    std::ifstream pin(packed);
    const auto p = nlohmann::json::parse(pin);
    std::size_t blocks = 0;  // 4x4 blocks of a full chain, a level smaller than a block as one
    for (int s = 256; s >= 1; s /= 2) {
        blocks += std::size_t((s + 3) / 4) * std::size_t((s + 3) / 4);
    }
    EXPECT_EQ(p["stats"]["texture_bytes"].get<std::size_t>(), blocks * (8 + 8 + 16 + 16));
    EXPECT_EQ(p["image_bytes"], j["image_bytes"]);
    EXPECT_TRUE(p["gl_errors"].empty());
    // The panel drawn over the frames reads no map back (it shows sizes without decoding):
    // still none held. --keep-decoded-maps keeps the four perpixel read, each once: the occlusion
    // map is read only with an ambient, and a map nothing reads is never decoded.
    for (const char* flags : {" --panel", " --keep-decoded-maps"}) {
        const fs::path other = scratch("asset-other.json");
        const auto ro = testutil::run(
            kClean,
            testutil::bin("tangent-demo") + " --headless --frames 5 --size 640x360 --scene " +
                (dir / "asset.gltf").string() +
                " --technique perpixel --environment none --report " + other.string() + flags);
        ASSERT_EQ(ro.exit_code, 0) << ro.output;
        std::ifstream oin(other);
        const auto o = nlohmann::json::parse(oin);
        const bool keep = std::string(flags) == " --keep-decoded-maps";
        // Kept: normal and emissive RGB, kd RGB, ks RGBA.
        EXPECT_EQ(o["image_bytes"].get<std::size_t>(), keep ? texels * (3 + 3 + 3 + 4) : 0u)
            << flags;
        EXPECT_EQ(o["panel"].get<bool>(), !keep) << flags;
    }
    const double anon = j["rss_anon_bytes"], file = j["rss_file_bytes"];
    EXPECT_GT(anon, 1e6);
    EXPECT_GT(file, 1e6);
    EXPECT_LE(anon + file, j["peak_rss_bytes"].get<double>() * 1.001);
    // What the libraries hold before main() does anything: far from nothing, less than the peak.
    EXPECT_GT(j["startup_rss_bytes"].get<double>(), 1e6);
    EXPECT_LT(j["startup_rss_bytes"].get<double>(), j["peak_rss_bytes"].get<double>());
    // Once loaded, before the context: between the two.
    EXPECT_GE(j["loaded_rss_bytes"].get<double>(), j["startup_rss_bytes"].get<double>());
    EXPECT_LT(j["loaded_rss_bytes"].get<double>(), j["peak_rss_bytes"].get<double>());
    EXPECT_TRUE(j["gl_errors"].empty());
}

// tangent-lean-host links the renderer alone (Tangent::gl): no image library, glTF loader, UI or
// window comes with it, so next to nothing is resident when its main() starts (the demo, which
// links OpenImageIO, starts at about 129 MB here). A layer that pulled one of them into the
// renderer would show here. A bad flag is exit 2.
TEST(DemoGLTest, TheRendererAloneStartsSmall) {
    const auto r =
        testutil::run(kClean, testutil::bin("tangent-lean-host") + " --frames 5 --size 160x90");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    EXPECT_GT(j["startup_rss_bytes"].get<double>(), 0.0);
    EXPECT_LT(j["startup_rss_bytes"].get<double>(), 30e6);
    EXPECT_GT(j["peak_rss_bytes"].get<double>(), j["startup_rss_bytes"].get<double>());
    EXPECT_GT(j["frame_ms"].get<double>(), 0.0);
    const auto bad =
        testutil::run(kClean, testutil::bin("tangent-lean-host") + " --frames x", true);
    EXPECT_EQ(bad.exit_code, 2);
    EXPECT_NE(bad.output.find("--frames"), std::string::npos) << bad.output;
}

TEST(DemoGLTest, HeadlessRunWritesReportAndScreenshot) {
    const fs::path png = scratch("shot.png"), json = scratch("report.json");
    const auto r = testutil::run(kClean, testutil::bin("tangent-demo") +
                                             " --headless --frames 5 --size 320x180 --screenshot " +
                                             png.string() + " --report " + json.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("material 'bump_specular': perpixel: best tier available"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("frame_ms median"), std::string::npos);
    // Each tier line once: the summary does not repeat a reason the log has said.
    std::size_t said = 0;
    for (std::size_t at = r.output.find("perpixel: best tier available"); at != std::string::npos;
         at = r.output.find("perpixel: best tier available", at + 1)) {
        ++said;
    }
    EXPECT_EQ(said, 3u) << r.output;  // one per material

    std::ifstream in(json);
    const auto j = nlohmann::json::parse(in);
    for (const char* key : {"gl", "capabilities", "materials", "frame_ms", "fps", "stats"}) {
        EXPECT_TRUE(j.contains(key)) << key;
    }
    EXPECT_FALSE(j["gl"]["renderer"].get<std::string>().empty());
    EXPECT_TRUE(j["capabilities"]["supported"].is_object());
    EXPECT_TRUE(j["capabilities"]["active"].is_object());
    ASSERT_EQ(j["materials"].size(), 3u);
    EXPECT_EQ(j["frames"], 5);
    EXPECT_GT(j["frame_ms"]["median"].get<double>(), 0.0);
    EXPECT_GE(j["frame_ms"]["p95"].get<double>(), j["frame_ms"]["median"].get<double>());
    EXPECT_TRUE(j["gl_errors"].empty());
    ASSERT_FALSE(j["workarounds"].empty());  // the table, each with its state
    EXPECT_EQ(j["workarounds"][0]["name"], "imgui-186-lost-key-press");
    EXPECT_TRUE(j["workarounds"][0]["enabled"].get<bool>());
    for (const char* key : {"passes", "vertices_updated", "pairs_recomputed", "pairs_reused"}) {
        EXPECT_TRUE(j["stats"].contains(key)) << key;
    }
    EXPECT_EQ(j["stats"]["output"], "linear");  // the paper's scene keeps its look

    auto img = tangent::load_image8(png.string());
    ASSERT_TRUE(img) << img.error();
    EXPECT_EQ(img->width, 320);
    EXPECT_EQ(img->height, 180);
    int bright = 0;
    for (int y = 0; y < img->height; ++y) {
        for (int x = 0; x < img->width; ++x) {
            bright += img->at(x, y)[0] > 60 ? 1 : 0;
        }
    }
    EXPECT_GT(bright, 320 * 180 / 20) << "screenshot looks blank";

    // One summary line per material: name, tier, reason.
    for (const char* name : {"plain", "bump", "bump_specular"}) {
        EXPECT_NE(r.output.find("material " + std::string(name) + " "), std::string::npos)
            << r.output;
    }
    // The bumped spheres differ from the plain one: the same-sized block around each centre.
    const auto scene = tangent::make_three_sphere_scene();
    auto block = [&](int i) {
        const auto rect = tangent::sphere_screen_rect(scene, i, img->width, img->height);
        const int cx = (rect.x0 + rect.x1) / 2, cy = (rect.y0 + rect.y1) / 2, half = 20;
        tangent::Image8 b;
        b.width = b.height = 2 * half;
        b.channels = img->channels;
        for (int y = cy - half; y < cy + half; ++y) {
            for (int x = cx - half; x < cx + half; ++x) {
                const std::uint8_t* p = img->at(x, y);
                b.pixels.insert(b.pixels.end(), p, p + img->channels);
            }
        }
        return b;
    };
    const tangent::Image8 plain = block(0), bump = block(1), spec = block(2);
    EXPECT_GT(tangent::compare_images(bump, plain).rmse, 0.02) << "bump looks like plain";
    EXPECT_GT(tangent::compare_images(spec, plain).rmse, 0.02) << "bump+spec looks like plain";
    EXPECT_GT(tangent::compare_images(spec, bump).rmse, 0.005) << "specular adds nothing";
}

TEST(DemoGLTest, MaterialFilesApplyAndABrokenOneKeepsTheScenesMaterial) {
    const fs::path dir = scratch("materials");
    fs::create_directories(dir);
    std::ofstream(dir / "bump.json") << R"({"tangent_material": 1, "technique": "gouraud"})";
    std::ofstream(dir / "plain.json") << "{\n  \"shininess\": 32,\n  \"diffuse\": [1, 0 0]\n}\n";
    const fs::path json = scratch("materials.json");
    const auto r = testutil::run(kClean,
                                 testutil::bin("tangent-demo") +
                                     " --headless --frames 3 --size 160x90 --materials " +
                                     dir.string() + " --report " + json.string(),
                                 true);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find((dir / "plain.json").string() + ":3:20: "), std::string::npos)
        << r.output;
    std::ifstream in(json);
    const auto j = nlohmann::json::parse(in);
    std::map<std::string, std::string> tier;
    for (const auto& m : j["materials"]) {
        tier[m["name"]] = m["technique"];
    }
    EXPECT_EQ(tier["bump"], "gouraud");
    EXPECT_EQ(tier["plain"], "perpixel");
    EXPECT_EQ(tier["bump_specular"], "perpixel");
    ASSERT_EQ(j["material_files"].size(), 3u);
    int loaded = 0, failed = 0;
    for (const auto& f : j["material_files"]) {
        loaded += f["loaded"].get<bool>();
        failed += !f["error"].get<std::string>().empty();
    }
    EXPECT_EQ(loaded, 1);
    EXPECT_EQ(failed, 1);
    fs::remove_all(dir);
}

TEST(DemoGLTest, TechniqueAndMaskFlagsReachTheReport) {
    const fs::path json = scratch("masked.json");
    const auto r = testutil::run(
        kClean, testutil::bin("tangent-demo") +
                    " --headless --frames 2 --size 64x64 --max-gl-version 1.2 --disable-ext "
                    "GL_ARB_texture_env_dot3,GL_ARB_shader_objects --report " +
                    json.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(json);
    const auto j = nlohmann::json::parse(in);
    for (const auto& m : j["materials"]) {
        EXPECT_EQ(m["technique"], "gouraud") << m.dump();
        EXPECT_NE(m["reason"].get<std::string>().find("GL_ARB_texture_env_dot3"),
                  std::string::npos);
    }
    EXPECT_TRUE(j["capabilities"]["supported"]["features"]["texture_env_dot3"].get<bool>());
    EXPECT_FALSE(j["capabilities"]["active"]["features"]["texture_env_dot3"].get<bool>());
}

// --environment studio lights the showcase asset (its metal panels most), and the report says what
// preparing it cost; a file that cannot be an environment exits 1 naming it.
TEST(DemoGLTest, TheStudioEnvironmentLightsAGltfSceneAndReachesTheReport) {
    const std::string scene = std::string(TANGENT_SOURCE_DIR) + "/assets/scenes/panels/asset.gltf";
    const fs::path json = scratch("environment.json"), lit = scratch("lit.png"),
                   unlit = scratch("unlit.png");
    const std::string demo =
        testutil::bin("tangent-demo") + " --headless --frames 2 --size 160x90 --scene " + scene;
    const auto r = testutil::run(kClean, demo + " --environment studio --report " + json.string() +
                                             " --screenshot " + lit.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    ASSERT_EQ(testutil::run(kClean, demo + " --environment none --screenshot " + unlit.string())
                  .exit_code,
              0);
    std::ifstream in(json);
    const auto j = nlohmann::json::parse(in);
    ASSERT_TRUE(j.contains("environment")) << j.dump();
    EXPECT_EQ(j["environment"]["source"], "studio");
    EXPECT_EQ(j["environment"]["levels"], tangent::kEnvironmentLevels);
    EXPECT_GT(j["environment"]["prefilter_ms"].get<double>(), 0.0);
    EXPECT_GT(j["stats"]["environment_items"].get<int>(), 0);
    // Drawn as glTF means its colours: encoded to sRGB, by the (sRGB-capable) framebuffer.
    EXPECT_EQ(j["stats"]["output"], "srgb");
    EXPECT_TRUE(j["stats"]["srgb_framebuffer"].get<bool>());
    // Its extensions, accounted for: all of them supported.
    const auto& ext = j["gltf"]["extensions"];
    EXPECT_NE(std::find(ext["used"].begin(), ext["used"].end(), "KHR_lights_punctual"),
              ext["used"].end())
        << ext.dump();
    EXPECT_TRUE(ext["ignored"].empty()) << ext.dump();
    EXPECT_EQ(ext["supported"].size(), tangent::supported_gltf_extensions().size());
    auto mean = [](const fs::path& p) {
        const auto img = tangent::load_image8(p.string());
        EXPECT_TRUE(img);
        double sum = 0.0;  // RGB over the pixels the asset covers (not the clear colour, as the
        int n = 0;         // corner has it: sRGB-encoded for a glTF scene)
        const std::uint8_t* clear = img->at(0, 0);
        for (int y = 0; y < img->height; ++y) {
            for (int x = 0; x < img->width; ++x) {
                const std::uint8_t* p = img->at(x, y);
                if (std::equal(p, p + 3, clear)) {
                    continue;
                }
                sum += p[0] + p[1] + p[2];
                ++n;
            }
        }
        return n ? sum / n : 0.0;
    };
    EXPECT_GT(mean(lit), 1.2 * mean(unlit));
    const auto bad = testutil::run(kClean, demo + " --environment /nonexistent/sky.hdr", true);
    EXPECT_EQ(bad.exit_code, 1);
    EXPECT_NE(bad.output.find("--environment: /nonexistent/sky.hdr: cannot read"),
              std::string::npos)
        << bad.output;
}

TEST(DemoGLTest, BadFlagsAndVariablesExitWithCode2) {
    const std::string demo = testutil::bin("tangent-demo");
    const auto f = testutil::run(kClean, demo + " --technique phong", true);
    EXPECT_EQ(f.exit_code, 2);
    EXPECT_NE(f.output.find("--technique"), std::string::npos) << f.output;
    const auto e = testutil::run(kClean + "TANGENT_MAX_GL_VERSION=abc", demo + " --headless", true);
    EXPECT_EQ(e.exit_code, 2);
    EXPECT_NE(e.output.find("TANGENT_MAX_GL_VERSION"), std::string::npos) << e.output;
    const auto w = testutil::run(kClean + "TANGENT_DISABLE_WORKAROUNDS=no-such-workaround",
                                 demo + " --headless", true);
    EXPECT_EQ(w.exit_code, 2);
    EXPECT_NE(w.output.find("TANGENT_DISABLE_WORKAROUNDS: unknown workaround 'no-such-workaround'"),
              std::string::npos)
        << w.output;
    const auto h = testutil::run(kClean, demo + " --help");
    EXPECT_EQ(h.exit_code, 0);
    for (const char* flag : {"--headless", "--frames", "--size", "--scene", "--technique",
                             "--disable-ext", "--max-gl-version", "--max-texture-units",
                             "--no-diffuse", "--no-specular", "--screenshot", "--report"}) {
        EXPECT_NE(h.output.find(flag), std::string::npos) << flag;
    }
}

TEST(DemoGLTest, UnwritableScreenshotIsAnErrorNamingThePath) {
    const auto r = testutil::run(kClean,
                                 testutil::bin("tangent-demo") +
                                     " --headless --frames 1 --size 32x32 --screenshot "
                                     "/nonexistent-dir/x.png",
                                 true);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("/nonexistent-dir/x.png"), std::string::npos) << r.output;
}

// The panel draws through ImGui's OpenGL2 backend (GL 1.1 calls only), so it runs on every tier:
// on Mesa's emulated GL 1.2 without dot3 and under our own GL 1.1 mask, with no GL error.
TEST(DemoGLTest, ThePanelRunsOnTheOldestDrivers) {
    struct Row {
        std::string env;
        std::string flags;
        std::string tier;
    };
    const Row rows[] = {
        {"MESA_GL_VERSION_OVERRIDE=1.2 MESA_EXTENSION_OVERRIDE=-GL_ARB_texture_env_dot3", "",
         "gouraud"},
        // A version cap alone keeps what the driver still lists (README, masks), so a GL 1.1
        // driver also loses the ARB names.
        {"",
         " --max-gl-version 1.1 --disable-ext GL_ARB_multitexture,GL_ARB_texture_cube_map,"
         "GL_ARB_texture_env_combine,GL_ARB_texture_env_dot3,GL_ARB_shader_objects",
         "gouraud"},
        {"", " --disable-ext GL_ARB_shader_objects --max-texture-units 2", "dot3"},
    };
    for (const Row& row : rows) {
        const fs::path json = scratch("old-driver.json"), png = scratch("old-driver.png");
        const auto r = testutil::run(
            kClean + row.env, testutil::bin("tangent-demo") +
                                  " --headless --panel --frames 4 --size 640x360 --report " +
                                  json.string() + " --screenshot " + png.string() + row.flags);
        ASSERT_EQ(r.exit_code, 0) << row.env << row.flags << "\n" << r.output;
        std::ifstream in(json);
        const auto j = nlohmann::json::parse(in);
        EXPECT_TRUE(j["panel"].get<bool>());
        EXPECT_TRUE(j["gl_errors"].empty()) << row.env << row.flags << j["gl_errors"].dump();
        for (const auto& m : j["materials"]) {
            EXPECT_EQ(m["technique"], row.tier) << row.env << row.flags;
        }
        // The panel's title bar is drawn (it is not the clear colour).
        auto img = tangent::load_image8(png.string());
        ASSERT_TRUE(img) << img.error();
        const std::uint8_t* p = img->at(100, 18);
        EXPECT_GT(std::abs(int(p[0]) + p[1] + p[2] - (3 * 20 + 26)), 60)
            << row.env << row.flags << ": no panel";
    }
}

TEST(DemoGLTest, AccuracyReportHasTheFiguresAndAGouraudBumpIsWorse) {
    double bump[2] = {};
    int k = 0;
    for (const char* technique : {"perpixel", "gouraud"}) {
        const fs::path json = scratch((std::string("accuracy-") + technique + ".json").c_str());
        const auto r = testutil::run(kClean, testutil::bin("tangent-demo") +
                                                 " --headless --panel --accuracy --frames 3 "
                                                 "--size 640x360 --technique " +
                                                 technique + " --report " + json.string());
        ASSERT_EQ(r.exit_code, 0) << r.output;
        std::ifstream in(json);
        const auto j = nlohmann::json::parse(in);
        ASSERT_TRUE(j.contains("accuracy")) << j.dump();
        const auto& a = j["accuracy"];
        EXPECT_GT(a["psnr_db"].get<double>(), 20.0);
        EXPECT_GT(a["reference_ms"].get<double>(), 0.0);
        ASSERT_EQ(a["per_material"].size(), 3u);
        for (const auto& m : a["per_material"]) {
            if (m["name"] == "bump") {
                bump[k] = m["rmse"].get<double>();
            }
        }
        ++k;
    }
    // Gouraud loses the bumps: 0.042 against perpixel's 0.027 here (the rest is the brick
    // texture's filtering, which the reference approximates by rendering at twice the size).
    EXPECT_GT(bump[1], 1.3 * bump[0]) << bump[0] << " vs " << bump[1];
}
