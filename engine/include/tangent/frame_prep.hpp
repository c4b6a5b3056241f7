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
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace tangent {

struct Aabb {
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
    bool valid = false;
};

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

// Last computed vectors of one (item, light) pair and what they were computed from.
struct PairVectors {
    std::vector<float> l, h;  // interleaved xyz per vertex (light_vectors.hpp)
    bool has_h = false;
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

struct PreparedItem {
    bool draw = false;
    const Mesh* mesh = nullptr;  // what to draw: baked when the world matrix stretches it
    ObjectFrame frame;
    glm::dmat4 model{1.0};  // mesh space -> world ([s R | t], or the world matrix when uniform)
    std::span<const std::uint32_t> lights;        // indices into FrameDesc::lights
    std::span<const PairVectors* const> vectors;  // per entry of `lights`, when light_vectors
};

class FramePreparer {
  public:
    using MeshLookup = std::function<const PreparedMesh*(MeshHandle)>;
    using NeedsLookup = std::function<ItemNeeds(const DrawItem&)>;

    // One PreparedItem per frame.items entry. Items and pairs not seen for `keep_frames` frames
    // are forgotten.
    const std::vector<PreparedItem>& prepare(const FrameDesc& frame, const MeshLookup& meshes,
                                             const NeedsLookup& needs, PrepStats& stats);
    void clear();
    std::size_t cached_pairs() const;
    int keep_frames = 120;

  private:
    struct ItemState {
        bool has_frame = false;
        glm::dmat4 world{1.0};  // the frame below was decomposed from it
        ObjectFrame frame;
        std::uint64_t mesh_id = 0;
        glm::dmat3 stretch{1.0};
        bool uniform = true;
        Mesh baked;
        LightingStreams streams;
        std::uint64_t streams_version = 0;
        std::map<std::uint64_t, PairVectors> pairs;  // by light id
        std::uint64_t last_frame = 0;
    };
    std::unordered_map<std::uint64_t, ItemState> items_;
    std::vector<PreparedItem> out_;
    // Flat storage behind every item's spans: no allocation per item per frame.
    std::vector<std::uint32_t> light_pool_;
    std::vector<const PairVectors*> vector_pool_;
    std::vector<std::array<std::size_t, 3>> spans_;  // per item: first light, count, first vector
    std::uint64_t frame_ = 0;
    std::uint64_t next_version_ = 1;
};

}  // namespace tangent
