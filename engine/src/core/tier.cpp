#include <tangent/tier.hpp>

#include <array>

namespace tangent {

std::string_view tier_name(Tier t) {
    switch (t) {
        case Tier::Gouraud:
            return "gouraud";
        case Tier::Dot3:
            return "dot3";
        case Tier::PerPixel:
            return "perpixel";
    }
    return "?";
}

Result<std::optional<Tier>> parse_technique(std::string_view value, std::string_view source) {
    if (value == "auto") {
        return std::optional<Tier>{};
    }
    for (Tier t : {Tier::Gouraud, Tier::Dot3, Tier::PerPixel}) {
        if (value == tier_name(t)) {
            return std::optional<Tier>{t};
        }
    }
    return Error{std::string(source) + ": unknown technique '" + std::string(value) +
                 "' (expected auto, perpixel, dot3 or gouraud)"};
}

std::string tier_unavailable_reason(Tier tier, const Capabilities& active,
                                    const MaterialNeeds& needs) {
    if (tier != Tier::PerPixel && active.core_profile) {
        return std::string(kCoreProfileReason);
    }
    switch (tier) {
        case Tier::Gouraud:
            return {};  // GL 1.1 is the floor every compatibility context has.
        case Tier::Dot3: {
            // Cube map on one unit, normal map on another; the diffuse texture folds into a third
            // unit or an extra pass, so two units always suffice.
            std::string missing;
            for (Feature f : {Feature::Multitexture, Feature::TextureCubeMap,
                              Feature::TextureEnvCombine, Feature::TextureEnvDot3}) {
                if (!active.has(f)) {
                    missing += missing.empty() ? "" : "; ";
                    missing += active.missing_reason(f);
                }
            }
            if (missing.empty() && active.max_texture_units < 2) {
                missing = "needs 2 texture units, " + std::to_string(active.max_texture_units) +
                          " active";
            }
            if (missing.empty() && active.alpha_bits < 1) {
                missing = "no destination alpha in the framebuffer";
            }
            return missing;
        }
        case Tier::PerPixel: {
            if (!active.has(Feature::Glsl)) {
                return "no GLSL: " + active.missing_reason(Feature::Glsl);
            }
            if (active.core_profile && !active.has(Feature::VertexBufferObject)) {
                return "core profile has no client arrays, and no vertex buffers: " +
                       active.missing_reason(Feature::VertexBufferObject);
            }
            const int units = (needs.bump ? 1 : 0) + (needs.diffuse_texture ? 1 : 0);
            if (units > active.max_texture_units) {
                return "needs " + std::to_string(units) + " texture units, " +
                       std::to_string(active.max_texture_units) + " active";
            }
            return {};
        }
    }
    return "unknown tier";
}

TierChoice choose_tier(const Capabilities& active, std::optional<Tier> forced,
                       const MaterialNeeds& needs) {
    std::string reason;
    for (Tier t : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        if (forced && t > *forced) {
            continue;
        }
        const std::string why = tier_unavailable_reason(t, active, needs);
        if (why.empty()) {
            if (reason.empty()) {
                reason = forced ? std::string(tier_name(t)) + ": forced by mask"
                                : std::string(tier_name(t)) + ": best tier available";
            } else {
                reason += " -> " + std::string(tier_name(t));
                if (forced) {
                    reason = "forced " + std::string(tier_name(*forced)) + ": " + reason;
                }
            }
            return {t, reason};
        }
        reason += reason.empty() ? "" : "; ";
        reason += std::string(tier_name(t)) + " unavailable (" + why + ")";
    }
    // Only on a core profile (gouraud runs on every compatibility context): nothing can draw it.
    return {Tier::Gouraud, reason + " -> not drawn", false};
}

std::string describe_choice(std::string_view material, const TierChoice& choice) {
    return "material '" + std::string(material) + "': " + choice.reason;
}

}  // namespace tangent
