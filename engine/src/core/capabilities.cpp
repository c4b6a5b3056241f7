#include <tangent/capabilities.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>

namespace tangent {
namespace {

bool is_digit(char c) {
    return c >= '0' && c <= '9';
}

// Reads digits at `pos`; returns false when there are none or the number overflows int.
bool read_int(std::string_view s, std::size_t& pos, int& out) {
    const std::size_t start = pos;
    while (pos < s.size() && is_digit(s[pos])) {
        ++pos;
    }
    if (pos == start) {
        return false;
    }
    auto [ptr, ec] = std::from_chars(s.data() + start, s.data() + pos, out);
    return ec == std::errc{} && ptr == s.data() + pos;
}

// "M.N" at the start of `s` (after leading spaces); the minor part must be present.
std::optional<GlVersion> leading_version(std::string_view s) {
    std::size_t pos = 0;
    while (pos < s.size() && s[pos] == ' ') {
        ++pos;
    }
    GlVersion v;
    if (!read_int(s, pos, v.major) || pos >= s.size() || s[pos] != '.') {
        return std::nullopt;
    }
    ++pos;
    if (!read_int(s, pos, v.minor)) {
        return std::nullopt;
    }
    // What follows must be a separator (" Mesa", ".1 build", "-..."), not more garbage glued on.
    if (pos < s.size() && !(s[pos] == ' ' || s[pos] == '.' || s[pos] == '-')) {
        return std::nullopt;
    }
    return v;
}

struct FeatureInfo {
    std::string_view name;
    std::vector<std::string_view> extensions;  // all required (the GLSL trio) unless `any`
    GlVersion core;
    bool any = false;  // any one of `extensions` provides it
};

const std::array<FeatureInfo, kFeatureCount>& feature_table() {
    static const std::array<FeatureInfo, kFeatureCount> table = {{
        {"multitexture", {"GL_ARB_multitexture"}, {1, 3}},
        {"texture_cube_map", {"GL_ARB_texture_cube_map"}, {1, 3}},
        {"texture_env_combine", {"GL_ARB_texture_env_combine"}, {1, 3}},
        {"texture_env_dot3", {"GL_ARB_texture_env_dot3"}, {1, 3}},
        {"glsl",
         {"GL_ARB_shader_objects", "GL_ARB_vertex_shader", "GL_ARB_fragment_shader"},
         {2, 0}},
        {"texture_edge_clamp",
         {"GL_EXT_texture_edge_clamp", "GL_SGIS_texture_edge_clamp"},
         {1, 2},
         true},
        {"separate_specular_color", {"GL_EXT_separate_specular_color"}, {1, 2}},
        {"timer_query", {"GL_ARB_timer_query"}, {3, 3}},
        {"vertex_buffer_object", {"GL_ARB_vertex_buffer_object"}, {1, 5}},
        {"instancing", {"GL_ARB_draw_instanced", "GL_ARB_instanced_arrays"}, {3, 3}},
        {"texture_storage", {"GL_ARB_texture_storage"}, {4, 2}},
        {"mirrored_repeat", {"GL_ARB_texture_mirrored_repeat"}, {1, 4}},
        {"texture_compression_s3tc", {"GL_EXT_texture_compression_s3tc"}, {0, 0}},
        {"texture_compression_rgtc", {"GL_ARB_texture_compression_rgtc"}, {3, 0}},
        {"texture_lod", {"GL_SGIS_texture_lod"}, {1, 2}},
        {"shader_texture_lod", {"GL_ARB_shader_texture_lod"}, {3, 0}},
        {"seamless_cube_map", {"GL_ARB_seamless_cube_map"}, {3, 2}},
        {"texture_srgb", {"GL_EXT_texture_sRGB"}, {2, 1}},
        {"framebuffer_srgb", {"GL_ARB_framebuffer_sRGB", "GL_EXT_framebuffer_sRGB"}, {3, 0}, true},
    }};
    return table;
}

}  // namespace

std::string GlVersion::str() const {
    return std::to_string(major) + "." + std::to_string(minor);
}

std::optional<GlVersion> parse_gl_version(std::string_view s) {
    if (s.rfind("OpenGL ES", 0) == 0) {
        return std::nullopt;
    }
    return leading_version(s);
}

std::optional<GlVersion> parse_glsl_version(std::string_view s) {
    if (s.rfind("OpenGL ES", 0) == 0) {
        return std::nullopt;
    }
    return leading_version(s);
}

Result<GlProfile> parse_gl_profile(std::string_view value, std::string_view source) {
    if (value == "core") {
        return GlProfile::Core;
    }
    if (value == "compat" || value == "compatibility") {
        return GlProfile::Compatibility;
    }
    return Error{std::string(source) + ": unknown GL profile '" + std::string(value) +
                 "' (expected compat or core)"};
}

std::optional<GlVersion> parse_version_value(std::string_view s) {
    std::size_t pos = 0;
    GlVersion v;
    if (!read_int(s, pos, v.major) || pos >= s.size() || s[pos] != '.') {
        return std::nullopt;
    }
    ++pos;
    if (!read_int(s, pos, v.minor) || pos != s.size()) {
        return std::nullopt;
    }
    return v;
}

ExtensionSet ExtensionSet::from_string(std::string_view s) {
    std::vector<std::string> names;
    std::size_t pos = 0;
    while (pos < s.size()) {
        while (pos < s.size() && std::isspace(static_cast<unsigned char>(s[pos]))) {
            ++pos;
        }
        std::size_t end = pos;
        while (end < s.size() && !std::isspace(static_cast<unsigned char>(s[end]))) {
            ++end;
        }
        if (end > pos) {
            names.emplace_back(s.substr(pos, end - pos));
        }
        pos = end;
    }
    return from_list(std::move(names));
}

ExtensionSet ExtensionSet::from_list(std::vector<std::string> names) {
    ExtensionSet set;
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    set.names_ = std::move(names);
    return set;
}

bool ExtensionSet::has(std::string_view name) const {
    return std::binary_search(names_.begin(), names_.end(), name,
                              [](std::string_view a, std::string_view b) { return a < b; });
}

void ExtensionSet::remove(std::string_view name) {
    auto it = std::lower_bound(names_.begin(), names_.end(), name,
                               [](std::string_view a, std::string_view b) { return a < b; });
    if (it != names_.end() && *it == name) {
        names_.erase(it);
    }
}

std::string_view feature_name(Feature f) {
    return feature_table()[static_cast<std::size_t>(f)].name;
}

const std::vector<std::string_view>& feature_extensions(Feature f) {
    return feature_table()[static_cast<std::size_t>(f)].extensions;
}

bool feature_any_extension(Feature f) {
    return feature_table()[static_cast<std::size_t>(f)].any;
}

GlVersion feature_core_version(Feature f) {
    return feature_table()[static_cast<std::size_t>(f)].core;
}

void compute_features(Capabilities& caps) {
    for (std::size_t i = 0; i < kFeatureCount; ++i) {
        const FeatureInfo& info = feature_table()[i];
        std::string missing;
        bool listed_any = false;
        for (std::string_view ext : info.extensions) {
            if (!caps.extensions.has(ext)) {
                missing += missing.empty() ? "" : (info.any ? " or " : ", ");
                missing += ext;
            } else {
                listed_any = true;
            }
        }
        const bool listed = info.any ? listed_any : missing.empty();
        const bool never_core = info.core == GlVersion{};
        const bool core = !never_core && caps.gl_version >= info.core;
        caps.features[i] = core || listed;
        const std::string version =
            never_core ? " (core in no GL version)"
                       : " (GL " + caps.gl_version.str() + " < " + info.core.str() + ")";
        caps.why_missing[i] = caps.features[i] ? std::string() : "missing " + missing + version;
    }
}

Capabilities capabilities_from_strings(std::string vendor, std::string renderer,
                                       std::string version_string, std::string glsl_version_string,
                                       const ExtensionSet& extensions, int max_texture_units) {
    Capabilities caps;
    caps.vendor = std::move(vendor);
    caps.renderer = std::move(renderer);
    caps.version_string = std::move(version_string);
    caps.glsl_version_string = std::move(glsl_version_string);
    caps.gl_version = parse_gl_version(caps.version_string).value_or(GlVersion{});
    caps.glsl_version = parse_glsl_version(caps.glsl_version_string).value_or(GlVersion{});
    caps.extensions = extensions;
    caps.max_texture_units = std::max(1, max_texture_units);
    compute_features(caps);
    if (!caps.has(Feature::Glsl)) {
        caps.glsl_version = {};
    }
    if (!caps.has(Feature::Multitexture)) {
        caps.max_texture_units = 1;
    }
    return caps;
}

}  // namespace tangent
