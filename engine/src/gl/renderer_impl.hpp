#pragma once
// Internals of tangent::Renderer (engine/src/gl only): the handle tables, the tier modules, the
// frame preparer, GPU timing.
#include "host_state.hpp"
#include "tier_module.hpp"

#include <tangent/frame_prep.hpp>
#include <tangent/renderer.hpp>
#include <tangent/transform.hpp>

#include <epoxy/gl.h>

#include <array>
#include <chrono>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tangent {

// Slots are reused after removal; a removal bumps the slot's generation, so old handles go stale.
struct MeshEntry {
    std::shared_ptr<const PreparedMesh> data;
    std::vector<MeshLod> lods;  // built once lod_pixels > 0 (add_mesh, set_lod_pixels)
    // dot3's subdivided copies, by level (RendererDesc::dot3_subdivide), made on first use.
    std::array<std::shared_ptr<const PreparedMesh>, 5> subdivided{};
    double longest_edge = -1.0;  // of data's triangles, mesh units (-1: not measured yet)
    bool lods_built = false;     // a mesh may have no level worth keeping
    std::uint32_t generation = 1;
    bool alive = false;
};

struct MaterialEntry {
    MaterialDesc desc;
    std::optional<Tier> forced;
    TierChoice choice;
    std::uint32_t generation = 1;
    bool alive = false;
    MaterialGl gl;
    // A tier that could not draw it (its shader did not build) and why: it is capped below that.
    std::optional<Tier> failed_tier;
    std::string failure;
    // Its maps were released after its first draw (the ones its tier did not upload too): set
    // again by an edit that changes a map.
    bool maps_released = false;
};

// GL_TIME_ELAPSED queries in a ring, read back only when available (never a stall).
class GpuTimer {
  public:
    void create();
    void destroy();
    bool enabled() const { return enabled_; }
    void begin();
    void end();
    double last_ms() const { return last_ms_; }

  private:
    bool enabled_ = false;
    std::array<GLuint, 4> queries_{};
    std::array<bool, 4> pending_{};
    std::size_t next_ = 0;
    double last_ms_ = -1.0;
};

// An environment: prepared on a worker thread (`pending`), then uploaded once as a cube map.
struct EnvironmentEntry {
    std::shared_future<std::shared_ptr<const PreparedEnvironment>> pending;
    // The prepared environment once the worker is done, else null (never blocks).
    const PreparedEnvironment* ready() const {
        return pending.valid() &&
                       pending.wait_for(std::chrono::seconds(0)) == std::future_status::ready
                   ? pending.get().get()
                   : nullptr;
    }
    GLuint texture = 0;
    std::uint32_t generation = 1;
    bool alive = false;
};

struct Renderer::Impl {
    std::vector<EnvironmentEntry> environments;
    std::optional<std::uint32_t> shown_environment;  // the slot the last lit frame drew
    FrameEnvironment frame_environment;
    bool seamless_on = false;  // this frame switched GL_TEXTURE_CUBE_MAP_SEAMLESS on
    bool srgb_on = false;      // ... and GL_FRAMEBUFFER_SRGB (FrameDesc::output, an sRGB target)
    // How the frame's output is encoded (FrameDesc::output): GL_FRAMEBUFFER_SRGB on where the draw
    // framebuffer is sRGB-capable, else the shader's encoding (TierContext::shader_encodes).
    void begin_output(const FrameDesc& f);
    // The draw framebuffer's alpha bits, read each frame: dot3 needs destination alpha (it holds
    // N.L between its passes). Where it comes or goes, every material's tier is chosen again, and
    // the choice says why ("no destination alpha in the framebuffer").
    void follow_target_alpha();
    // The frame's environment into ctx.environment (null: none), uploading it when it is ready.
    void resolve_environment(const FrameDesc& f);
    EnvironmentEntry* environment_entry(EnvironmentHandle h);
    const EnvironmentEntry* environment_entry(EnvironmentHandle h) const {
        return const_cast<Impl*>(this)->environment_entry(h);
    }
    void release_environments();
    Capabilities supported;
    Capabilities active;
    CapabilityMask mask;
    RendererDesc desc;
    std::vector<MeshEntry> meshes;
    std::vector<MaterialEntry> materials;
    std::vector<std::uint32_t> free_meshes, free_materials;  // slots to reuse
    std::vector<std::uint32_t> live_materials;               // slot indices, in order of adding
    std::size_t live_meshes = 0;
    // The last frame's (mesh, material) pairs: what "in use" means for remove_material.
    std::vector<std::pair<MeshHandle, MaterialHandle>> last_items;
    FramePreparer preparer;
    FrameStats stats;
    std::uint64_t frame = 0;
    TierContext ctx;
    std::array<std::unique_ptr<TierModule>, 3> tiers;  // indexed by Tier
    GpuTimer timer;
    HostState host;
    MeshBufferCache mesh_buffers;           // static vertex data, shared by every tier
    std::vector<PlannedItem> plan_scratch;  // reused every frame
    std::vector<std::uint32_t> order;       // the items in drawing order (sort_items)
    std::vector<double> blend_depth;        // by item: a BLEND item's view depth (sort_items)
    std::vector<int> item_lod;              // by item: the level of detail it draws (sort_items)
    std::vector<int> item_subdivision;      // by item: dot3's subdivision level (plan)
    // The subdivision level item i needs for this frame's lights and eye (dot3, specular), and
    // the copy it then draws.
    int subdivision_for(const FrameDesc& f, std::size_t i, MeshEntry& e) const;
    const PreparedMesh* subdivided(MeshEntry& e, int levels);
    std::vector<TierItem> run_scratch;  // the run draw_run hands its tier
    // The pixels whose destination alpha a tier used as scratch this frame (the screen rectangles
    // of those items); end_frame sets alpha back to 1 there only.
    Viewport alpha_rect{};
    // The passes each item of the frame draws (global and material toggles), set by plan().
    struct ItemPasses {
        bool diffuse = false;
        bool specular = false;
    };
    std::vector<ItemPasses> item_passes;

    TierModule& tier(Tier t) { return *tiers[static_cast<std::size_t>(t)]; }
    void choose(MaterialEntry& m);
    void release_unused();
    void release_textures(MaterialEntry& m);
    void drop_changed_textures(MaterialEntry& e, const MaterialDesc& next);
    // What each item needs of the frame preparer, and its tier, as data (no callbacks).
    void plan(const FrameDesc& f, std::vector<PlannedItem>& out);
    void draw_item(const FrameDesc& f, std::size_t i, const PreparedItem& it, glm::dvec3 eye);
    // Items order[k, end) that the tier can draw as one run (end = k + 1 when it cannot).
    std::size_t run_end(const FrameDesc& f, const std::vector<PreparedItem>& prepared,
                        std::size_t k) const;
    void draw_run(const FrameDesc& f, const std::vector<PreparedItem>& prepared, std::size_t k,
                  std::size_t end, glm::dvec3 eye);
    // What draw_item and draw_run share: the mesh's arrays, the positions, front face, culling.
    MeshArrays set_up_item(const FrameDesc& f, std::size_t i, const PreparedItem& it,
                           const MaterialEntry& mat);
    int choose_lod(const FrameDesc& f, std::size_t i, const PreparedItem& it, const MeshEntry& e,
                   const MaterialEntry& mat, glm::dvec3 eye) const;
    void finish_item(const FrameDesc& f, MaterialEntry& mat, const TierDrawn& drawn,
                     std::span<const std::uint32_t> items);
    void sort_items(const FrameDesc& f, const std::vector<PreparedItem>& prepared, glm::dvec3 eye);
    void begin_frame(const FrameDesc& f);
    void end_frame();
    // Releases the maps the item just drawn read and left for its end (TierContext::uploaded).
    void release_uploaded();
    // Says which of the item's maps could not be decoded (TierContext::take_failed_decodes).
    void report_failed_decodes(const MaterialEntry& mat);
};

}  // namespace tangent
