#include <tangent/report.hpp>

#include <nlohmann/json.hpp>

namespace tangent {

std::string capabilities_json(const Capabilities& caps, bool with_extensions) {
    nlohmann::json j;
    j["vendor"] = caps.vendor;
    j["renderer"] = caps.renderer;
    j["version_string"] = caps.version_string;
    j["gl_version"] = caps.gl_version.str();
    j["glsl_version"] = caps.has(Feature::Glsl) ? caps.glsl_version.str() : "";
    j["max_texture_units"] = caps.max_texture_units;
    j["alpha_bits"] = caps.alpha_bits;
    nlohmann::json features = nlohmann::json::object();
    nlohmann::json missing = nlohmann::json::object();
    for (std::size_t i = 0; i < kFeatureCount; ++i) {
        const Feature f = static_cast<Feature>(i);
        features[std::string(feature_name(f))] = caps.has(f);
        if (!caps.has(f)) {
            missing[std::string(feature_name(f))] = caps.missing_reason(f);
        }
    }
    j["features"] = features;
    j["missing"] = missing;
    j["extension_count"] = caps.extensions.size();
    if (with_extensions) {
        j["extensions"] = caps.extensions.names();
    }
    // Invalid UTF-8 in driver strings is replaced rather than thrown on.
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace tangent
