#include <tangent/mask.hpp>

#include "list_text.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>

namespace tangent {
namespace {

using detail::trim;

bool valid_extension_name(std::string_view s) {
    if (s.size() < 4 || s.substr(0, 3) != "GL_") {
        return false;
    }
    return std::all_of(s.begin(), s.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
               c == '_';
    });
}

// Built by append: GCC 12's -Wrestrict misfires on "'" + std::string(s) + "'" at -O3 (GCC PR
// 105329).
std::string quoted(std::string_view s) {
    std::string q;
    q.reserve(s.size() + 2);
    q.push_back('\'');
    q.append(s);
    q.push_back('\'');
    return q;
}

}  // namespace

Capabilities apply_mask(const Capabilities& supported, const CapabilityMask& mask) {
    Capabilities active = supported;
    if (mask.max_gl_version && *mask.max_gl_version < active.gl_version) {
        active.gl_version = *mask.max_gl_version;
    }
    for (const std::string& ext : mask.disabled_extensions) {
        active.extensions.remove(ext);
    }
    compute_features(active);
    // A named extension removes its feature even where the version makes it core.
    for (std::size_t i = 0; i < kFeatureCount; ++i) {
        const Feature f = static_cast<Feature>(i);
        for (std::string_view ext : feature_extensions(f)) {
            const auto& d = mask.disabled_extensions;
            if (active.features[i] && std::find(d.begin(), d.end(), ext) != d.end()) {
                active.features[i] = false;
                active.why_missing[i] = std::string(ext) + " disabled by mask";
            }
        }
    }
    if (!active.has(Feature::Glsl)) {
        active.glsl_version = {};
    }
    if (!active.has(Feature::Multitexture)) {
        active.max_texture_units = 1;
    }
    if (mask.max_texture_units) {
        active.max_texture_units = std::min(active.max_texture_units, *mask.max_texture_units);
    }
    return active;
}

CapabilityMask merge_masks(const CapabilityMask& base, const CapabilityMask& over) {
    CapabilityMask m = base;
    for (const std::string& e : over.disabled_extensions) {
        if (std::find(m.disabled_extensions.begin(), m.disabled_extensions.end(), e) ==
            m.disabled_extensions.end()) {
            m.disabled_extensions.push_back(e);
        }
    }
    if (over.max_gl_version) {
        m.max_gl_version = m.max_gl_version ? std::min(*m.max_gl_version, *over.max_gl_version)
                                            : *over.max_gl_version;
    }
    if (over.max_texture_units) {
        m.max_texture_units = m.max_texture_units
                                  ? std::min(*m.max_texture_units, *over.max_texture_units)
                                  : *over.max_texture_units;
    }
    if (over.technique) {
        m.technique = over.technique;
    }
    return m;
}

Result<std::vector<std::string>> parse_extension_list(std::string_view value,
                                                      std::string_view source) {
    std::vector<std::string> names;
    for (const std::string_view item : detail::split_list(value)) {
        if (!valid_extension_name(item)) {
            return Error{std::string(source) + ": " +
                         (item.empty() ? std::string("empty extension name")
                                       : quoted(item) + " is not a GL extension name") +
                         " in " + quoted(value) +
                         " (expected a comma-separated list such as "
                         "GL_ARB_texture_env_dot3,GL_ARB_texture_cube_map)"};
        }
        names.emplace_back(item);
    }
    return names;
}

Result<GlVersion> parse_max_gl_version(std::string_view value, std::string_view source) {
    const auto v = parse_version_value(trim(value));
    if (!v || v->major < 1) {
        return Error{std::string(source) + ": " + quoted(value) +
                     " is not a GL version (expected MAJOR.MINOR such as 1.2 or 2.1)"};
    }
    return *v;
}

Result<int> parse_max_texture_units(std::string_view value, std::string_view source) {
    const std::string_view t = trim(value);
    int n = 0;
    auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), n);
    if (t.empty() || ec != std::errc{} || ptr != t.data() + t.size() || n < 1 || n > 64) {
        return Error{std::string(source) + ": " + quoted(value) +
                     " is not a texture-unit count (expected an integer from 1 to 64)"};
    }
    return n;
}

Result<CapabilityMask> mask_from_environment(const EnvLookup& lookup) {
    auto get = [&](const char* name) -> std::string_view {
        const char* v = lookup ? lookup(name) : std::getenv(name);
        return v ? std::string_view(v) : std::string_view();
    };
    CapabilityMask mask;
    if (auto v = get("TANGENT_DISABLE_EXTENSIONS"); !v.empty()) {
        auto r = parse_extension_list(v, "TANGENT_DISABLE_EXTENSIONS");
        if (!r) {
            return Error{r.error()};
        }
        mask.disabled_extensions = std::move(r).value();
    }
    if (auto v = get("TANGENT_MAX_GL_VERSION"); !v.empty()) {
        auto r = parse_max_gl_version(v, "TANGENT_MAX_GL_VERSION");
        if (!r) {
            return Error{r.error()};
        }
        mask.max_gl_version = *r;
    }
    if (auto v = get("TANGENT_MAX_TEXTURE_UNITS"); !v.empty()) {
        auto r = parse_max_texture_units(v, "TANGENT_MAX_TEXTURE_UNITS");
        if (!r) {
            return Error{r.error()};
        }
        mask.max_texture_units = *r;
    }
    if (auto v = get("TANGENT_TECHNIQUE"); !v.empty()) {
        auto r = parse_technique(v, "TANGENT_TECHNIQUE");
        if (!r) {
            return Error{r.error()};
        }
        mask.technique = *r;
    }
    return mask;
}

const std::vector<MaskPreset>& mask_presets() {
    static const std::vector<MaskPreset> presets = [] {
        std::vector<std::string> every;
        for (std::size_t i = 0; i < kFeatureCount; ++i) {
            every.emplace_back(feature_extensions(Feature(i)).front());
        }
        return std::vector<MaskPreset>{
            {"gl11", "GL 1.1", {every, GlVersion{1, 1}, std::nullopt, std::nullopt}},
            {"gl13",
             "1.3, no GLSL",
             {{"GL_ARB_shader_objects"}, GlVersion{1, 3}, std::nullopt, std::nullopt}},
            {"units2", "2 units", {{"GL_ARB_shader_objects"}, std::nullopt, 2, std::nullopt}},
        };
    }();
    return presets;
}

Result<CapabilityMask> mask_preset(std::string_view name, std::string_view source) {
    std::string known;
    for (const MaskPreset& p : mask_presets()) {
        if (p.name == name) {
            return p.mask;
        }
        known += (known.empty() ? "" : ", ") + p.name;
    }
    return Error{std::string(source) + ": unknown preset '" + std::string(name) + "' (expected " +
                 known + ")"};
}

Result<GlProfile> gl_profile_from_environment(const EnvLookup& lookup) {
    const char* v = lookup ? lookup("TANGENT_GL_PROFILE") : std::getenv("TANGENT_GL_PROFILE");
    if (!v || !*v) {
        return GlProfile::Compatibility;
    }
    return parse_gl_profile(v, "TANGENT_GL_PROFILE");
}

}  // namespace tangent
