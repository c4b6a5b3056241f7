#pragma once
// A per-pixel CPU evaluation of paper eq. 3 over any frame's triangles: the reference the tiers
// are measured against on glTF scenes (tangent-accuracy --scene). Exact ray-triangle hits,
// attributes interpolated with perspective-correct barycentrics, each texture read through its
// mapping at level 0 (tangent/pbr.hpp), eq. 3 in double precision (tangent/lighting.hpp), BLEND
// surfaces composited front to back. Rays go through an Embree 3 BVH (the `reference` component,
// Tangent::reference), so real assets are in reach; the brute-force loop stays as its oracle.
#include <tangent/environment.hpp>
#include <tangent/frame.hpp>
#include <tangent/frame_prep.hpp>
#include <tangent/image.hpp>
#include <tangent/material.hpp>
#include <tangent/result.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

namespace tangent {

struct FrameReferenceDesc {
    bool diffuse = true;
    bool specular = true;
    // Ray casts through an Embree 3 BVH (hits re-tested in doubles); `brute_force` tests every
    // triangle instead (the oracle the tests hold Embree to), refusing more than `max_work`
    // pixels x triangles.
    bool brute_force = false;
    double max_work = 4e9;
    // When set, filled with the index (in frame.items) of the item each pixel shows, -1 for the
    // background, row by row from the top: what per-material errors are measured over.
    std::vector<std::int32_t>* hit_items = nullptr;
    // The frame's environment as prepared (Renderer::environment(frame.environment)): each pixel
    // adds ao intensity (kd E(n) + F(ks) R(r, m)) from its SH and its reflection chain, the terms
    // the renderer draws (their own errors are EnvironmentTest's). Null: none.
    const PreparedEnvironment* environment = nullptr;
};

Result<Image8> render_frame_reference(
    const FrameDesc& frame, const std::function<const PreparedMesh*(MeshHandle)>& meshes,
    const std::function<const MaterialDesc*(MaterialHandle)>& materials,
    const FrameReferenceDesc& desc = {});

// What is under pixel (x, y) (top-left origin) of `frame`: the nearest item hit by the pixel's ray,
// with the same culling as the reference (one ray: brute force, no BVH to build). For picking
// materials in the view.
struct PickResult {
    std::size_t item = 0;  // index in frame.items
    MaterialHandle material;
    double distance = 0.0;  // along the ray, from the near plane
};
std::optional<PickResult> pick_item(
    const FrameDesc& frame, const std::function<const PreparedMesh*(MeshHandle)>& meshes,
    const std::function<const MaterialDesc*(MaterialHandle)>& materials, double x, double y);

}  // namespace tangent
