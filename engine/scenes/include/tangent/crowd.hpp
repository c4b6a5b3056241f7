#pragma once
// The benchmark scene for scale (DESIGN §9, `tangent-demo --scene crowd:N[:moving%]`): N nodes in a
// grid sharing one bump-mapped, specular 24x12 sphere, three materials in rotation (the paper's
// bump_specular sphere in three tints), one point light, a camera node that sees them all.
// Deterministic and generated in memory: the same N gives the same scene, frame for frame.
#include <tangent/renderer.hpp>
#include <tangent/result.hpp>
#include <tangent/scene.hpp>

#include <array>
#include <string_view>
#include <vector>

namespace tangent {

struct CrowdDesc {
    int count = 1000;
    double moving_percent = 0.0;  // of the nodes, turning each frame (animate_crowd)
    int segments = 24;            // around the equator (rings = segments / 2)
    int texture_width = 256;      // per material (height = width / 2)
    // The sphere with authored levels of detail (Mesh::lods), as a game's asset carries them:
    // spheres of a half, a third and a quarter of the segments. Without, a renderer asked for
    // levels simplifies the sphere itself.
    bool authored_lods = false;
};
inline constexpr int kMaxCrowd = 1'000'000;

// "crowd:N" or "crowd:N:P" (P percent moving, 0-100). An error names what is wrong.
Result<CrowdDesc> parse_crowd(std::string_view spec);
bool is_crowd_spec(std::string_view scene);  // starts with "crowd:"

struct CrowdNodes {
    MeshHandle mesh;
    std::array<MaterialHandle, 3> materials;
    std::vector<NodeHandle> nodes;    // row by row
    std::vector<std::size_t> moving;  // indices into `nodes` that animate_crowd turns
    NodeHandle light;
    NodeHandle camera;
    Aabb bounds;  // of every sphere
};
CrowdNodes add_crowd(Renderer& renderer, Scene& scene, const CrowdDesc& desc);

// Turns the moving nodes to their pose for frame `frame` (about their own vertical axis).
void animate_crowd(Scene& scene, const CrowdNodes& crowd, std::uint64_t frame);

}  // namespace tangent
