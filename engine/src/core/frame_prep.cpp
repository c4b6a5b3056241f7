#include <tangent/frame_prep.hpp>
#include <tangent/tangent_frames.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>

namespace tangent {

std::shared_ptr<const PreparedMesh> prepare_mesh(Mesh mesh, const std::string& name) {
    static std::atomic<std::uint64_t> next_id{1};
    auto p = std::make_shared<PreparedMesh>();
    const std::size_t n = mesh.positions.size();
    std::vector<std::uint32_t> good;
    good.reserve(mesh.indices.size());
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        if (mesh.indices[t] < n && mesh.indices[t + 1] < n && mesh.indices[t + 2] < n) {
            good.insert(good.end(), mesh.indices.begin() + std::ptrdiff_t(t),
                        mesh.indices.begin() + std::ptrdiff_t(t) + 3);
        }
    }
    const std::size_t dropped = mesh.indices.size() / 3 - good.size() / 3;
    if (dropped > 0) {
        p->warnings.push_back(name + ": dropped " + std::to_string(dropped) +
                              " triangle(s) with out-of-range indices");
    }
    if (mesh.indices.size() % 3 != 0) {
        p->warnings.push_back(name + ": ignored " + std::to_string(mesh.indices.size() % 3) +
                              " trailing index(es) that make no triangle");
    }
    mesh.indices = std::move(good);
    if (mesh.normals.size() != n) {
        generate_flat_normals(mesh);
    }
    if (mesh.tangents.size() != mesh.positions.size()) {
        generate_tangents(mesh);
    }
    sanitize_frames(mesh);
    p->referenced = referenced_ranges(mesh.indices, mesh.positions.size());
    for (const glm::vec3& v : mesh.positions) {
        const glm::dvec3 d(v);
        if (!p->bounds.valid) {
            p->bounds = {d, d, true};
        } else {
            p->bounds.min = glm::min(p->bounds.min, d);
            p->bounds.max = glm::max(p->bounds.max, d);
        }
    }
    p->streams = make_lighting_streams(mesh);
    p->mesh = std::move(mesh);
    p->id = next_id++;
    return p;
}

const std::vector<PreparedItem>& FramePreparer::prepare(const FrameDesc& f,
                                                        const MeshLookup& meshes,
                                                        const NeedsLookup& needs,
                                                        PrepStats& stats) {
    ++frame_;
    out_.assign(f.items.size(), PreparedItem{});
    light_pool_.clear();
    vector_pool_.clear();
    spans_.assign(f.items.size(), {0, 0, 0});
    const glm::dvec3 eye_world = glm::dvec3(glm::inverse(f.camera.view)[3]);
    for (std::size_t i = 0; i < f.items.size(); ++i) {
        const DrawItem& item = f.items[i];
        PreparedItem& out = out_[i];
        const PreparedMesh* pm = meshes(item.mesh);
        const ItemNeeds need = needs(item);
        if (!pm || !need.draw) {
            continue;
        }
        const std::uint64_t id = item.id != 0 ? item.id : (std::uint64_t(1) << 63) | i;
        ItemState& st = items_[id];
        st.last_frame = frame_;
        // The polar decomposition is the costly part of a static item: redo it only on change.
        if (!st.has_frame || st.world != item.world) {
            st.frame = decompose_world(item.world);
            st.world = item.world;
            st.has_frame = true;
        }
        out.frame = st.frame;
        if (out.frame.singular) {
            continue;  // zero volume: nothing to light or see
        }
        out.draw = true;
        const std::size_t first_light = light_pool_.size();
        if (item.all_lights) {
            for (std::uint32_t j = 0; j < f.lights.size(); ++j) {
                light_pool_.push_back(j);
            }
        } else {
            for (std::uint32_t j : item.lights) {
                if (j < f.lights.size()) {
                    light_pool_.push_back(j);
                }
            }
        }
        spans_[i] = {first_light, light_pool_.size() - first_light, vector_pool_.size()};
        double stretch_change = 0.0;
        for (int a = 0; a < 3; ++a) {
            for (int b = 0; b < 3; ++b) {
                stretch_change =
                    std::max(stretch_change, std::abs(st.stretch[a][b] - out.frame.stretch[a][b]));
            }
        }
        if (st.mesh_id != pm->id || st.uniform != out.frame.uniform || stretch_change > 1e-9) {
            st.mesh_id = pm->id;
            st.uniform = out.frame.uniform;
            st.stretch = out.frame.stretch;
            st.baked = out.frame.uniform ? Mesh{} : bake_stretch(pm->mesh, out.frame.stretch);
            st.streams = out.frame.uniform ? LightingStreams{} : make_lighting_streams(st.baked);
            st.streams_version = next_version_++;
        }
        out.mesh = out.frame.uniform ? &pm->mesh : &st.baked;
        if (out.frame.uniform) {
            out.model = item.world;
        } else {
            out.model = glm::dmat4(out.frame.rotation * out.frame.scale);
            out.model[3] = glm::dvec4(out.frame.translation, 1.0);
        }
        if (!need.light_vectors) {
            continue;  // perpixel and gouraud need nothing per vertex
        }
        const LightingStreams& streams = out.frame.uniform ? pm->streams : st.streams;
        const glm::dvec3 eye = world_point_to_baked(out.frame, eye_world);
        const std::size_t nv = streams.count;
        for (std::size_t k = first_light; k < light_pool_.size(); ++k) {
            const std::uint32_t j = light_pool_[k];
            const LightDesc& l = f.lights[j];
            const std::uint64_t lid = l.id != 0 ? l.id : j + 1;
            PairVectors& p = st.pairs[lid];
            p.last_frame = frame_;
            const glm::dvec3 lb = l.kind == LightKind::Point
                                      ? world_point_to_baked(out.frame, l.position)
                                      : world_direction_to_baked(out.frame, l.direction);
            const bool same = p.streams_version == st.streams_version && !p.l.empty() &&
                              p.light == lb && (!need.half_vectors || (p.has_h && p.eye == eye));
            if (same) {
                ++stats.pairs_reused;
            } else {
                p.l.resize(3 * nv);
                if (need.half_vectors) {
                    p.h.resize(3 * nv);
                }
                LightVectorRequest req;
                req.kind = l.kind;
                req.light = glm::vec3(lb);
                req.eye = glm::vec3(eye);
                req.want_half = need.half_vectors;
                compute_light_vectors(streams, req, pm->referenced, p.l.data(),
                                      need.half_vectors ? p.h.data() : nullptr);
                p.has_h = need.half_vectors;
                p.light = lb;
                p.eye = eye;
                p.streams_version = st.streams_version;
                ++stats.pairs_recomputed;
                for (const VertexRange& r : pm->referenced) {
                    stats.vertices_updated += r.end - r.begin;
                    stats.half_vectors_updated += need.half_vectors ? r.end - r.begin : 0;
                }
            }
            vector_pool_.push_back(&p);
        }
    }
    for (std::size_t i = 0; i < out_.size(); ++i) {
        const auto [first, count, first_vector] = spans_[i];
        out_[i].lights = std::span<const std::uint32_t>(light_pool_.data() + first, count);
        const std::size_t nvec = out_[i].draw && first_vector < vector_pool_.size()
                                     ? std::min(count, vector_pool_.size() - first_vector)
                                     : 0;
        out_[i].vectors =
            std::span<const PairVectors* const>(vector_pool_.data() + first_vector, nvec);
    }
    for (auto it = items_.begin(); it != items_.end();) {
        ItemState& st = it->second;
        if (frame_ - st.last_frame > std::uint64_t(keep_frames)) {
            it = items_.erase(it);
            continue;
        }
        for (auto p = st.pairs.begin(); p != st.pairs.end();) {
            p = frame_ - p->second.last_frame > std::uint64_t(keep_frames) ? st.pairs.erase(p)
                                                                           : std::next(p);
        }
        ++it;
    }
    return out_;
}

void FramePreparer::clear() {
    items_.clear();
    out_.clear();
}

std::size_t FramePreparer::cached_pairs() const {
    std::size_t n = 0;
    for (const auto& [id, st] : items_) {
        n += st.pairs.size();
    }
    return n;
}

}  // namespace tangent
