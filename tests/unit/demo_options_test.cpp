#include "demo_options.hpp"

#include <gtest/gtest.h>

namespace {
tangent::Result<demo::Options> parse(std::vector<std::string> args) {
    return demo::parse_options(args);
}
}  // namespace

TEST(DemoOptionsTest, DefaultsMatchTheContract) {
    auto o = parse({});
    ASSERT_TRUE(o);
    EXPECT_FALSE(o->headless);
    EXPECT_FALSE(o->frames.has_value());
    EXPECT_EQ(o->width, 1280);
    EXPECT_EQ(o->height, 720);
    EXPECT_TRUE(o->diffuse);
    EXPECT_TRUE(o->specular);
    EXPECT_TRUE(o->mask.empty());
}

TEST(DemoOptionsTest, EveryFlagParses) {
    auto o = parse({"--headless",
                    "--frames",
                    "7",
                    "--size=640x360",
                    "--scene",
                    "a/b.glb",
                    "--technique",
                    "dot3",
                    "--disable-ext",
                    "GL_ARB_texture_env_dot3,GL_EXT_x",
                    "--max-gl-version",
                    "1.3",
                    "--max-texture-units=2",
                    "--no-diffuse",
                    "--no-specular",
                    "--animate",
                    "--screenshot",
                    "s.png",
                    "--report",
                    "r.json",
                    "--panel",
                    "--materials",
                    "m/dir",
                    "--select=bump"});
    ASSERT_TRUE(o) << o.error();
    EXPECT_TRUE(o->headless);
    EXPECT_EQ(o->frames, 7);
    EXPECT_EQ(o->width, 640);
    EXPECT_EQ(o->height, 360);
    EXPECT_EQ(o->scene, "a/b.glb");
    EXPECT_EQ(o->mask.technique, tangent::Tier::Dot3);
    EXPECT_EQ(o->mask.disabled_extensions.size(), 2u);
    EXPECT_EQ(o->mask.max_gl_version, (tangent::GlVersion{1, 3}));
    EXPECT_EQ(o->mask.max_texture_units, 2);
    EXPECT_FALSE(o->diffuse);
    EXPECT_FALSE(o->specular);
    EXPECT_EQ(o->screenshot, "s.png");
    EXPECT_EQ(o->report, "r.json");
    EXPECT_EQ(o->panel, true);
    EXPECT_EQ(o->materials, "m/dir");
    EXPECT_EQ(o->select, "bump");
    auto off = parse({"--no-panel"});
    ASSERT_TRUE(off);
    EXPECT_EQ(off->panel, false);
    EXPECT_FALSE(parse({})->panel.has_value());
    EXPECT_FALSE(parse({"--materials", ""}));
    EXPECT_FALSE(parse({"--panel=yes"}));
}

namespace {
// A switch: `field` reads `off` unless `flag` is given, and a value after it is refused by name.
void expect_switch(const std::string& flag, bool demo::Options::*field, bool off) {
    EXPECT_EQ((*parse({})).*field, off) << flag;
    auto on = parse({flag});
    ASSERT_TRUE(on) << on.error();
    EXPECT_EQ((*on).*field, !off) << flag;
    auto bad = parse({flag + "=yes"});
    ASSERT_FALSE(bad) << flag;
    EXPECT_NE(bad.error().find(flag), std::string::npos) << bad.error();
}
}  // namespace

// --compress-textures (RendererDesc::compress_textures), --dot3-alpha-specular
// (RendererDesc::dot3_fused_specular = false) and --keep-decoded-maps
// (RendererDesc::release_uploaded_images = false) are switches; none is on unless given.
TEST(DemoOptionsTest, CompressTexturesAndDot3AlphaSpecularAreSwitchesOffByDefault) {
    expect_switch("--compress-textures", &demo::Options::compress_textures, false);
    expect_switch("--dot3-alpha-specular", &demo::Options::dot3_fused_specular, true);
    expect_switch("--keep-decoded-maps", &demo::Options::release_uploaded_images, true);
}

TEST(DemoOptionsTest, BadFlagsNameTheFlag) {
    const std::vector<std::vector<std::string>> bad = {
        {"--frames", "0"},
        {"--frames", "-1"},
        {"--frames"},
        {"--size", "1280"},
        {"--size", "0x10"},
        {"--size", "12x34x5"},
        {"--technique", "phong"},
        {"--max-gl-version", "x"},
        {"--max-texture-units", "-3"},
        {"--disable-ext", "dot3"},
        {"--scene", "a.obj"},
        {"--scene", "crowd:"},
        {"--scene", "crowd:0"},
        {"--scene", "crowd:2.5"},
        {"--scene", "crowd:10:101"},
        {"--scene", "crowd:10:x%"},
        {"--scene", "crowd:10000000"},
        {"--headless=yes"},
        {"--bogus"},
        {"--screenshot="},
        {"--ambient", "2"},
        {"--ambient", "-0.1"},
        {"--ambient", "nan"},
        {"--ambient", "0.1,0.2"},
        {"--ambient", "0.1,,0.2"},
        {"--ambient", "grey"},
        {"--lod-pixels", "-1"},
        {"--lod-pixels", "inf"},
        {"--lod-pixels", "half"},
        {"--lod-pixels", ""},
        {"--environment", ""},
        {"--environment-intensity", "-1"},
        {"--environment-intensity", "nan"},
        {"--environment-intensity", "101"},
        {"--environment-rotation", "left"},
        {"--environment-rotation", "inf"},
    };
    for (const auto& args : bad) {
        auto o = parse(args);
        ASSERT_FALSE(o) << args[0];
        const std::string flag = args[0].substr(0, args[0].find('='));
        EXPECT_NE(o.error().find(flag), std::string::npos) << o.error();
    }
}

// Unset: the default (a glTF's default rig, none for the built-in scenes); --orbit-light parses.
TEST(DemoOptionsTest, EnvironmentDefaultsToUnsetAndParses) {
    EXPECT_FALSE(parse({})->environment);
    EXPECT_FALSE(parse({})->orbit_light);
    EXPECT_TRUE(parse({"--orbit-light"})->orbit_light);
    EXPECT_EQ(parse({"--environment", "none"})->environment, "none");
    EXPECT_EQ(parse({})->environment_intensity, 1.0f);
    const auto o = parse({"--environment", "studio", "--environment-intensity=0.5",
                          "--environment-rotation", "-1.5"});
    ASSERT_TRUE(o) << o.error();
    EXPECT_EQ(o->environment, "studio");
    EXPECT_EQ(o->environment_intensity, 0.5f);
    EXPECT_EQ(o->environment_rotation, -1.5f);
}

TEST(DemoOptionsTest, LodPixelsDefaultOffAndParse) {
    EXPECT_EQ(parse({})->lod_pixels, 0.0);
    EXPECT_EQ(parse({"--lod-pixels", "0.5"})->lod_pixels, 0.5);
    EXPECT_EQ(parse({"--lod-pixels=2"})->lod_pixels, 2.0);
}

TEST(DemoOptionsTest, CrowdScenesParse) {
    auto o = parse({"--scene", "crowd:1000"});
    ASSERT_TRUE(o) << o.error();
    ASSERT_TRUE(o->crowd);
    EXPECT_EQ(o->crowd->count, 1000);
    EXPECT_EQ(o->crowd->moving_percent, 0.0);
    EXPECT_EQ(o->scene, "crowd:1000");
    o = parse({"--scene=crowd:50:10%"});
    ASSERT_TRUE(o) << o.error();
    EXPECT_EQ(o->crowd->count, 50);
    EXPECT_EQ(o->crowd->moving_percent, 10.0);
    o = parse({"--scene", "crowd:3:2.5"});
    ASSERT_TRUE(o) << o.error();
    EXPECT_EQ(o->crowd->moving_percent, 2.5);
    EXPECT_FALSE(parse({"--scene", "level.gltf"})->crowd);
}

TEST(DemoOptionsTest, EmulateAndProfileFlags) {
    auto o = parse({"--emulate", "gl13", "--max-texture-units", "3", "--profile=core"});
    ASSERT_TRUE(o) << o.error();
    EXPECT_EQ(o->mask.max_gl_version, (tangent::GlVersion{1, 3}));
    EXPECT_EQ(o->mask.max_texture_units, 3);
    ASSERT_EQ(o->mask.disabled_extensions.size(), 1u);
    EXPECT_EQ(o->mask.disabled_extensions[0], "GL_ARB_shader_objects");
    EXPECT_EQ(o->profile, tangent::GlProfile::Core);
    auto bad = parse({"--emulate", "gl99"});
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error(), "--emulate: unknown preset 'gl99' (expected gl11, gl13, units2)");
    auto bad_profile = parse({"--profile", "es"});
    ASSERT_FALSE(bad_profile);
    EXPECT_EQ(bad_profile.error(), "--profile: unknown GL profile 'es' (expected compat or core)");
}

TEST(DemoOptionsTest, AmbientIsAGreyLevelOrThreeOfThem) {
    auto grey = parse({"--ambient", "0.25"});
    ASSERT_TRUE(grey) << grey.error();
    EXPECT_EQ(grey->ambient, glm::vec3(0.25f));
    auto rgb = parse({"--ambient=0.1,0.2,0.3"});
    ASSERT_TRUE(rgb) << rgb.error();
    EXPECT_EQ(rgb->ambient, glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(parse({})->ambient, glm::vec3(0.0f));
    EXPECT_FALSE(parse({})->animate);
    EXPECT_TRUE(parse({"--animate"})->animate);
    auto two = parse({"--ambient", "0.1,0.2"});
    ASSERT_FALSE(two);
    EXPECT_EQ(two.error(), "--ambient: '0.1,0.2' has 2 values; give one (grey) or three (R,G,B)");
}
