#pragma once
// What the tier drew against the CPU reference of the same frame (tangent/frame_reference.hpp),
// per material and overall: the panel's Accuracy tab and the demo's --accuracy report. CPU data
// only (Tangent::io): the host reads the frame back (read_framebuffer) and hands it over.
#include <tangent/environment.hpp>
#include <tangent/frame.hpp>
#include <tangent/frame_prep.hpp>
#include <tangent/image.hpp>
#include <tangent/material.hpp>
#include <tangent/result.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace tangent {

// A frame with everything it points at copied, so a worker thread can measure it while the host
// goes on drawing (and editing, removing) its meshes and materials.
struct FrameSnapshot {
    FrameDesc frame;  // its spans point into the members below
    std::vector<LightDesc> lights;
    std::vector<DrawItem> items;
    std::vector<std::vector<std::uint32_t>> item_lights;
    std::vector<std::pair<MeshHandle, std::shared_ptr<const PreparedMesh>>> meshes;
    std::vector<std::pair<MaterialHandle, MaterialDesc>> materials;
    // The frame's environment as prepared (Renderer::environment; snapshot_frame sets it).
    std::shared_ptr<const PreparedEnvironment> environment;

    static std::shared_ptr<FrameSnapshot> take(
        const FrameDesc& frame, const std::function<const PreparedMesh*(MeshHandle)>& meshes,
        const std::function<const MaterialDesc*(MaterialHandle)>& materials);
    const PreparedMesh* mesh(MeshHandle h) const;
    const MaterialDesc* material(MaterialHandle h) const;
};

struct MaterialAccuracy {
    MaterialHandle material;
    std::string name;
    std::size_t pixels = 0;  // pixels it covers in the reference
    double rmse = 0.0;       // over those pixels, RGB in 0..1
    double psnr_db = 0.0;
};

struct FrameAccuracy {
    int width = 0;  // the size compared at
    int height = 0;
    double rmse = 0.0;  // every pixel (OpenImageIO's compare)
    double psnr_db = 0.0;
    double reference_ms = 0.0;                   // the CPU reference's time
    std::vector<MaterialAccuracy> per_material;  // in order of first appearance in the frame
    Image8 heat;  // per pixel, the largest channel error: black 0, red 0.125, yellow 0.25+
};

// The size frames are compared at: 320 wide, with the frame's aspect.
inline constexpr int kAccuracyWidth = 320;
int accuracy_height(const FrameDesc& frame, int width = kAccuracyWidth);

// The CPU reference of a snapshot, ready to compare frames of it against: rendered at up to twice
// `width` x `height` (capped by `drawn_width`, the size frames are drawn at) and box-filtered
// down, with the item under each pixel. An error when the reference refuses the frame (too many
// triangles for the brute-force reference).
struct AccuracyReference {
    Image8 image;                     // width x height
    std::vector<std::int32_t> items;  // per pixel, index in frame.items or -1
    double reference_ms = 0.0;
};
Result<AccuracyReference> render_accuracy_reference(const FrameSnapshot& frame, int drawn_width,
                                                    int width, int height);
// `drawn` (any size, box-filtered to the reference's) against a reference of the same frame.
Result<FrameAccuracy> compare_to_reference(const FrameSnapshot& frame,
                                           const AccuracyReference& reference, const Image8& drawn);
// Both at once: `drawn` is the frame as the tier drew it, at any size. An error when the
// reference refuses the frame or `drawn` is empty.
Result<FrameAccuracy> measure_frame_accuracy(const FrameSnapshot& frame, const Image8& drawn,
                                             int width, int height);

}  // namespace tangent
