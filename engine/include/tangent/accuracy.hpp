#pragma once
// What the tier drew against the CPU reference of the same frame (tangent/frame_reference.hpp),
// per material and overall: the panel's Accuracy tab and the demo's --accuracy report. CPU data
// only (Tangent::io): the host reads the frame back (read_framebuffer) and hands it over.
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

// `drawn` is the frame as the tier drew it, at any size (resized to `width` x `height`, a box
// filter through OpenImageIO); the reference is rendered at that size. An error when the
// reference refuses the frame (too many triangles) or `drawn` is empty.
Result<FrameAccuracy> measure_frame_accuracy(const FrameSnapshot& frame, const Image8& drawn,
                                             int width, int height);

}  // namespace tangent
