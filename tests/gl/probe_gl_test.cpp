#include "subprocess.hpp"

#include <tangent/mask.hpp>
#include <tangent/platform.hpp>
#include <tangent/tier.hpp>

#include <epoxy/gl.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

using tangent::Feature;
using tangent::GlVersion;

namespace {

const std::string& kClean = testutil::kCleanEnv;

nlohmann::json glinfo(const std::string& env) {
    const auto r = testutil::run(kClean + env, testutil::bin("tangent-glinfo"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    // Mesa prints "Warning: extension '...' cannot be disabled" on stdout before our JSON.
    const std::size_t start = r.output.rfind("\n{\n", r.output.find("\"supported\""));
    return nlohmann::json::parse(start == std::string::npos ? r.output : r.output.substr(start));
}

}  // namespace

TEST(ProbeGLTest, RealDriverHasTheFourArbFeaturesAndGlsl) {
    auto ctx = tangent::HeadlessContext::create({32, 32});
    ASSERT_TRUE(ctx) << ctx.error();
    const tangent::Capabilities caps = tangent::probe_capabilities();
    EXPECT_GE(caps.gl_version, (GlVersion{3, 0})) << caps.version_string;
    for (const char* ext : {"GL_ARB_multitexture", "GL_ARB_texture_cube_map",
                            "GL_ARB_texture_env_combine", "GL_ARB_texture_env_dot3"}) {
        EXPECT_TRUE(caps.extensions.has(ext)) << ext;
    }
    for (std::size_t i = 0; i < tangent::kFeatureCount; ++i) {
        EXPECT_TRUE(caps.has(static_cast<Feature>(i))) << tangent::feature_name(Feature(i));
    }
    EXPECT_GE(caps.max_texture_units, 2);
    EXPECT_GE(caps.glsl_version, (GlVersion{1, 10}));
    EXPECT_FALSE(caps.vendor.empty());
    EXPECT_FALSE(caps.renderer.empty());
    // glGetStringi gives names one by one: none may carry whitespace.
    for (const std::string& name : caps.extensions.names()) {
        EXPECT_EQ(name.find(' '), std::string::npos);
    }
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

TEST(ProbeGLTest, ErrorHelperReportsAnError) {
    auto ctx = tangent::HeadlessContext::create({32, 32});
    ASSERT_TRUE(ctx) << ctx.error();
    const tangent::Capabilities caps = tangent::probe_capabilities();
    tangent::enable_gl_debug_output(caps);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    glEnable(0x7FFF);  // deliberately invalid: not a capability
    const auto errors = tangent::drain_gl_errors();
    ASSERT_FALSE(errors.empty());
    bool saw_enum = false;
    for (const auto& e : errors) {
        saw_enum |= e.find("GL_INVALID_ENUM") != std::string::npos ||
                    e.find("KHR_debug") != std::string::npos;
    }
    EXPECT_TRUE(saw_enum);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

TEST(ProbeGLTest, ContextCreationRejectsBadSize) {
    auto ctx = tangent::HeadlessContext::create({0, 32});
    ASSERT_FALSE(ctx);
    EXPECT_NE(ctx.error().find("0x32"), std::string::npos);
}

// No stencil unless asked: the renderer's depth-only clear of a packed depth-stencil buffer is a
// read-modify-write of every pixel on llvmpipe (a plain store without the stencil).
TEST(ProbeGLTest, ContextsHaveStencilOnlyWhenAsked) {
    {
        auto ctx = tangent::HeadlessContext::create({32, 32});
        ASSERT_TRUE(ctx) << ctx.error();
        GLint depth = 0, stencil = -1;
        glGetIntegerv(GL_DEPTH_BITS, &depth);
        glGetIntegerv(GL_STENCIL_BITS, &stencil);
        EXPECT_GE(depth, 24);
        EXPECT_EQ(stencil, 0);
    }
    tangent::HeadlessDesc d{32, 32};
    d.stencil_bits = 8;
    auto ctx = tangent::HeadlessContext::create(d);
    ASSERT_TRUE(ctx) << ctx.error();
    GLint stencil = 0;
    glGetIntegerv(GL_STENCIL_BITS, &stencil);
    EXPECT_EQ(stencil, 8);
    for (const int bad : {-1, 9}) {
        d.stencil_bits = bad;
        auto refused = tangent::HeadlessContext::create(d);
        ASSERT_FALSE(refused);
        EXPECT_NE(refused.error().find("stencil_bits " + std::to_string(bad)), std::string::npos)
            << refused.error();
    }
}

TEST(ProbeGLTest, MesaOverride12WithoutDot3ReportsNoDot3) {
    const auto j =
        glinfo("MESA_GL_VERSION_OVERRIDE=1.2 MESA_EXTENSION_OVERRIDE=-GL_ARB_texture_env_dot3");
    EXPECT_EQ(j["supported"]["gl_version"], "1.2");
    EXPECT_FALSE(j["supported"]["features"]["texture_env_dot3"].get<bool>());
    EXPECT_FALSE(j["supported"]["features"]["glsl"].get<bool>());
    EXPECT_NE(j["supported"]["version_string"].get<std::string>().find("1.2"), std::string::npos);
    EXPECT_EQ(j["tiers"]["bump_specular"]["technique"], "gouraud");
}

TEST(ProbeGLTest, OwnMaskGivesTheSameResultAsMesaOverride) {
    const auto mesa =
        glinfo("MESA_GL_VERSION_OVERRIDE=1.2 MESA_EXTENSION_OVERRIDE=-GL_ARB_texture_env_dot3");
    const auto ours =
        glinfo("TANGENT_MAX_GL_VERSION=1.2 TANGENT_DISABLE_EXTENSIONS=GL_ARB_texture_env_dot3");
    EXPECT_EQ(ours["active"]["gl_version"], "1.2");
    EXPECT_TRUE(ours["supported"]["features"]["texture_env_dot3"].get<bool>());
    EXPECT_FALSE(ours["active"]["features"]["texture_env_dot3"].get<bool>());
    EXPECT_EQ(ours["active"]["features"]["texture_env_dot3"],
              mesa["active"]["features"]["texture_env_dot3"]);
    // Our mask removes only what it names, so the ARB shader trio stays listed and GLSL survives;
    // Mesa's 1.2 string loses it too (DESIGN §5). Naming it as well gives Mesa's tiers exactly.
    EXPECT_TRUE(ours["active"]["features"]["glsl"].get<bool>());
    const auto ours_no_glsl = glinfo(
        "TANGENT_MAX_GL_VERSION=1.2 "
        "TANGENT_DISABLE_EXTENSIONS=GL_ARB_texture_env_dot3,GL_ARB_shader_objects");
    for (const char* kind : {"plain", "bump", "bump_specular"}) {
        EXPECT_EQ(ours_no_glsl["tiers"][kind]["technique"], mesa["tiers"][kind]["technique"])
            << kind;
    }
}

TEST(ProbeGLTest, MesaOverride13WithoutShaderObjectsKeepsDot3ByCoreVersion) {
    const auto j =
        glinfo("MESA_GL_VERSION_OVERRIDE=1.3 MESA_EXTENSION_OVERRIDE=-GL_ARB_shader_objects");
    EXPECT_EQ(j["supported"]["gl_version"], "1.3");
    EXPECT_TRUE(j["supported"]["features"]["texture_env_dot3"].get<bool>());
    EXPECT_FALSE(j["supported"]["features"]["glsl"].get<bool>());
    EXPECT_EQ(j["tiers"]["bump_specular"]["technique"], "dot3");
}

TEST(ProbeGLTest, OwnMaskMatrixOnTheRealDriver) {
    struct Case {
        const char* env;
        const char* want;
    } cases[] = {
        {"", "perpixel"},
        {"TANGENT_TECHNIQUE=dot3", "dot3"},
        {"TANGENT_TECHNIQUE=gouraud", "gouraud"},
        {"TANGENT_DISABLE_EXTENSIONS=GL_ARB_fragment_shader", "dot3"},
        {"TANGENT_DISABLE_EXTENSIONS=GL_ARB_fragment_shader,GL_ARB_texture_cube_map", "gouraud"},
        {"TANGENT_MAX_TEXTURE_UNITS=1", "gouraud"},
        // The ARB names stay listed, so a version cap alone keeps dot3 alive on this driver.
        {"TANGENT_MAX_GL_VERSION=1.1 TANGENT_DISABLE_EXTENSIONS=GL_ARB_shader_objects", "dot3"},
        {"TANGENT_MAX_GL_VERSION=1.2 "
         "TANGENT_DISABLE_EXTENSIONS=GL_ARB_shader_objects,GL_ARB_texture_env_dot3",
         "gouraud"},
    };
    for (const Case& c : cases) {
        const auto j = glinfo(c.env);
        EXPECT_EQ(j["tiers"]["bump_specular"]["technique"], c.want) << c.env;
    }
}

TEST(ProbeGLTest, BadMaskVariableIsAClearErrorNotIgnored) {
    const auto r = testutil::run(kClean + "TANGENT_MAX_TEXTURE_UNITS=-3",
                                 testutil::bin("tangent-glinfo"), true);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("TANGENT_MAX_TEXTURE_UNITS: '-3'"), std::string::npos) << r.output;
}
