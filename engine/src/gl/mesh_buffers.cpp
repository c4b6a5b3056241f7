#include "mesh_buffers.hpp"

#include "tier_module.hpp"

#include <algorithm>

namespace tangent {

std::size_t MeshArrays::client_bytes(bool with_normals, bool with_uvs, bool with_tangents,
                                     bool with_uvs1, bool with_colors) const {
    if (in_buffers()) {
        return 0;
    }
    std::size_t per_vertex = 3;
    per_vertex += with_normals ? 3 : 0;
    per_vertex += with_uvs && uvs ? 2 : 0;
    per_vertex += with_uvs1 && uvs1 ? 2 : 0;
    per_vertex += with_colors && colors ? 4 : 0;
    per_vertex += with_tangents ? 4 : 0;
    return vertex_count * per_vertex * sizeof(float) +
           std::size_t(index_count) *
               (index_type == GL_UNSIGNED_SHORT ? sizeof(std::uint16_t) : sizeof(std::uint32_t));
}

MeshArrays MeshArrays::at_lod(int level) const {
    MeshArrays a = *this;
    if (level > 0 && lod_count > 0) {
        const Indices& l = lods[std::size_t(std::min(level, lod_count) - 1)];
        a.indices = l.indices;
        a.index_count = l.count;
        a.index_type = l.type;
    }
    return a;
}

MeshArrays client_arrays(const Mesh& mesh, std::span<const MeshLod> lods) {
    MeshArrays a;
    a.positions = mesh.positions.data();
    a.normals = mesh.normals.data();
    a.uvs =
        mesh.uvs.size() == mesh.positions.size() && !mesh.uvs.empty() ? mesh.uvs.data() : nullptr;
    a.uvs1 = a.uvs && mesh.uvs1.size() == mesh.positions.size() ? mesh.uvs1.data() : nullptr;
    a.colors = mesh.colors.size() == mesh.positions.size() && !mesh.colors.empty()
                   ? mesh.colors.data()
                   : nullptr;
    a.tangents = mesh.tangents.data();
    a.indices = mesh.indices.data();
    a.index_count = GLsizei(mesh.indices.size());
    a.vertex_count = mesh.positions.size();
    a.lod_count = int(std::min(lods.size(), a.lods.size()));
    for (int k = 0; k < a.lod_count; ++k) {
        a.lods[std::size_t(k)] = {lods[std::size_t(k)].indices.data(),
                                  GLsizei(lods[std::size_t(k)].indices.size())};
    }
    return a;
}

namespace {

const void* offset(std::size_t bytes) {
    return reinterpret_cast<const void*>(bytes);
}

template <class V>
std::size_t put(std::size_t at, const std::vector<V>& v) {
    glBufferSubData(GL_ARRAY_BUFFER, GLintptr(at), GLsizeiptr(v.size() * sizeof(V)), v.data());
    return at + v.size() * sizeof(V);
}

}  // namespace

MeshArrays MeshBufferCache::arrays(TierContext& ctx, const Mesh& mesh,
                                   std::span<const MeshLod> lods, std::uint64_t key,
                                   std::uint64_t owner, bool buffers, std::uint64_t frame) {
    if (!buffers) {
        return client_arrays(mesh, lods);
    }
    auto [it, fresh] = entries_.try_emplace(key);
    Entry& e = it->second;
    e.last_frame = frame;
    if (!fresh) {
        if (e.arrays.lod_count == int(std::min(lods.size(), e.arrays.lods.size()))) {
            return e.arrays;
        }
        free_entry(ctx, e);  // levels built since it was uploaded (Renderer::set_lod_pixels)
    }
    // One array buffer: positions | normals | uvs | uvs1 | colors | tangents, each tightly packed.
    const MeshArrays client = client_arrays(mesh, lods);
    const std::size_t nv = mesh.positions.size();
    const std::size_t vertex_bytes =
        nv * (3 + 3 + (client.uvs ? 2 : 0) + (client.uvs1 ? 2 : 0) + (client.colors ? 4 : 0) + 4) *
        sizeof(float);
    const bool short_lods = nv <= 65536;
    const std::size_t lod_index_size = short_lods ? sizeof(std::uint16_t) : sizeof(std::uint32_t);
    std::size_t index_bytes = mesh.indices.size() * sizeof(std::uint32_t);
    for (int k = 0; k < client.lod_count; ++k) {
        index_bytes += std::size_t(client.lods[std::size_t(k)].count) * lod_index_size;
    }
    ctx.count(Feature::VertexBufferObject);
    glGenBuffers(1, &e.vertices);
    glGenBuffers(1, &e.indices);
    ctx.bind_array_buffer(e.vertices);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertex_bytes), nullptr, GL_STATIC_DRAW);
    e.arrays = client;
    e.arrays.vertex_buffer = e.vertices;
    e.arrays.index_buffer = e.indices;
    std::size_t at = 0;
    e.arrays.positions = offset(at);
    at = put(at, mesh.positions);
    e.arrays.normals = offset(at);
    at = put(at, mesh.normals);
    if (client.uvs) {
        e.arrays.uvs = offset(at);
        at = put(at, mesh.uvs);
    }
    if (client.uvs1) {
        e.arrays.uvs1 = offset(at);
        at = put(at, mesh.uvs1);
    }
    if (client.colors) {
        e.arrays.colors = offset(at);
        at = put(at, mesh.colors);
    }
    e.arrays.tangents = offset(at);
    put(at, mesh.tangents);
    // Filled through the array target: the element binding belongs to whichever vertex array
    // object is bound (none of ours yet on a core profile, where binding it there is an error).
    // The full triangle list, then each level's.
    ctx.bind_array_buffer(e.indices);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(index_bytes), nullptr, GL_STATIC_DRAW);
    e.arrays.indices = offset(0);
    at = put(0, mesh.indices);
    for (int k = 0; k < client.lod_count; ++k) {
        MeshArrays::Indices& l = e.arrays.lods[std::size_t(k)];
        l.indices = offset(at);
        if (short_lods) {
            const std::vector<std::uint32_t>& wide = lods[std::size_t(k)].indices;
            at = put(at, std::vector<std::uint16_t>(wide.begin(), wide.end()));
            l.type = GL_UNSIGNED_SHORT;
        } else {
            at = put(at, lods[std::size_t(k)].indices);
        }
    }
    e.owner = owner;
    e.bytes = vertex_bytes + index_bytes;
    bytes_ += e.bytes;
    ctx.stats->bytes_uploaded += e.bytes;
    return e.arrays;
}

void MeshBufferCache::free_entry(TierContext& ctx, Entry& e) {
    ctx.count(Feature::VertexBufferObject);
    ctx.forget_buffer(e.vertices);
    ctx.forget_buffer(e.indices);
    glDeleteBuffers(1, &e.vertices);
    glDeleteBuffers(1, &e.indices);
    bytes_ -= e.bytes;
}

template <class Pred>
void MeshBufferCache::free_if(TierContext& ctx, Pred pred) {
    for (auto it = entries_.begin(); it != entries_.end();) {
        if (pred(it->second)) {
            free_entry(ctx, it->second);
            it = entries_.erase(it);
        } else {
            ++it;
        }
    }
}

void MeshBufferCache::evict(TierContext& ctx, std::uint64_t frame, int keep_frames) {
    free_if(ctx, [&](const Entry& e) { return frame - e.last_frame > std::uint64_t(keep_frames); });
}

void MeshBufferCache::forget(TierContext& ctx, std::uint64_t owner) {
    free_if(ctx, [&](const Entry& e) { return e.owner == owner; });
}

void MeshBufferCache::release(TierContext& ctx) {
    for (auto& [key, e] : entries_) {
        free_entry(ctx, e);
    }
    entries_.clear();
}

}  // namespace tangent
