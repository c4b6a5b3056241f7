#include <tangent/mask.hpp>

#include <gtest/gtest.h>

#include <map>
#include <string>

using tangent::Capabilities;
using tangent::CapabilityMask;
using tangent::ExtensionSet;
using tangent::Feature;
using tangent::GlVersion;

namespace {

Capabilities mesa45() {
    return tangent::capabilities_from_strings(
        "Mesa", "llvmpipe", "4.5 (Compatibility Profile) Mesa 22.3.6", "4.50",
        ExtensionSet::from_string("GL_ARB_multitexture GL_ARB_texture_cube_map "
                                  "GL_ARB_texture_env_combine GL_ARB_texture_env_dot3 "
                                  "GL_ARB_shader_objects GL_ARB_vertex_shader "
                                  "GL_ARB_fragment_shader GL_KHR_debug"),
        8);
}

tangent::EnvLookup env(std::map<std::string, std::string> vars) {
    return [vars = std::move(vars)](const char* name) -> const char* {
        auto it = vars.find(name);
        return it == vars.end() ? nullptr : it->second.c_str();
    };
}

}  // namespace

TEST(MaskTest, EmptyMaskKeepsEverything) {
    const Capabilities s = mesa45();
    const Capabilities a = tangent::apply_mask(s, {});
    EXPECT_EQ(a.features, s.features);
    EXPECT_EQ(a.gl_version, s.gl_version);
    EXPECT_EQ(a.max_texture_units, 8);
}

TEST(MaskTest, DisabledExtensionRemovesFeatureEvenWhenCore) {
    CapabilityMask m;
    m.disabled_extensions = {"GL_ARB_texture_env_dot3"};
    const Capabilities a = tangent::apply_mask(mesa45(), m);
    EXPECT_FALSE(a.has(Feature::TextureEnvDot3));
    EXPECT_EQ(a.missing_reason(Feature::TextureEnvDot3),
              "GL_ARB_texture_env_dot3 disabled by mask");
    EXPECT_FALSE(a.extensions.has("GL_ARB_texture_env_dot3"));
    EXPECT_TRUE(a.has(Feature::TextureCubeMap));
    // The supported set is untouched.
    EXPECT_TRUE(mesa45().has(Feature::TextureEnvDot3));
}

TEST(MaskTest, VersionCapDropsCoreFeaturesNotListed) {
    CapabilityMask m;
    m.max_gl_version = GlVersion{1, 2};
    m.disabled_extensions = {"GL_ARB_texture_env_dot3"};
    const Capabilities a = tangent::apply_mask(mesa45(), m);
    EXPECT_EQ(a.gl_version, (GlVersion{1, 2}));
    EXPECT_FALSE(a.has(Feature::TextureEnvDot3));
    EXPECT_TRUE(a.has(Feature::Multitexture));  // still listed as an extension
    EXPECT_TRUE(a.has(Feature::Glsl));          // the ARB trio is still listed
}

TEST(MaskTest, VersionCapAboveDriverDoesNotRaiseIt) {
    CapabilityMask m;
    m.max_gl_version = GlVersion{9, 9};
    EXPECT_EQ(tangent::apply_mask(mesa45(), m).gl_version, (GlVersion{4, 5}));
}

TEST(MaskTest, DisablingOneOfTheShaderTrioRemovesGlsl) {
    CapabilityMask m;
    m.disabled_extensions = {"GL_ARB_fragment_shader"};
    const Capabilities a = tangent::apply_mask(mesa45(), m);
    EXPECT_FALSE(a.has(Feature::Glsl));
    EXPECT_EQ(a.glsl_version, (GlVersion{}));
}

TEST(MaskTest, TextureUnitCapAndMultitextureRemoval) {
    CapabilityMask m;
    m.max_texture_units = 2;
    EXPECT_EQ(tangent::apply_mask(mesa45(), m).max_texture_units, 2);
    m.max_texture_units = 32;
    EXPECT_EQ(tangent::apply_mask(mesa45(), m).max_texture_units, 8);
    CapabilityMask no_mt;
    no_mt.disabled_extensions = {"GL_ARB_multitexture"};
    EXPECT_EQ(tangent::apply_mask(mesa45(), no_mt).max_texture_units, 1);
}

TEST(MaskTest, MergeTakesLowerCapsAndUnionOfExtensions) {
    CapabilityMask a, b;
    a.disabled_extensions = {"GL_A"};
    a.max_gl_version = GlVersion{2, 1};
    a.max_texture_units = 4;
    a.technique = tangent::Tier::PerPixel;
    b.disabled_extensions = {"GL_B", "GL_A"};
    b.max_gl_version = GlVersion{1, 3};
    b.max_texture_units = 8;
    b.technique = tangent::Tier::Dot3;
    const CapabilityMask m = tangent::merge_masks(a, b);
    EXPECT_EQ(m.disabled_extensions, (std::vector<std::string>{"GL_A", "GL_B"}));
    EXPECT_EQ(m.max_gl_version, (GlVersion{1, 3}));
    EXPECT_EQ(m.max_texture_units, 4);
    EXPECT_EQ(m.technique, tangent::Tier::Dot3);
}

TEST(MaskTest, EnvironmentValuesParse) {
    auto m = tangent::mask_from_environment(env({
        {"TANGENT_DISABLE_EXTENSIONS", "GL_ARB_texture_env_dot3, GL_ARB_texture_cube_map"},
        {"TANGENT_MAX_GL_VERSION", "1.2"},
        {"TANGENT_MAX_TEXTURE_UNITS", "2"},
        {"TANGENT_TECHNIQUE", "dot3"},
    }));
    ASSERT_TRUE(m) << m.error();
    EXPECT_EQ(m->disabled_extensions,
              (std::vector<std::string>{"GL_ARB_texture_env_dot3", "GL_ARB_texture_cube_map"}));
    EXPECT_EQ(m->max_gl_version, (GlVersion{1, 2}));
    EXPECT_EQ(m->max_texture_units, 2);
    EXPECT_EQ(m->technique, tangent::Tier::Dot3);
}

TEST(MaskTest, UnsetAndEmptyVariablesMeanNoRestriction) {
    auto m = tangent::mask_from_environment(env({{"TANGENT_TECHNIQUE", ""}}));
    ASSERT_TRUE(m);
    EXPECT_TRUE(m->empty());
    auto a = tangent::mask_from_environment(env({{"TANGENT_TECHNIQUE", "auto"}}));
    ASSERT_TRUE(a);
    EXPECT_FALSE(a->technique.has_value());
}

TEST(MaskTest, BadEnvironmentValuesNameTheVariable) {
    struct Case {
        const char* var;
        const char* value;
    } cases[] = {
        {"TANGENT_TECHNIQUE", "phong"},
        {"TANGENT_MAX_GL_VERSION", "abc"},
        {"TANGENT_MAX_GL_VERSION", "0.9"},
        {"TANGENT_MAX_GL_VERSION", "1.2.1"},
        {"TANGENT_MAX_TEXTURE_UNITS", "-3"},
        {"TANGENT_MAX_TEXTURE_UNITS", "0"},
        {"TANGENT_MAX_TEXTURE_UNITS", "2x"},
        {"TANGENT_MAX_TEXTURE_UNITS", "99999999999"},
        {"TANGENT_DISABLE_EXTENSIONS", "dot3"},
        {"TANGENT_DISABLE_EXTENSIONS", "GL_ARB_multitexture,,GL_ARB_texture_env_dot3"},
        {"TANGENT_DISABLE_EXTENSIONS", "GL_ARB_multi texture"},
    };
    for (const Case& c : cases) {
        auto m = tangent::mask_from_environment(env({{c.var, c.value}}));
        ASSERT_FALSE(m) << c.var << "=" << c.value;
        EXPECT_EQ(m.error().rfind(c.var, 0), 0u) << m.error();
        EXPECT_NE(m.error().find(c.value), std::string::npos) << m.error();
    }
}
