#pragma once
// Machine-readable descriptions of engine state, as JSON text (so no JSON library header leaks).
#include <tangent/accuracy.hpp>
#include <tangent/capabilities.hpp>
#include <tangent/frame.hpp>
#include <tangent/scene.hpp>
#include <tangent/tier.hpp>

#include <glm/glm.hpp>

#include <optional>
#include <string>
#include <vector>

namespace tangent {

// {"gl_version": "4.5", "version_string": ..., "vendor": ..., "renderer": ..., "glsl_version": ...,
//  "max_texture_units": N, "features": {"multitexture": true, ...}, "missing": {"glsl": "..."},
//  "extensions": [...]}. `with_extensions` = false leaves the (long) extension list out.
std::string capabilities_json(const Capabilities& caps, bool with_extensions = true);

struct ReportMaterial {
    std::string name;
    Tier technique = Tier::Gouraud;
    std::string reason;
    int passes = 0;  // over the last frame's items drawn with it
    // Bytes of the kd and ks maps resolve_pbr baked from a glTF material's textures, decoded (0 for
    // a material with none), whether held now or released after their upload (image_bytes says
    // what is held); the fixed-function tiers' ambient bakes are in GL, in stats.texture_bytes.
    std::size_t baked_bytes = 0;
};

struct ReportTiming {
    double median = 0.0;
    double p95 = 0.0;
};

struct ReportCamera {
    bool orbited = false;
    glm::dvec3 eye{0.0};
    double distance = 0.0;
};

struct ReportMaterialFile {
    std::string path;
    bool loaded = false;
    std::string error;
};

// The frame's environment (FrameDesc::environment): what it came from and what preparing it cost.
struct ReportEnvironment {
    std::string source;  // "studio" or the image's path
    double sh_ms = 0.0;
    double prefilter_ms = 0.0;
    int levels = 0;  // of the prefiltered chain
};

struct ReportWorkaround {
    std::string name;
    std::string reason;
    bool enabled = true;
};

// A run of frames as a host reports it (the demo's --report, DESIGN §9): filled from the structs
// the engine already has, written by run_report_json.
struct RunReport {
    Capabilities supported;
    Capabilities active;
    std::vector<ReportMaterial> materials;
    ReportTiming frame_ms;  // over the frames after the warm-up
    std::size_t frames = 0;
    // The first frames upload textures and buffers and build programs: kept out of frame_ms.
    std::size_t warmup_frames = 0;
    double first_frame_ms = 0.0;
    // Peak resident memory of the process so far (VmHWM), in bytes; 0 where unknown.
    std::size_t peak_rss_bytes = 0;
    // Resident memory when the host's main() started (the libraries and their static
    // initializers, before any context or asset); 0 where the host did not say.
    std::size_t startup_rss_bytes = 0;
    // Resident memory once the host loaded its scene, before its first frame (0 where it did not
    // say): what the level's CPU copies hold between its load and its uploads.
    std::size_t loaded_rss_bytes = 0;
    // Resident memory when the report is made, split: anonymous (heap, the driver's textures) and
    // file-backed (the mapped code of the libraries: LLVM for llvmpipe, OpenImageIO's plugins).
    std::size_t rss_anon_bytes = 0;
    std::size_t rss_file_bytes = 0;
    // Over a run of a known length: anonymous resident memory and the renderer's live GL objects
    // after each tenth of it (a soak reads whether they stay flat).
    struct MemorySample {
        std::size_t frame = 0;
        std::size_t rss_anon_bytes = 0;
        int gl_objects = 0;
    };
    std::vector<MemorySample> memory_samples;
    // CPU pixels of the materials' images held now (each shared image once): the decoded glTF maps
    // and the kd and ks resolve_pbr baked. A map with a source is released once uploaded
    // (RendererDesc::release_uploaded_images) and decoded again when read (the reference, the
    // panel's accuracy tab, an edit); the base colour and metal/rough textures are released once
    // baked (tangent/pbr.hpp). So after a frame this is 0 for a glTF scene the renderer drew.
    std::size_t image_bytes = 0;
    // The encoded bytes kept to decode those released images again (ImageSource, each once).
    std::size_t image_source_bytes = 0;
    int width = 0;
    int height = 0;
    bool headless = true;
    bool panel = false;
    std::optional<ReportTiming> panel_ms;
    std::optional<ReportCamera> camera;
    std::vector<ReportMaterialFile> material_files;
    std::size_t material_reloads = 0;
    FrameStats stats;  // the last frame's
    std::optional<std::string> scene_path;
    std::optional<SceneStats> scene;
    std::vector<std::string> gl_errors;
    std::vector<ReportWorkaround> workarounds;     // tangent/workarounds.hpp, with their state
    std::optional<ReportEnvironment> environment;  // "environment" in the JSON, where one was drawn
    // A glTF scene's extensions (GltfScene::extensions_used, extensions_ignored): "gltf":
    // {"extensions": {"used", "supported" (supported_gltf_extensions), "ignored"}}.
    struct GltfExtensions {
        std::vector<std::string> used, ignored;
    };
    std::optional<GltfExtensions> gltf_extensions;
    // The last frame against its CPU reference (tangent/accuracy.hpp), when asked for.
    std::optional<FrameAccuracy> accuracy;
    std::optional<std::string> accuracy_error;
};
// {"gl": {vendor, renderer, version}, "capabilities": {"supported": {...}, "active": {...}},
//  "materials": [...], "frame_ms": {median, p95}, "fps", "frames", "warmup_frames",
//  "first_frame_ms", "peak_rss_bytes", "startup_rss_bytes", "loaded_rss_bytes", "rss_anon_bytes",
//  "rss_file_bytes",
//  "memory_samples": [{frame, rss_anon_bytes, gl_objects}], "image_bytes",
//  "image_source_bytes", "size",
//  "headless", "panel",
//  "panel_ms", "camera", "material_files", "material_reloads", "stats": {...}, "scene",
//  "gl_errors", "workarounds": [{name, reason, enabled}], "accuracy": {rmse, psnr_db,
//  reference_ms, size, per_material: [{name, rmse, psnr_db, pixels}]} (or {"error"})}
std::string run_report_json(const RunReport& report);

}  // namespace tangent
