#include <tangent/gltf.hpp>
#include <tangent/report.hpp>

#include <nlohmann/json.hpp>

namespace tangent {

namespace {

nlohmann::json capabilities_value(const Capabilities& caps, bool with_extensions) {
    nlohmann::json j;
    j["vendor"] = caps.vendor;
    j["renderer"] = caps.renderer;
    j["version_string"] = caps.version_string;
    j["gl_version"] = caps.gl_version.str();
    j["glsl_version"] = caps.has(Feature::Glsl) ? caps.glsl_version.str() : "";
    j["max_texture_units"] = caps.max_texture_units;
    j["alpha_bits"] = caps.alpha_bits;
    j["profile"] = caps.core_profile ? "core" : "compatibility";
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
    return j;
}

nlohmann::json stats_value(const FrameStats& stats) {
    return {{"passes", stats.passes},
            {"passes_per_tier",
             {{"gouraud", stats.passes_per_tier[0]},
              {"dot3", stats.passes_per_tier[1]},
              {"perpixel", stats.passes_per_tier[2]}}},
            {"vertices_updated", stats.vertices_updated},
            {"half_vectors_updated", stats.half_vectors_updated},
            {"pairs_recomputed", stats.pairs_recomputed},
            {"pairs_reused", stats.pairs_reused},
            {"draw_calls", stats.draw_calls},
            {"environment_items", stats.environment_items},
            {"environment_passes", stats.environment_passes},
            {"environment_vertices", stats.environment_vertices},
            {"output", stats.output == ColorEncoding::Srgb ? "srgb" : "linear"},
            {"srgb_framebuffer", stats.srgb_framebuffer},
            {"triangles", stats.triangles},
            {"lod_items", stats.lod_items},
            {"subdivided_items", stats.subdivided_items},
            {"subdivided_triangles", stats.subdivided_triangles},
            {"bytes_uploaded", stats.bytes_uploaded},
            {"buffer_bytes", stats.buffer_bytes},
            {"texture_bytes", stats.texture_bytes},
            {"bakes", stats.bakes},
            {"bake_ms", stats.bake_ms},
            {"heap_returns", stats.heap_returns},
            {"cpu_ms", stats.cpu_ms},
            {"gpu_ms", stats.gpu_ms},
            {"cpu_update_ms", stats.cpu_update_ms},
            {"draw_call_ms", stats.draw_call_ms},
            {"own_us_per_draw", stats.own_us_per_draw()}};
}

nlohmann::json timing_value(const ReportTiming& t) {
    return {{"median", t.median}, {"p95", t.p95}};
}

// Invalid UTF-8 in driver strings is replaced rather than thrown on.
std::string dump(const nlohmann::json& j) {
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

void put_optional(nlohmann::json& r, const RunReport& in) {
    if (in.panel_ms) {
        r["panel_ms"] = timing_value(*in.panel_ms);
    }
    if (in.environment) {
        r["environment"] = {{"source", in.environment->source},
                            {"sh_ms", in.environment->sh_ms},
                            {"prefilter_ms", in.environment->prefilter_ms},
                            {"levels", in.environment->levels}};
    }
    if (in.camera) {
        const glm::dvec3 e = in.camera->eye;
        r["camera"] = {{"orbited", in.camera->orbited},
                       {"eye", {e.x, e.y, e.z}},
                       {"distance", in.camera->distance}};
    }
    if (in.gltf_extensions) {
        r["gltf"]["extensions"] = {{"used", in.gltf_extensions->used},
                                   {"supported", supported_gltf_extensions()},
                                   {"ignored", in.gltf_extensions->ignored}};
    }
    if (in.scene) {
        const SceneStats& ss = *in.scene;
        r["scene"] = {{"path", in.scene_path.value_or("")},
                      {"nodes", ss.nodes},
                      {"nodes_visible", ss.nodes_visible},
                      {"nodes_culled", ss.nodes_culled},
                      {"lights", ss.lights},
                      {"lights_used", ss.lights_used},
                      {"pairs_planned", ss.pairs_planned}};
    }
}

}  // namespace

std::string capabilities_json(const Capabilities& caps, bool with_extensions) {
    return dump(capabilities_value(caps, with_extensions));
}

std::string run_report_json(const RunReport& in) {
    nlohmann::json r;
    r["gl"] = {{"vendor", in.supported.vendor},
               {"renderer", in.supported.renderer},
               {"version", in.supported.version_string}};
    r["capabilities"] = {{"supported", capabilities_value(in.supported, true)},
                         {"active", capabilities_value(in.active, true)}};
    nlohmann::json materials = nlohmann::json::array();
    for (const ReportMaterial& m : in.materials) {
        materials.push_back({{"name", m.name},
                             {"technique", tier_name(m.technique)},
                             {"reason", m.reason},
                             {"passes", m.passes},
                             {"baked_bytes", m.baked_bytes}});
    }
    r["materials"] = materials;
    r["frame_ms"] = timing_value(in.frame_ms);
    r["fps"] = in.frame_ms.median > 0.0 ? 1000.0 / in.frame_ms.median : 0.0;
    r["frames"] = in.frames;
    r["warmup_frames"] = in.warmup_frames;
    r["first_frame_ms"] = in.first_frame_ms;
    r["peak_rss_bytes"] = in.peak_rss_bytes;
    r["startup_rss_bytes"] = in.startup_rss_bytes;
    r["loaded_rss_bytes"] = in.loaded_rss_bytes;
    r["rss_anon_bytes"] = in.rss_anon_bytes;
    r["rss_file_bytes"] = in.rss_file_bytes;
    nlohmann::json samples = nlohmann::json::array();
    for (const RunReport::MemorySample& m : in.memory_samples) {
        samples.push_back({{"frame", m.frame},
                           {"rss_anon_bytes", m.rss_anon_bytes},
                           {"gl_objects", m.gl_objects}});
    }
    r["memory_samples"] = samples;
    r["image_bytes"] = in.image_bytes;
    r["image_source_bytes"] = in.image_source_bytes;
    r["size"] = {{"width", in.width}, {"height", in.height}};
    r["headless"] = in.headless;
    r["panel"] = in.panel;
    nlohmann::json files = nlohmann::json::array();
    for (const ReportMaterialFile& f : in.material_files) {
        files.push_back({{"path", f.path}, {"loaded", f.loaded}, {"error", f.error}});
    }
    r["material_files"] = files;
    r["material_reloads"] = in.material_reloads;
    r["stats"] = stats_value(in.stats);
    put_optional(r, in);
    r["gl_errors"] = in.gl_errors;
    if (in.accuracy) {
        nlohmann::json per = nlohmann::json::array();
        for (const MaterialAccuracy& m : in.accuracy->per_material) {
            per.push_back(
                {{"name", m.name}, {"rmse", m.rmse}, {"psnr_db", m.psnr_db}, {"pixels", m.pixels}});
        }
        r["accuracy"] = {{"rmse", in.accuracy->rmse},
                         {"psnr_db", in.accuracy->psnr_db},
                         {"reference_ms", in.accuracy->reference_ms},
                         {"size", {in.accuracy->width, in.accuracy->height}},
                         {"per_material", per}};
    } else if (in.accuracy_error) {
        r["accuracy"] = {{"error", *in.accuracy_error}};
    }
    nlohmann::json workarounds = nlohmann::json::array();
    for (const ReportWorkaround& w : in.workarounds) {
        workarounds.push_back({{"name", w.name}, {"reason", w.reason}, {"enabled", w.enabled}});
    }
    r["workarounds"] = workarounds;
    return dump(r) + "\n";
}

}  // namespace tangent
