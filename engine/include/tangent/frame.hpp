#pragma once
// What one frame draws: plain descriptions shared by the scene graph (which builds them) and the
// renderer (which draws them). No GL here.
#include <tangent/light_vectors.hpp>

#include <glm/glm.hpp>

#include <cstdint>
#include <span>

namespace tangent {

// Handles index the renderer's tables; `generation` detects stale handles.
struct MeshHandle {
    std::uint32_t index = UINT32_MAX;
    std::uint32_t generation = 0;
};
struct MaterialHandle {
    std::uint32_t index = UINT32_MAX;
    std::uint32_t generation = 0;
};

struct LightDesc {
    std::uint64_t id = 0;  // stable identity for reusing light vectors; 0 = its index + 1
    LightKind kind = LightKind::Point;
    glm::dvec3 position{0.0, 0.0, 10.0};  // world space (point lights)
    glm::dvec3 direction{0.0, 0.0, 1.0};  // towards the light (directional lights)
    glm::vec3 color{1.0f, 1.0f, 1.0f};
    float intensity = 1.0f;
};

struct CameraDesc {
    glm::dmat4 view{1.0};
    glm::dmat4 projection{1.0};
};

struct DrawItem {
    MeshHandle mesh;
    MaterialHandle material;
    glm::dmat4 world{1.0};
    // Stable identity across frames for reusing per-vertex light vectors; 0 = the item's index.
    std::uint64_t id = 0;
    // Which of FrameDesc::lights reach it (indices); all of them when all_lights.
    bool all_lights = true;
    std::span<const std::uint32_t> lights;
};

struct FrameDesc {
    int width = 0;
    int height = 0;
    CameraDesc camera;
    std::span<const LightDesc> lights;
    std::span<const DrawItem> items;
    bool diffuse = true;  // global pass toggles
    bool specular = true;
    glm::vec3 clear_color{0.08f, 0.08f, 0.1f};
};

}  // namespace tangent
