#include <tangent/mask.hpp>
#include <tangent/renderer.hpp>
#include <tangent/tier.hpp>

#include <gtest/gtest.h>

using tangent::Capabilities;
using tangent::CapabilityMask;
using tangent::ExtensionSet;
using tangent::MaterialNeeds;
using tangent::Tier;

namespace {

const char* kAll =
    "GL_ARB_multitexture GL_ARB_texture_cube_map GL_ARB_texture_env_combine "
    "GL_ARB_texture_env_dot3 GL_ARB_shader_objects GL_ARB_vertex_shader GL_ARB_fragment_shader";

Capabilities caps(const char* version, const char* exts, int units) {
    return tangent::capabilities_from_strings("v", "r", version, "",
                                              ExtensionSet::from_string(exts), units);
}

const MaterialNeeds kBumpSpec{true, true, true, true};

}  // namespace

TEST(TierChoiceTest, ParsesTechniqueNames) {
    EXPECT_EQ(*tangent::parse_technique("perpixel", "x"), Tier::PerPixel);
    EXPECT_EQ(*tangent::parse_technique("dot3", "x"), Tier::Dot3);
    EXPECT_EQ(*tangent::parse_technique("gouraud", "x"), Tier::Gouraud);
    EXPECT_FALSE(tangent::parse_technique("auto", "x")->has_value());
    auto bad = tangent::parse_technique("DOT3", "--technique");
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error(),
              "--technique: unknown technique 'DOT3' (expected auto, perpixel, dot3 or gouraud)");
}

TEST(TierChoiceTest, FullDriverGetsPerPixel) {
    const auto c = tangent::choose_tier(caps("4.5", kAll, 8), std::nullopt, kBumpSpec);
    EXPECT_EQ(c.tier, Tier::PerPixel);
    EXPECT_EQ(c.reason, "perpixel: best tier available");
}

TEST(TierChoiceTest, Gl13WithoutShadersGetsDot3ByCoreVersion) {
    const auto c = tangent::choose_tier(caps("1.3", "", 2), std::nullopt, kBumpSpec);
    EXPECT_EQ(c.tier, Tier::Dot3);
    EXPECT_EQ(c.reason.rfind("perpixel unavailable (no GLSL: missing GL_ARB_shader_objects", 0), 0u)
        << c.reason;
    EXPECT_NE(c.reason.find("-> dot3"), std::string::npos);
}

TEST(TierChoiceTest, MissingDot3FallsToGouraudAndSaysWhy) {
    const auto c = tangent::choose_tier(
        caps("1.2", "GL_ARB_multitexture GL_ARB_texture_cube_map GL_ARB_texture_env_combine", 4),
        std::nullopt, kBumpSpec);
    EXPECT_EQ(c.tier, Tier::Gouraud);
    EXPECT_NE(c.reason.find("dot3 unavailable (missing GL_ARB_texture_env_dot3 (GL 1.2 < 1.3)) -> "
                            "gouraud"),
              std::string::npos)
        << c.reason;
    EXPECT_EQ(
        tangent::describe_choice("brick", c).rfind("material 'brick': perpixel unavailable", 0),
        0u);
}

TEST(TierChoiceTest, ForcedTierCapsButNeverRaises) {
    const Capabilities full = caps("4.5", kAll, 8);
    EXPECT_EQ(tangent::choose_tier(full, Tier::Dot3, kBumpSpec).tier, Tier::Dot3);
    EXPECT_EQ(tangent::choose_tier(full, Tier::Dot3, kBumpSpec).reason, "dot3: forced by mask");
    EXPECT_EQ(tangent::choose_tier(full, Tier::Gouraud, kBumpSpec).tier, Tier::Gouraud);
    const Capabilities old = caps("1.1", "", 1);
    const auto c = tangent::choose_tier(old, Tier::PerPixel, kBumpSpec);
    EXPECT_EQ(c.tier, Tier::Gouraud);
    EXPECT_EQ(c.reason.rfind("forced perpixel: perpixel unavailable", 0), 0u) << c.reason;
}

TEST(TierChoiceTest, OneTextureUnitRulesOutDot3) {
    CapabilityMask m;
    m.max_texture_units = 1;
    const Capabilities a = tangent::apply_mask(caps("1.3", "", 4), m);
    const auto c = tangent::choose_tier(a, std::nullopt, kBumpSpec);
    EXPECT_EQ(c.tier, Tier::Gouraud);
    EXPECT_NE(c.reason.find("dot3 unavailable (needs 2 texture units, 1 active)"),
              std::string::npos)
        << c.reason;
}

TEST(TierChoiceTest, PerPixelUnitNeedsFollowTheMaterial) {
    CapabilityMask m;
    m.max_texture_units = 1;
    const Capabilities a = tangent::apply_mask(caps("2.1", "", 8), m);
    // Normal map + diffuse texture need two units.
    EXPECT_EQ(tangent::choose_tier(a, std::nullopt, kBumpSpec).tier, Tier::Gouraud);
    // A textured material without bump needs one.
    EXPECT_EQ(tangent::choose_tier(a, std::nullopt, {true, false, false, true}).tier,
              Tier::PerPixel);
}

// The whole matrix: every combination of the five features' extensions on a 1.2 driver, each unit
// count, each forced tier. The choice must be the best tier whose requirements all hold.
TEST(TierChoiceTest, MatrixMatchesRequirements) {
    const char* names[] = {"GL_ARB_multitexture", "GL_ARB_texture_cube_map",
                           "GL_ARB_texture_env_combine", "GL_ARB_texture_env_dot3",
                           "GL_ARB_shader_objects GL_ARB_vertex_shader GL_ARB_fragment_shader"};
    int checked = 0;
    for (int bits = 0; bits < 32; ++bits) {
        std::string exts;
        for (int i = 0; i < 5; ++i) {
            if (bits & (1 << i)) {
                exts += std::string(names[i]) + " ";
            }
        }
        for (int units : {1, 2, 4}) {
            const Capabilities c = caps("1.2", exts.c_str(), units);
            const int eff_units = (bits & 1) ? units : 1;
            const bool dot3_ok = (bits & 15) == 15 && eff_units >= 2;
            const bool pp_ok = (bits & 16) && eff_units >= 2;  // bump + diffuse texture
            for (std::optional<Tier> forced :
                 {std::optional<Tier>{}, std::optional<Tier>{Tier::PerPixel},
                  std::optional<Tier>{Tier::Dot3}, std::optional<Tier>{Tier::Gouraud}}) {
                const Tier cap = forced.value_or(Tier::PerPixel);
                Tier want = Tier::Gouraud;
                if (cap >= Tier::PerPixel && pp_ok) {
                    want = Tier::PerPixel;
                } else if (cap >= Tier::Dot3 && dot3_ok) {
                    want = Tier::Dot3;
                }
                const auto got = tangent::choose_tier(c, forced, kBumpSpec);
                EXPECT_EQ(got.tier, want) << "exts=" << exts << " units=" << units;
                EXPECT_FALSE(got.reason.empty());
                ++checked;
            }
        }
    }
    EXPECT_EQ(checked, 32 * 3 * 4);
}

TEST(TierChoiceTest, Dot3ExponentUsesSpareUnitsThenPasses) {
    auto e = [](double m, int units) { return tangent::dot3_exponent(m, units, 8); };
    EXPECT_EQ(e(32, 8).squarings, 5);
    EXPECT_EQ(e(32, 8).passes, 1);
    EXPECT_EQ(e(32, 8).effective(), 32.0);
    EXPECT_EQ(e(32, 4).squarings, 2);       // units 2 and 3 square
    EXPECT_EQ(e(32, 4).effective(), 32.0);  // x 8 passes
    EXPECT_EQ(e(32, 3).effective(), 16.0);  // 1 squaring x 8 passes: the pass cap binds
    EXPECT_EQ(e(32, 2).effective(), 8.0);
    EXPECT_EQ(e(0, 8).effective(), 1.0);  // m = 0 cannot be drawn as 1 everywhere: N.H^1
    EXPECT_EQ(e(1e30, 8).effective(), 64.0 * 8.0);
    EXPECT_EQ(e(5, 8).effective(), 4.0);  // 2^round(log2 5) = 4, 5 / 4 rounds to 1 pass
}

TEST(TierChoiceTest, Dot3SpecularFitsOnePassOnlyWhereTheUnitsHoldItAll) {
    auto fits = [](double m, int units, bool map, bool blend) {
        return tangent::dot3_specular_fits_one_pass(tangent::dot3_exponent(m, units, 8), units, map,
                                                    blend);
    };
    EXPECT_TRUE(fits(32, 8, false, false));   // N.L's two units, 5 squarings, the colour
    EXPECT_FALSE(fits(32, 8, true, false));   // a specular map is one unit more
    EXPECT_TRUE(fits(16, 8, true, false));    // 4 squarings leave it room
    EXPECT_FALSE(fits(32, 8, false, true));   // BLEND's coverage needs a unit too
    EXPECT_FALSE(fits(32, 7, false, false));  // 5 squarings fill 7 units: no colour unit left
    EXPECT_FALSE(fits(32, 4, false, false));  // 8 alpha passes: only destination alpha holds them
    EXPECT_TRUE(fits(4, 5, false, false));    // 2 squarings and the colour on 5 units
    EXPECT_FALSE(fits(4, 4, false, false));   // ... not on 4
    EXPECT_TRUE(fits(2, 4, false, false));    // 1 squaring on 4
    EXPECT_TRUE(fits(1, 3, false, false));    // m = 1: no squaring
    EXPECT_FALSE(fits(1, 2, false, false));   // 2 units: no unit for the colour
}

TEST(TierChoiceTest, CoreProfileRunsOnlyPerpixelAndSaysWhy) {
    Capabilities core = caps("3.3 (Core Profile) Mesa", kAll, 16);
    core.core_profile = true;
    const auto best = tangent::choose_tier(core, std::nullopt, kBumpSpec);
    EXPECT_EQ(best.tier, Tier::PerPixel);
    EXPECT_TRUE(best.available);
    EXPECT_EQ(tangent::tier_unavailable_reason(Tier::Dot3, core, kBumpSpec),
              "core profile: no fixed-function pipeline");
    EXPECT_EQ(tangent::tier_unavailable_reason(Tier::Gouraud, core, kBumpSpec),
              "core profile: no fixed-function pipeline");
    // Forced below perpixel, or without GLSL, nothing can draw it: unavailable, never gouraud.
    const auto forced = tangent::choose_tier(core, Tier::Dot3, kBumpSpec);
    EXPECT_FALSE(forced.available);
    EXPECT_EQ(forced.reason,
              "dot3 unavailable (core profile: no fixed-function pipeline); gouraud unavailable "
              "(core profile: no fixed-function pipeline) -> not drawn");
    CapabilityMask no_glsl;
    no_glsl.disabled_extensions = {"GL_ARB_shader_objects"};
    const auto none = tangent::choose_tier(tangent::apply_mask(core, no_glsl), {}, kBumpSpec);
    EXPECT_FALSE(none.available);
    EXPECT_EQ(none.reason.rfind("perpixel unavailable (no GLSL", 0), 0u) << none.reason;
    // A mask never turns a core profile into a compatibility one.
    EXPECT_TRUE(tangent::apply_mask(core, no_glsl).core_profile);
}

TEST(TierChoiceTest, GlProfileParsesFromFlagsAndTheEnvironment) {
    EXPECT_EQ(*tangent::parse_gl_profile("core", "x"), tangent::GlProfile::Core);
    EXPECT_EQ(*tangent::parse_gl_profile("compat", "x"), tangent::GlProfile::Compatibility);
    EXPECT_EQ(*tangent::parse_gl_profile("compatibility", "x"), tangent::GlProfile::Compatibility);
    auto bad = tangent::parse_gl_profile("Core", "--profile");
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error(), "--profile: unknown GL profile 'Core' (expected compat or core)");
    auto unset = tangent::gl_profile_from_environment([](const char*) { return nullptr; });
    EXPECT_EQ(*unset, tangent::GlProfile::Compatibility);
    auto core = tangent::gl_profile_from_environment([](const char* n) {
        return std::string_view(n) == "TANGENT_GL_PROFILE" ? "core" : nullptr;
    });
    EXPECT_EQ(*core, tangent::GlProfile::Core);
    auto wrong = tangent::gl_profile_from_environment([](const char*) { return "es"; });
    ASSERT_FALSE(wrong);
    EXPECT_NE(wrong.error().find("TANGENT_GL_PROFILE"), std::string::npos);
}
