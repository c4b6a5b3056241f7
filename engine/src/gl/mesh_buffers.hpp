#pragma once
// Where a mesh's vertex data lives for GL (DESIGN §4 step 4, §12). With vertex buffers (GL 1.5 or
// GL_ARB_vertex_buffer_object) a mesh's static attributes and indices are uploaded once, into one
// array buffer and one element buffer, and every pass of every frame after that hands the driver
// offsets; without them every draw hands it client arrays, which it copies in full. The tiers draw
// through MeshArrays either way and never test which.
#include <tangent/mesh.hpp>
#include <tangent/mesh_lod.hpp>

#include <epoxy/gl.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <unordered_map>

namespace tangent {

class TierContext;

// One mesh's arrays as gl*Pointer and glDrawElements take them: offsets into `vertex_buffer` and
// `index_buffer`, or (both 0) addresses in the mesh. In buffers the positions sit at offset 0 (a
// null pointer that is not missing); only `uvs`, `uvs1` and `colors` can be absent, and then it is
// null in both forms.
struct MeshArrays {
    GLuint vertex_buffer = 0;
    GLuint index_buffer = 0;
    const void* positions = nullptr;
    const void* normals = nullptr;
    const void* uvs = nullptr;     // null when the mesh has no texture coordinates
    const void* uvs1 = nullptr;    // TEXCOORD_1; null when the mesh has none
    const void* colors = nullptr;  // COLOR_0 as 4 floats; null when the mesh has none
    const void* tangents = nullptr;
    const void* indices = nullptr;
    GLsizei index_count = 0;
    GLenum index_type = GL_UNSIGNED_INT;
    std::size_t vertex_count = 0;
    // The mesh's levels of detail (tangent/mesh_lod.hpp): their triangle lists, after the full
    // one in the element buffer (16-bit there when the mesh has at most 65,536 vertices), or their
    // addresses (32-bit).
    struct Indices {
        const void* indices = nullptr;
        GLsizei count = 0;
        GLenum type = GL_UNSIGNED_INT;
    };
    std::array<Indices, kMaxLodLevels> lods{};
    int lod_count = 0;
    // The same arrays drawing level `level` (0: the full mesh; past the last: the last).
    MeshArrays at_lod(int level) const;
    bool in_buffers() const { return vertex_buffer != 0; }
    // What one draw reading these attributes copies from client memory (0 from buffers): the
    // positions, the named attributes and the indices.
    std::size_t client_bytes(bool normals, bool uvs, bool tangents, bool uvs1 = false,
                             bool colors = false) const;
    // The coordinate set a texture reads: uvs1 where it names texCoord 1 and the mesh has it, else
    // uvs (perpixel and the reference make the same choice).
    const void* texcoords(int set) const { return set == 1 && uvs1 ? uvs1 : uvs; }
};

// The static buffers of every mesh drawn lately, by the key of its data (PreparedItem::mesh_key).
class MeshBufferCache {
  public:
    // The arrays of `mesh`, uploaded on first use when `buffers`; `owner` is the PreparedMesh it
    // came from (forget()). `frame` marks it used.
    // `lods` are the levels of the PreparedMesh `mesh` is (or was baked from).
    MeshArrays arrays(TierContext& ctx, const Mesh& mesh, std::span<const MeshLod> lods,
                      std::uint64_t key, std::uint64_t owner, bool buffers, std::uint64_t frame);
    // Frees the buffers of meshes not drawn for `keep_frames` frames (baked meshes of items gone).
    void evict(TierContext& ctx, std::uint64_t frame, int keep_frames);
    // Frees the buffers made from one PreparedMesh (a removed mesh, a level change) now.
    void forget(TierContext& ctx, std::uint64_t owner);
    void release(TierContext& ctx);
    int buffers() const { return int(2 * entries_.size()); }
    std::size_t bytes() const { return bytes_; }

  private:
    struct Entry {
        GLuint vertices = 0, indices = 0;
        MeshArrays arrays;
        std::uint64_t owner = 0;
        std::uint64_t last_frame = 0;
        std::size_t bytes = 0;
    };
    void free_entry(TierContext& ctx, Entry& e);
    template <class Pred>
    void free_if(TierContext& ctx, Pred pred);
    std::unordered_map<std::uint64_t, Entry> entries_;
    std::size_t bytes_ = 0;
};

// Client-array pointers of `mesh` itself and of its levels (no buffers).
MeshArrays client_arrays(const Mesh& mesh, std::span<const MeshLod> lods = {});

}  // namespace tangent
