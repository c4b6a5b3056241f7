#pragma once
// What one frame draws: plain descriptions shared by the scene graph (which builds them) and the
// renderer (which draws them). No GL here.
#include <tangent/color.hpp>
#include <tangent/debug.hpp>
#include <tangent/light_vectors.hpp>

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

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
// An environment (Renderer::add_environment); the default names none.
struct EnvironmentHandle {
    std::uint32_t index = UINT32_MAX;
    std::uint32_t generation = 0;
    bool valid() const { return index != UINT32_MAX; }
    bool operator==(const EnvironmentHandle&) const = default;
};

// A spot light's cone (KHR_lights_punctual), radians, 0 <= inner <= outer <= pi/2: a point light
// that shines along -direction, full inside `inner`, fading to 0 at `outer` (spot_attenuation).
struct SpotCone {
    double inner = 0.0;
    double outer = 0.7853981633974483;  // pi/4, glTF's default
};

struct LightDesc {
    std::uint64_t id = 0;  // stable identity for reusing light vectors; 0 = its index + 1
    LightKind kind = LightKind::Point;
    glm::dvec3 position{0.0, 0.0, 10.0};  // world space (point lights)
    glm::dvec3 direction{0.0, 0.0, 1.0};  // towards the light (directional lights); spots: -axis
    glm::vec3 color{1.0f, 1.0f, 1.0f};
    float intensity = 1.0f;
    std::optional<SpotCone> spot;  // point lights only
};

// glTF's angular attenuation of a spot at a point `to_light` away from it (point to light, any
// length): a = clamp((cos angle - cos outer) / max(0.001, cos inner - cos outer), 0, 1), squared;
// 1 for lights without a cone.
double spot_attenuation(const LightDesc& light, glm::dvec3 to_light);
// The two numbers a shader needs: a = clamp(cos angle * scale + offset, 0, 1).
glm::dvec2 spot_scale_offset(const SpotCone& cone);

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

// What render() clears before drawing: colour and depth (it owns the frame), depth only (draw over
// the host's picture, in front of nothing of it), nothing (draw into the host's depth too), or
// colour, depth and stencil (All: it owns the frame and the stencil too; on a packed depth-stencil
// buffer the cheaper clear, as clearing depth alone keeps the stencil bits, a read-modify-write of
// every pixel on software drivers; the host's stencil write mask and clear value are kept).
enum class FrameClear : std::uint8_t { ColorAndDepth, Depth, None, All };

// A rectangle of the framebuffer in GL's pixels (origin bottom-left).
struct Viewport {
    int x = 0;
    int y = 0;
    int width = 0;
    int height = 0;
};

struct FrameDesc {
    int width = 0;  // the framebuffer's size
    int height = 0;
    CameraDesc camera;
    std::span<const LightDesc> lights;
    std::span<const DrawItem> items;
    bool diffuse = true;  // global pass toggles
    bool specular = true;
    glm::vec3 clear_color{0.08f, 0.08f, 0.1f};
    // The scene ambient ka (glTF has none; the demo and the panel set it): each pixel adds
    // ao ka kd (tangent/pbr.hpp). Black: no ambient term, no pass for it.
    glm::vec3 ambient{0.0f};
    // What surrounds the scene (tangent/environment.hpp): each pixel adds
    // ao intensity (kd E(n) + F(ks) R(r, m)), the environment turned `rotation` radians about +Y.
    // None (the default): no term, no work for it. One still being prepared is drawn as the
    // environment last drawn was (none before the first is ready).
    EnvironmentHandle environment;
    float environment_intensity = 1.0f;
    float environment_rotation = 0.0f;
    FrameClear clear = FrameClear::ColorAndDepth;
    // How the frame's pixels hold colour (DESIGN §14). Linear (the paper's look): the lit values
    // themselves. Srgb (glTF scenes, Scene::set_output): encoded for display, by GL where the
    // framebuffer is sRGB-capable (GL_FRAMEBUFFER_SRGB, blending in linear light), else by
    // perpixel's shader; the fixed-function tiers without one draw unencoded and say so.
    // clear_color is linear either way.
    ColorEncoding output = ColorEncoding::Linear;
    // Where to draw (and clear: the clear is scissored to it); nullopt: the whole framebuffer.
    std::optional<Viewport> viewport;
    // What changed since an earlier frame, so the CPU work of unchanged items is skipped (a Scene
    // sets these; 0 = unknown, everything is looked at). `version` names this frame's content;
    // when `base_version` is the version of the last frame prepared, this frame equals it except
    // for the world matrices of `changed_items` (indices into items): same items in the same
    // order, same lights, camera and size.
    std::uint64_t version = 0;
    std::uint64_t base_version = 0;
    std::span<const std::uint32_t> changed_items;
};

// What the renderer did for one frame (Renderer::render returns it).
struct FrameStats {
    int passes = 0;
    std::array<int, 3> passes_per_tier{};  // indexed by Tier
    std::size_t vertices_updated = 0;      // per-vertex light vectors written this frame
    std::size_t half_vectors_updated = 0;  // ... of which also wrote H (specular planned)
    std::size_t pairs_recomputed = 0;      // (item, light) pairs whose vectors were recomputed
    std::size_t pairs_reused = 0;          // ... kept from the previous frame
    int draw_calls = 0;                    // glDrawElements calls
    std::size_t environment_items = 0;     // items drawn with the environment term
    // The frame's FrameDesc::output, and with Srgb whether GL encoded it (an sRGB-capable
    // framebuffer) rather than perpixel's shader.
    ColorEncoding output = ColorEncoding::Linear;
    bool srgb_framebuffer = false;
    // The fixed-function tiers' environment passes drawn, and the vertices whose environment
    // colours were made again (an item's pose, the eye, the environment or its material changed).
    std::size_t environment_passes = 0;
    std::size_t environment_vertices = 0;
    std::size_t triangles = 0;  // ... and the triangles they drew, every pass and instance
    // Items drawn at a coarser level of detail than their full mesh (RendererDesc::lod_pixels).
    std::size_t lod_items = 0;
    // dot3 items drawn from a subdivided copy of their mesh (RendererDesc::dot3_subdivide), and the
    // triangles of those copies.
    std::size_t subdivided_items = 0;
    std::size_t subdivided_triangles = 0;
    // Vertex and index bytes handed to GL this frame: buffer uploads, and every client array a
    // draw read, in full (the driver copies them per draw).
    std::size_t bytes_uploaded = 0;
    std::size_t buffer_bytes = 0;  // vertex and index bytes held in buffer objects after the frame
    // Texel bytes held in the renderer's textures after the frame, every mip level, as handed to
    // GL (3 bytes per RGB texel; a driver may pad them to 4).
    std::size_t texture_bytes = 0;
    // Textures the fixed-function tiers baked this frame (kd x ao, ambient and emissive; after a
    // material's load or edit, or an ambient change: 0 on a steady frame) and the CPU time of it.
    int bakes = 0;
    double bake_ms = 0.0;
    // Times the freed heap was handed back to the kernel this frame (RendererDesc::
    // return_heap_after_uploads: once after each upload that released its decoded map; 0 on a
    // steady frame).
    int heap_returns = 0;
    double cpu_ms = 0.0;         // all of render() on the CPU
    double cpu_update_ms = 0.0;  // of which preparing the frame (light vectors, baked meshes)
    // ... and inside the driver's draw calls (glDrawElements*, where llvmpipe does its vertex work
    // and triangle set-up). cpu_ms - cpu_update_ms - draw_call_ms is the renderer's own time and
    // the state calls it makes; per draw: own_us_per_draw().
    double draw_call_ms = 0.0;
    // GPU time of a recent frame (GL timer queries, read back without waiting, so 1-3 frames old);
    // -1 where the driver has no timer queries (GL < 3.3 without GL_ARB_timer_query).
    double gpu_ms = -1.0;
    std::vector<int> item_passes;  // passes drawn for each FrameDesc::items entry
    double own_us_per_draw() const {
        return draw_calls > 0 ? 1000.0 * (cpu_ms - cpu_update_ms - draw_call_ms) / draw_calls : 0.0;
    }
    FeatureCalls feature_calls;
};

}  // namespace tangent
