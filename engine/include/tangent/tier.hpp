#pragma once
// The three rendering tiers and the one pure function that picks a material's tier.
#include <tangent/capabilities.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace tangent {

// Ordered from least to most capable: a forced tier caps the choice, it never raises it.
enum class Tier : std::uint8_t {
    Gouraud,   // GL 1.1 fixed-function per-vertex lighting
    Dot3,      // the paper: normal map + normalization cube map + ARB_texture_env_dot3
    PerPixel,  // GLSL 1.10/1.20, float per-pixel Blinn-Phong
};
std::string_view tier_name(Tier t);  // "gouraud", "dot3", "perpixel"
// Parses a technique value: "auto" gives nullopt inside an ok Result, a tier name gives that tier,
// anything else is an error naming `source` (a flag or variable name) and the accepted values.
Result<std::optional<Tier>> parse_technique(std::string_view value, std::string_view source);

// What a material uses; decides how many texture units a tier needs for it.
struct MaterialNeeds {
    bool diffuse = true;
    bool specular = false;
    bool bump = false;             // has a normal map
    bool diffuse_texture = false;  // has a diffuse (base colour) texture
};

// Why a tier cannot run on `active` for `needs`; empty when it can.
std::string tier_unavailable_reason(Tier tier, const Capabilities& active,
                                    const MaterialNeeds& needs);

struct TierChoice {
    Tier tier = Tier::Gouraud;
    // e.g. "dot3 unavailable (missing GL_ARB_texture_env_dot3) -> gouraud", or
    // "perpixel: best tier available".
    std::string reason;
    // False only on a core profile when perpixel cannot run either (its GLSL masked off, or a
    // tier forced below it): the material's items are not drawn, and `reason` says why.
    bool available = true;
};

// Why dot3 and gouraud are unavailable on a core-profile context.
inline constexpr std::string_view kCoreProfileReason = "core profile: no fixed-function pipeline";

// The best tier not above `forced` (all tiers when nullopt) that `active` can run for `needs`.
// Gouraud needs only GL 1.1, so a choice always exists on a compatibility context; on a core
// profile the choice may be unavailable (TierChoice::available).
TierChoice choose_tier(const Capabilities& active, std::optional<Tier> forced,
                       const MaterialNeeds& needs);

// The one log line for a material's choice: "material 'brick': <reason>".
std::string describe_choice(std::string_view material, const TierChoice& choice);

}  // namespace tangent
