#pragma once
// A per-pixel CPU evaluation of paper eq. 3 over any frame's triangles: the reference the tiers
// are measured against on glTF scenes (tangent-accuracy --scene). Exact ray-triangle hits,
// attributes interpolated with perspective-correct barycentrics, the normal map and diffuse
// texture sampled bilinearly at level 0, eq. 3 in double precision (tangent/lighting.hpp).
// Brute force with per-item bounds tests: for small scenes.
#include <tangent/frame.hpp>
#include <tangent/frame_prep.hpp>
#include <tangent/image.hpp>
#include <tangent/material.hpp>
#include <tangent/result.hpp>

#include <functional>

namespace tangent {

struct FrameReferenceDesc {
    bool diffuse = true;
    bool specular = true;
    double max_work = 4e9;  // pixels x triangles; more is refused
};

Result<Image8> render_frame_reference(
    const FrameDesc& frame, const std::function<const PreparedMesh*(MeshHandle)>& meshes,
    const std::function<const MaterialDesc*(MaterialHandle)>& materials,
    const FrameReferenceDesc& desc = {});

}  // namespace tangent
