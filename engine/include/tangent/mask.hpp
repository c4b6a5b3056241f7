#pragma once
// The capability mask: what a user removes from the driver to test the fallbacks. Applying it to
// the supported set gives the active set; a removed feature is never used, whatever the core
// version.
#include <tangent/capabilities.hpp>
#include <tangent/tier.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace tangent {

struct CapabilityMask {
    // Extension names to remove. Removing one of a feature's extensions removes the feature even
    // where it is core in the reported version (we emulate a driver that lacks it).
    std::vector<std::string> disabled_extensions;
    std::optional<GlVersion> max_gl_version;  // features core above it are gone unless listed
    std::optional<int> max_texture_units;     // >= 1
    std::optional<Tier> technique;            // forced tier cap; nullopt = auto

    bool empty() const {
        return disabled_extensions.empty() && !max_gl_version && !max_texture_units && !technique;
    }
};

Capabilities apply_mask(const Capabilities& supported, const CapabilityMask& mask);

// Old drivers in one name, as the panel's Emulate buttons and the fallback matrix have them. A
// version cap alone keeps what the driver still lists, so the presets also remove the ARB names.
struct MaskPreset {
    std::string name;   // "gl11", "gl13", "units2": --emulate NAME, TANGENT_EMULATE
    std::string label;  // "GL 1.1", "1.3, no GLSL", "2 units"
    CapabilityMask mask;
};
const std::vector<MaskPreset>& mask_presets();
// The preset called `name`; an error naming `source` and the known names otherwise.
Result<CapabilityMask> mask_preset(std::string_view name, std::string_view source);

// Combines two masks: extension lists are joined, caps take the lower value, the technique of
// `over` wins where it has one.
CapabilityMask merge_masks(const CapabilityMask& base, const CapabilityMask& over);

// Value parsers shared by the environment, the demo's flags and the panel. `source` names the
// variable or flag in the error message.
Result<std::vector<std::string>> parse_extension_list(std::string_view value,
                                                      std::string_view source);
Result<GlVersion> parse_max_gl_version(std::string_view value, std::string_view source);
Result<int> parse_max_texture_units(std::string_view value, std::string_view source);

// Reads TANGENT_DISABLE_EXTENSIONS, TANGENT_MAX_GL_VERSION, TANGENT_MAX_TEXTURE_UNITS and
// TANGENT_TECHNIQUE. Unset or empty variables mean "no restriction"; a bad value is an error naming
// the variable. `getenv` is injectable for tests.
using EnvLookup = std::function<const char*(const char*)>;
Result<CapabilityMask> mask_from_environment(const EnvLookup& getenv = {});
// TANGENT_GL_PROFILE (compat or core): the profile Tangent's own contexts ask for (the demo, the
// tools, the fallback matrix's core rows). Unset or empty: compatibility.
Result<GlProfile> gl_profile_from_environment(const EnvLookup& getenv = {});

}  // namespace tangent
