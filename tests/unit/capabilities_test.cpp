#include <tangent/capabilities.hpp>
#include <tangent/mask.hpp>

#include <gtest/gtest.h>

using tangent::Capabilities;
using tangent::ExtensionSet;
using tangent::Feature;
using tangent::GlVersion;

TEST(CapabilitiesTest, ParsesRealVersionStrings) {
    EXPECT_EQ(tangent::parse_gl_version("4.5 (Compatibility Profile) Mesa 22.3.6"),
              (GlVersion{4, 5}));
    EXPECT_EQ(tangent::parse_gl_version("1.2 Mesa 22.3.6"), (GlVersion{1, 2}));
    EXPECT_EQ(tangent::parse_gl_version("2.1 NVIDIA 390.25"), (GlVersion{2, 1}));
    EXPECT_EQ(tangent::parse_gl_version("1.4.0 - Build 8.14.10.1930"), (GlVersion{1, 4}));
    EXPECT_EQ(tangent::parse_gl_version("3.3.0-NVIDIA"), (GlVersion{3, 3}));
    EXPECT_EQ(tangent::parse_gl_version("10.12"), (GlVersion{10, 12}));
}

TEST(CapabilitiesTest, RejectsGarbageAndEsVersionStrings) {
    EXPECT_FALSE(tangent::parse_gl_version(""));
    EXPECT_FALSE(tangent::parse_gl_version("abc"));
    EXPECT_FALSE(tangent::parse_gl_version("4"));
    EXPECT_FALSE(tangent::parse_gl_version("4."));
    EXPECT_FALSE(tangent::parse_gl_version(".5"));
    EXPECT_FALSE(tangent::parse_gl_version("4.5x"));
    EXPECT_FALSE(tangent::parse_gl_version("99999999999999.1"));
    EXPECT_FALSE(tangent::parse_gl_version("OpenGL ES 3.2 Mesa 22.3.6"));
}

TEST(CapabilitiesTest, ParsesGlslVersions) {
    EXPECT_EQ(tangent::parse_glsl_version("4.50"), (GlVersion{4, 50}));
    EXPECT_EQ(tangent::parse_glsl_version("1.20 NVIDIA via Cg compiler"), (GlVersion{1, 20}));
    EXPECT_FALSE(tangent::parse_glsl_version("OpenGL ES GLSL ES 3.20"));
    EXPECT_FALSE(tangent::parse_glsl_version(""));
}

TEST(CapabilitiesTest, StrictVersionValueRejectsTrailingText) {
    EXPECT_EQ(tangent::parse_version_value("1.2"), (GlVersion{1, 2}));
    EXPECT_FALSE(tangent::parse_version_value("1.2 "));
    EXPECT_FALSE(tangent::parse_version_value("1.2.3"));
    EXPECT_FALSE(tangent::parse_version_value("-1.2"));
    EXPECT_FALSE(tangent::parse_version_value("abc"));
}

TEST(CapabilitiesTest, ExtensionMatchingIsWholeToken) {
    const ExtensionSet only_array =
        ExtensionSet::from_string("GL_ARB_texture_cube_map_array GL_EXT_foo");
    EXPECT_FALSE(only_array.has("GL_ARB_texture_cube_map"));
    EXPECT_TRUE(only_array.has("GL_ARB_texture_cube_map_array"));
    // A prefix of a listed name and a listed name's suffix are not matches either.
    const ExtensionSet set = ExtensionSet::from_string("XGL_ARB_multitexture GL_ARB_multitextur");
    EXPECT_FALSE(set.has("GL_ARB_multitexture"));
}

TEST(CapabilitiesTest, ExtensionAtStartAndEndOfString) {
    const ExtensionSet set = ExtensionSet::from_string(
        "GL_ARB_multitexture GL_EXT_bgra\tGL_EXT_abgr\n  GL_ARB_texture_env_dot3");
    EXPECT_TRUE(set.has("GL_ARB_multitexture"));
    EXPECT_TRUE(set.has("GL_ARB_texture_env_dot3"));
    EXPECT_TRUE(set.has("GL_EXT_abgr"));
    EXPECT_EQ(set.size(), 4u);
    EXPECT_EQ(ExtensionSet::from_string("   ").size(), 0u);
    EXPECT_EQ(ExtensionSet::from_string("GL_A GL_A").size(), 1u);
}

TEST(CapabilitiesTest, FeaturesFromCoreVersion) {
    const Capabilities c =
        tangent::capabilities_from_strings("v", "r", "1.3 Mesa", "", ExtensionSet{}, 4);
    EXPECT_TRUE(c.has(Feature::Multitexture));
    EXPECT_TRUE(c.has(Feature::TextureCubeMap));
    EXPECT_TRUE(c.has(Feature::TextureEnvCombine));
    EXPECT_TRUE(c.has(Feature::TextureEnvDot3));
    EXPECT_FALSE(c.has(Feature::Glsl));
    EXPECT_EQ(c.max_texture_units, 4);
    EXPECT_NE(c.missing_reason(Feature::Glsl).find("GL_ARB_shader_objects"), std::string::npos);
}

TEST(CapabilitiesTest, FeaturesFromExtensionsOnOldVersion) {
    const Capabilities c = tangent::capabilities_from_strings(
        "v", "r", "1.2 Mesa 22.3.6", "",
        ExtensionSet::from_string("GL_ARB_multitexture GL_ARB_texture_cube_map "
                                  "GL_ARB_texture_env_combine"),
        8);
    EXPECT_TRUE(c.has(Feature::Multitexture));
    EXPECT_TRUE(c.has(Feature::TextureCubeMap));
    EXPECT_TRUE(c.has(Feature::TextureEnvCombine));
    EXPECT_FALSE(c.has(Feature::TextureEnvDot3));
    EXPECT_EQ(c.missing_reason(Feature::TextureEnvDot3),
              "missing GL_ARB_texture_env_dot3 (GL 1.2 < 1.3)");
}

TEST(CapabilitiesTest, GlslNeedsTheWholeArbTrioBefore20) {
    const auto two = tangent::capabilities_from_strings(
        "v", "r", "1.5", "1.10",
        ExtensionSet::from_string("GL_ARB_shader_objects GL_ARB_vertex_shader"), 2);
    EXPECT_FALSE(two.has(Feature::Glsl));
    EXPECT_EQ(two.glsl_version, (GlVersion{}));  // no GLSL means no GLSL version either
    const auto three = tangent::capabilities_from_strings(
        "v", "r", "1.5", "1.10",
        ExtensionSet::from_string(
            "GL_ARB_shader_objects GL_ARB_vertex_shader GL_ARB_fragment_shader"),
        2);
    EXPECT_TRUE(three.has(Feature::Glsl));
    EXPECT_EQ(three.glsl_version, (GlVersion{1, 10}));
}

TEST(CapabilitiesTest, GarbageVersionGivesOnlyGl11Features) {
    const auto c = tangent::capabilities_from_strings("v", "r", "garbage", "", ExtensionSet{}, 16);
    EXPECT_EQ(c.gl_version, (GlVersion{}));
    for (std::size_t i = 0; i < tangent::kFeatureCount; ++i) {
        EXPECT_FALSE(c.has(static_cast<Feature>(i)));
    }
    EXPECT_EQ(c.max_texture_units, 1);  // no multitexture, one unit whatever the driver said
}

// A feature that any one of several extensions provides (edge clamp: EXT or SGIS), and the three
// that used to be checked outside the table: edge clamp, separate specular, timer query.
TEST(CapabilitiesTest, EdgeClampComesFromEitherNameAndEveryCheckIsInTheTable) {
    const auto sgis = tangent::capabilities_from_strings(
        "v", "r", "1.1", "", ExtensionSet::from_string("GL_SGIS_texture_edge_clamp"), 1);
    EXPECT_TRUE(sgis.has(Feature::TextureEdgeClamp));
    EXPECT_FALSE(sgis.has(Feature::SeparateSpecular));
    EXPECT_EQ(sgis.missing_reason(Feature::SeparateSpecular),
              "missing GL_EXT_separate_specular_color (GL 1.1 < 1.2)");
    const auto none = tangent::capabilities_from_strings("v", "r", "1.1", "", ExtensionSet{}, 1);
    EXPECT_EQ(none.missing_reason(Feature::TextureEdgeClamp),
              "missing GL_EXT_texture_edge_clamp or GL_SGIS_texture_edge_clamp (GL 1.1 < 1.2)");
    const auto gl32 =
        tangent::capabilities_from_strings("v", "r", "3.2", "1.50", ExtensionSet{}, 8);
    EXPECT_TRUE(gl32.has(Feature::TextureEdgeClamp));
    EXPECT_TRUE(gl32.has(Feature::SeparateSpecular));
    EXPECT_FALSE(gl32.has(Feature::TimerQuery));
    const auto gl33 =
        tangent::capabilities_from_strings("v", "r", "3.3", "3.30", ExtensionSet{}, 8);
    EXPECT_TRUE(gl33.has(Feature::TimerQuery));
    tangent::CapabilityMask mask;
    mask.disabled_extensions = {"GL_SGIS_texture_edge_clamp"};  // either name removes it
    EXPECT_FALSE(tangent::apply_mask(gl33, mask).has(Feature::TextureEdgeClamp));
    EXPECT_FALSE(tangent::apply_mask(sgis, mask).has(Feature::TextureEdgeClamp));
}

namespace {

// A feature core in GL `core` or its one extension before it: missing in `below` with both named
// in the reason, present there with the extension listed and at `core` without it; a mask naming
// the extension removes it either way (as every feature: we emulate a driver that lacks it).
void expect_core_or_extension(Feature f, const char* ext, const char* below, const char* core) {
    SCOPED_TRACE(ext);
    const auto old = tangent::capabilities_from_strings("v", "r", below, "", ExtensionSet{}, 4);
    EXPECT_FALSE(old.has(f));
    EXPECT_EQ(old.missing_reason(f),
              std::string("missing ") + ext + " (GL " + below + " < " + core + ")");
    const auto listed =
        tangent::capabilities_from_strings("v", "r", below, "", ExtensionSet::from_string(ext), 4);
    EXPECT_TRUE(listed.has(f));
    const auto at = tangent::capabilities_from_strings("v", "r", core, "", ExtensionSet{}, 4);
    EXPECT_TRUE(at.has(f));
    tangent::CapabilityMask mask;
    mask.disabled_extensions = {ext};
    EXPECT_FALSE(tangent::apply_mask(at, mask).has(f));
    EXPECT_FALSE(tangent::apply_mask(listed, mask).has(f));
}

}  // namespace

// Vertex buffers: core in 1.5, or the ARB extension before it; a version cap removes the core
// feature but not the listed extension.
TEST(CapabilitiesTest, VertexBuffersAreCoreInOneFiveOrTheArbExtension) {
    expect_core_or_extension(Feature::VertexBufferObject, "GL_ARB_vertex_buffer_object", "1.4",
                             "1.5");
    EXPECT_EQ(tangent::feature_name(Feature::VertexBufferObject), "vertex_buffer_object");
    const auto arb = tangent::capabilities_from_strings(
        "v", "r", "1.4", "", ExtensionSet::from_string("GL_ARB_vertex_buffer_object"), 4);
    const auto gl15 = tangent::capabilities_from_strings("v", "r", "1.5", "", ExtensionSet{}, 4);
    tangent::CapabilityMask old;
    old.max_gl_version = GlVersion{1, 4};
    EXPECT_FALSE(tangent::apply_mask(gl15, old).has(Feature::VertexBufferObject));
    EXPECT_TRUE(tangent::apply_mask(arb, old).has(Feature::VertexBufferObject));
}

// S3TC is an extension in every GL version: present only where the driver lists it, and the reason
// it is missing says so rather than naming a version.
TEST(CapabilitiesTest, S3tcCompressionIsAnExtensionInEveryVersion) {
    const auto gl46 =
        tangent::capabilities_from_strings("v", "r", "4.6", "4.60", ExtensionSet{}, 8);
    EXPECT_FALSE(gl46.has(Feature::TextureCompressionS3tc));
    EXPECT_EQ(gl46.missing_reason(Feature::TextureCompressionS3tc),
              "missing GL_EXT_texture_compression_s3tc (core in no GL version)");
    const auto listed = tangent::capabilities_from_strings(
        "v", "r", "1.1", "", ExtensionSet::from_string("GL_EXT_texture_compression_s3tc"), 1);
    EXPECT_TRUE(listed.has(Feature::TextureCompressionS3tc));
    EXPECT_EQ(tangent::feature_name(Feature::TextureCompressionS3tc), "texture_compression_s3tc");
    tangent::CapabilityMask mask;
    mask.disabled_extensions = {"GL_EXT_texture_compression_s3tc"};
    EXPECT_FALSE(tangent::apply_mask(listed, mask).has(Feature::TextureCompressionS3tc));
}

// RGTC: core in 3.0, or the ARB extension before it; a mask removes it either way.
TEST(CapabilitiesTest, RgtcCompressionIsCoreInThreeZeroOrTheArbExtension) {
    expect_core_or_extension(Feature::TextureCompressionRgtc, "GL_ARB_texture_compression_rgtc",
                             "2.1", "3.0");
    EXPECT_EQ(tangent::feature_name(Feature::TextureCompressionRgtc), "texture_compression_rgtc");
}

// The environment's three: the texture LOD clamp (core in 1.2), textureCubeLod in GLSL 1.10
// shaders (core in 3.0) and seamless cube-map filtering (core in 3.2), each also its extension.
TEST(CapabilitiesTest, TheEnvironmentsFeaturesAreCoreOrTheirExtensions) {
    expect_core_or_extension(Feature::TextureLod, "GL_SGIS_texture_lod", "1.1", "1.2");
    expect_core_or_extension(Feature::ShaderTextureLod, "GL_ARB_shader_texture_lod", "2.1", "3.0");
    expect_core_or_extension(Feature::SeamlessCubeMap, "GL_ARB_seamless_cube_map", "3.1", "3.2");
    EXPECT_EQ(tangent::feature_name(Feature::TextureLod), "texture_lod");
    EXPECT_EQ(tangent::feature_name(Feature::ShaderTextureLod), "shader_texture_lod");
    EXPECT_EQ(tangent::feature_name(Feature::SeamlessCubeMap), "seamless_cube_map");
}
