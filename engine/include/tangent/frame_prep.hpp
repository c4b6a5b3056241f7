#pragma once
// The CPU half of a frame (DESIGN §4 steps 1-3), apart from the GL half that draws it: each item's
// object frame, its mesh in baked space when its world matrix stretches it, and - only for the
// items whose tier needs them - the per-vertex tangent-space light vectors of each light that
// reaches it, kept from the previous frame when nothing they depend on changed.
#include <tangent/frame.hpp>
#include <tangent/light_vectors.hpp>
#include <tangent/mesh.hpp>
#include <tangent/transform.hpp>

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace tangent {

struct Aabb {
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
    bool valid = false;
};

// The pixels of `viewport` that a mesh with `bounds` drawn under `world` can cover when `camera`
// sees it: the box's eight corners projected, rounded out by a pixel, clipped to the viewport. An
// empty rectangle (width or height 0) when the box is wholly off-screen; the whole viewport when it
// cannot be told (a corner at or behind the eye plane, invalid bounds, a non-finite matrix).
Viewport screen_rect(const Aabb& bounds, const glm::dmat4& world, const CameraDesc& camera,
                     const Viewport& viewport);

// The smallest rectangle holding both; an empty one adds nothing.
Viewport rect_union(const Viewport& a, const Viewport& b);

// A mesh ready for every tier: normals and tangents generated where missing (flat normals,
// MikkTSpace-style tangents), imported frames sanitized, triangles with out-of-range indices
// dropped, plus its light-vector streams, the vertices its triangles use and its bounds.
struct PreparedMesh {
    Mesh mesh;
    LightingStreams streams;
    std::vector<VertexRange> referenced;
    Aabb bounds;
    std::vector<std::string> warnings;
    std::uint64_t id = 0;  // unique in the process
};
std::shared_ptr<const PreparedMesh> prepare_mesh(Mesh mesh, const std::string& name = "mesh");
// The same with `levels` as its authored levels of detail (Mesh::lods), finest first: each is
// prepared as a mesh alone (its own normals and tangents where it has none), then its vertices are
// appended after the full mesh's and its triangles become the next level. An attribute the full
// mesh has and a level lacks is filled (texture coordinates 0, colours white); one only the level
// has is dropped. A level with no triangle left is left out (said in the warnings); the full
// mesh's own `lods` are replaced.
std::shared_ptr<const PreparedMesh> prepare_mesh_with_lods(Mesh mesh, std::vector<Mesh> levels,
                                                           const std::string& name = "mesh");

// Last computed vectors of one (item, light) pair and what they were computed from.
struct PairVectors {
    std::vector<float> l, h;  // interleaved xyz per vertex (light_vectors.hpp)
    bool has_h = false;
    // Unique per computed state (in its preparer): a GL copy of l/h is stale when it differs.
    std::uint64_t version = 0;
    glm::dvec3 light{0.0};
    glm::dvec3 eye{0.0};
    std::uint64_t streams_version = 0;
    std::uint64_t last_frame = 0;
};

struct PrepStats {
    std::size_t pairs_recomputed = 0;
    std::size_t pairs_reused = 0;
    std::size_t vertices_updated = 0;
    std::size_t half_vectors_updated = 0;
};

// What an item's tier and the pass toggles ask of the CPU.
struct ItemNeeds {
    bool draw = true;            // false: no pass is drawn, nothing is prepared
    bool light_vectors = false;  // the dot3 tier
    bool half_vectors = false;   // ... with a specular pass
};

// What the renderer (or any host) tells the preparer about one frame item, as data: the mesh it
// draws (null: a stale handle, nothing prepared) and what its tier needs.
struct PlannedItem {
    const PreparedMesh* mesh = nullptr;
    ItemNeeds needs;
    bool operator==(const PlannedItem& o) const {
        return mesh == o.mesh && needs.draw == o.needs.draw &&
               needs.light_vectors == o.needs.light_vectors &&
               needs.half_vectors == o.needs.half_vectors;
    }
};

struct PreparedItem {
    bool draw = false;
    const Mesh* mesh = nullptr;  // what to draw: baked when the world matrix stretches it
    std::uint64_t mesh_id = 0;   // the PreparedMesh it comes from (PreparedMesh::id)
    // Names `mesh`'s data: mesh_id for the shared mesh, a value of its own for a baked one (a GL
    // copy made under this key stays right as long as the key is drawn).
    std::uint64_t mesh_key = 0;
    ObjectFrame frame;
    glm::dmat4 model{1.0};  // mesh space -> world ([s R | t], or the world matrix when uniform)
    std::span<const std::uint32_t> lights;        // indices into FrameDesc::lights
    std::span<const PairVectors* const> vectors;  // per entry of `lights`, when light_vectors
};

class FramePreparer {
  public:
    FramePreparer();
    ~FramePreparer();
    FramePreparer(FramePreparer&&) noexcept;
    FramePreparer& operator=(FramePreparer&&) noexcept;

    // One PreparedItem per frame.items entry; `plan` has one entry per item too (shorter: the rest
    // are not drawn). Items and pairs not seen for `keep_frames` frames are forgotten. A frame
    // whose base_version is the last one prepared, with the same plan, redoes only its
    // changed_items (FrameDesc): the cost of a still scene is then nothing per item.
    const std::vector<PreparedItem>& prepare(const FrameDesc& frame,
                                             std::span<const PlannedItem> plan, PrepStats& stats);

    // The earlier form, with lookups called per item; builds the plan and calls the one above.
    template <class MeshLookup, class NeedsLookup>
    [[deprecated(
        "build a std::span<const PlannedItem> and call prepare(frame, plan, stats)")]] const std::
        vector<PreparedItem>&
        prepare(const FrameDesc& frame, const MeshLookup& meshes, const NeedsLookup& needs,
                PrepStats& stats) {
        std::vector<PlannedItem> plan;
        plan.reserve(frame.items.size());
        for (const DrawItem& item : frame.items) {
            plan.push_back({meshes(item.mesh), needs(item)});
        }
        return prepare(frame, plan, stats);
    }

    void clear();
    // Drops what is kept for items that drew this mesh (PreparedMesh::id): their baked meshes and
    // light vectors go now instead of after keep_frames (a removed mesh, a level change).
    void forget_mesh(std::uint64_t mesh_id);
    std::size_t cached_pairs() const;
    int keep_frames = 120;

  private:
    struct State;  // per-item caches and the flat span storage, in src/core/frame_prep.cpp
    std::unique_ptr<State> state_;
};

}  // namespace tangent
