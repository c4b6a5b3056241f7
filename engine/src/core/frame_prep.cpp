#include <tangent/frame_prep.hpp>
#include <tangent/tangent_frames.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

namespace tangent {

namespace {

// Drops the triangles of `indices` with an index >= n, and a trailing part-triangle; how many
// triangles went.
std::size_t keep_whole_triangles(std::vector<std::uint32_t>& indices, std::size_t n) {
    std::vector<std::uint32_t> good;
    good.reserve(indices.size());
    for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
        if (indices[t] < n && indices[t + 1] < n && indices[t + 2] < n) {
            good.insert(good.end(), indices.begin() + std::ptrdiff_t(t),
                        indices.begin() + std::ptrdiff_t(t) + 3);
        }
    }
    const std::size_t dropped = indices.size() / 3 - good.size() / 3;
    indices = std::move(good);
    return dropped;
}

// Authored levels index the vertices as they are; what splits them drops the levels, said.
void drop_lods(Mesh& mesh, const std::string& name, const char* why,
               std::vector<std::string>& warnings) {
    if (!mesh.lods.empty()) {
        warnings.push_back(name + ": its levels of detail were dropped: " + why);
        mesh.lods.clear();
    }
}

// prepare_mesh's work on the mesh itself: whole triangles in range, normals and tangents where
// missing, sanitized frames. Generating normals splits the vertices (flat shading), so authored
// levels over the old ones go then, said.
void prepare_geometry(Mesh& mesh, const std::string& name, std::vector<std::string>& warnings) {
    const std::size_t n = mesh.positions.size(), trailing = mesh.indices.size() % 3;
    if (const std::size_t dropped = keep_whole_triangles(mesh.indices, n); dropped > 0) {
        warnings.push_back(name + ": dropped " + std::to_string(dropped) +
                           " triangle(s) with out-of-range indices");
    }
    if (trailing != 0) {
        warnings.push_back(name + ": ignored " + std::to_string(trailing) +
                           " trailing index(es) that make no triangle");
    }
    for (std::size_t k = 0; k < mesh.lods.size(); ++k) {
        if (const std::size_t dropped = keep_whole_triangles(mesh.lods[k], n); dropped > 0) {
            warnings.push_back(name + ": level of detail " + std::to_string(k + 1) + ": dropped " +
                               std::to_string(dropped) + " triangle(s) with out-of-range indices");
        }
    }
    if (mesh.normals.size() != n) {
        drop_lods(mesh, name, "it has no normals, and flat ones split its vertices", warnings);
        generate_flat_normals(mesh);
    }
    if (mesh.tangents.size() != mesh.positions.size()) {
        // (prepare_mesh_with_lods gives each level its own first.)
        drop_lods(mesh, name,
                  "it has no tangents, and generated ones split its vertices at mirrored seams",
                  warnings);
        generate_tangents(mesh);
    }
    sanitize_frames(mesh);
}

std::shared_ptr<PreparedMesh> finish_prepared(Mesh mesh, std::vector<std::string> warnings) {
    static std::atomic<std::uint64_t> next_id{1};
    auto p = std::make_shared<PreparedMesh>();
    p->warnings = std::move(warnings);
    // The vertices the light vectors are computed for: the full mesh's and its levels'.
    std::vector<std::uint32_t> used = mesh.indices;
    for (const std::vector<std::uint32_t>& l : mesh.lods) {
        used.insert(used.end(), l.begin(), l.end());
    }
    p->referenced = referenced_ranges(used, mesh.positions.size());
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

// Appends `from`'s attribute `a` to `to`'s, or fills it with `fill` where `from` lacks it; an
// attribute `to` does not have stays absent.
template <class T>
void append_attribute(std::vector<T>& to, std::size_t to_vertices, const std::vector<T>& from,
                      std::size_t from_vertices, const T& fill) {
    if (to.size() != to_vertices) {
        return;
    }
    if (from.size() == from_vertices) {
        to.insert(to.end(), from.begin(), from.end());
    } else {
        to.insert(to.end(), from_vertices, fill);
    }
}

// `level`'s vertices after `mesh`'s, its triangles the next of mesh.lods.
void append_level(Mesh& mesh, const Mesh& level) {
    const std::size_t n = mesh.positions.size(), m = level.positions.size();
    append_attribute(mesh.normals, n, level.normals, m, glm::vec3(0.0f, 0.0f, 1.0f));
    append_attribute(mesh.uvs, n, level.uvs, m, glm::vec2(0.0f));
    append_attribute(mesh.uvs1, n, level.uvs1, m, glm::vec2(0.0f));
    append_attribute(mesh.colors, n, level.colors, m, glm::vec4(1.0f));
    append_attribute(mesh.tangents, n, level.tangents, m, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    mesh.positions.insert(mesh.positions.end(), level.positions.begin(), level.positions.end());
    std::vector<std::uint32_t>& indices = mesh.lods.emplace_back();
    indices.reserve(level.indices.size());
    for (const std::uint32_t i : level.indices) {
        indices.push_back(std::uint32_t(n) + i);
    }
}

}  // namespace

std::shared_ptr<const PreparedMesh> prepare_mesh(Mesh mesh, const std::string& name) {
    std::vector<std::string> warnings;
    prepare_geometry(mesh, name, warnings);
    return finish_prepared(std::move(mesh), std::move(warnings));
}

std::shared_ptr<const PreparedMesh> prepare_mesh_with_lods(Mesh mesh, std::vector<Mesh> levels,
                                                           const std::string& name) {
    std::vector<std::string> warnings;
    mesh.lods.clear();
    prepare_geometry(mesh, name, warnings);
    for (std::size_t k = 0; k < levels.size(); ++k) {
        Mesh& level = levels[k];
        level.lods.clear();
        const std::string what = name + " level of detail " + std::to_string(k + 1);
        prepare_geometry(level, what, warnings);
        if (level.indices.empty()) {
            warnings.push_back(what + ": no triangle, left out");
            continue;
        }
        append_level(mesh, level);
    }
    return finish_prepared(std::move(mesh), std::move(warnings));
}

// Per item: its object frame and baked mesh, and the pairs computed for it, kept across frames.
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

constexpr std::size_t kNoVectors = SIZE_MAX;  // a span's first vector when it has none

struct FramePreparer::State {
    std::unordered_map<std::uint64_t, ItemState> items;
    std::vector<PreparedItem> out;
    // Flat storage behind every item's spans: no allocation per item per frame.
    std::vector<std::uint32_t> light_pool;
    std::vector<const PairVectors*> vector_pool;
    std::vector<std::array<std::size_t, 3>> spans;  // per item: first light, count, first vector
    std::uint64_t frame = 0;
    std::uint64_t next_version = 1;
    std::uint64_t prepared_version = 0;  // FrameDesc::version of the last frame prepared
    std::vector<PlannedItem> last_plan;

    void gather_lights(const FrameDesc& f, const DrawItem& item);
    // One item: its frame, shape and pairs; its spans' storage already in place.
    void prepare_item(const FrameDesc& f, std::size_t i, const PlannedItem& plan,
                      glm::dvec3 eye_world, PrepStats& stats);
    bool can_update(const FrameDesc& f, std::span<const PlannedItem> plan) const;
    void update_shape(ItemState& st, const PreparedMesh& pm, PreparedItem& out);
    void update_pairs(const FrameDesc& f, ItemState& st, const PreparedMesh& pm,
                      const ItemNeeds& need, std::size_t first_light, std::size_t count,
                      std::size_t first_vector, const PreparedItem& out, glm::dvec3 eye_world,
                      PrepStats& stats);
    void link_spans();
    void forget(int keep_frames);
};

FramePreparer::FramePreparer() : state_(std::make_unique<State>()) {}
FramePreparer::~FramePreparer() = default;
FramePreparer::FramePreparer(FramePreparer&&) noexcept = default;
FramePreparer& FramePreparer::operator=(FramePreparer&&) noexcept = default;

void FramePreparer::State::gather_lights(const FrameDesc& f, const DrawItem& item) {
    if (item.all_lights) {
        for (std::uint32_t j = 0; j < f.lights.size(); ++j) {
            light_pool.push_back(j);
        }
        return;
    }
    for (std::uint32_t j : item.lights) {
        if (j < f.lights.size()) {
            light_pool.push_back(j);
        }
    }
}

// The baked mesh follows the world matrix's stretch; a uniform frame draws the shared mesh.
void FramePreparer::State::update_shape(ItemState& st, const PreparedMesh& pm, PreparedItem& out) {
    double stretch_change = 0.0;
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
            stretch_change =
                std::max(stretch_change, std::abs(st.stretch[a][b] - out.frame.stretch[a][b]));
        }
    }
    if (st.mesh_id != pm.id || st.uniform != out.frame.uniform || stretch_change > 1e-9) {
        st.mesh_id = pm.id;
        st.uniform = out.frame.uniform;
        st.stretch = out.frame.stretch;
        st.baked = out.frame.uniform ? Mesh{} : bake_stretch(pm.mesh, out.frame.stretch);
        st.streams = out.frame.uniform ? LightingStreams{} : make_lighting_streams(st.baked);
        st.streams_version = next_version++;
    }
    out.mesh = out.frame.uniform ? &pm.mesh : &st.baked;
    out.mesh_id = pm.id;
    // Baked keys have the top bit set: never a PreparedMesh id.
    out.mesh_key = out.frame.uniform ? pm.id : (std::uint64_t(1) << 63) | st.streams_version;
    if (out.frame.uniform) {
        out.model = st.world;
    } else {
        out.model = glm::dmat4(out.frame.rotation * out.frame.scale);
        out.model[3] = glm::dvec4(out.frame.translation, 1.0);
    }
}

// Each (item, light) pair: kept when nothing it depends on moved, recomputed otherwise.
void FramePreparer::State::update_pairs(const FrameDesc& f, ItemState& st, const PreparedMesh& pm,
                                        const ItemNeeds& need, std::size_t first_light,
                                        std::size_t count, std::size_t first_vector,
                                        const PreparedItem& out, glm::dvec3 eye_world,
                                        PrepStats& stats) {
    const LightingStreams& streams = out.frame.uniform ? pm.streams : st.streams;
    const glm::dvec3 eye = world_point_to_baked(out.frame, eye_world);
    for (std::size_t k = 0; k < count; ++k) {
        const std::uint32_t j = light_pool[first_light + k];
        const LightDesc& l = f.lights[j];
        PairVectors& p = st.pairs[l.id != 0 ? l.id : j + 1];
        p.last_frame = frame;
        vector_pool[first_vector + k] = &p;
        const glm::dvec3 lb = l.kind == LightKind::Point
                                  ? world_point_to_baked(out.frame, l.position)
                                  : world_direction_to_baked(out.frame, l.direction);
        if (p.streams_version == st.streams_version && !p.l.empty() && p.light == lb &&
            (!need.half_vectors || (p.has_h && p.eye == eye))) {
            ++stats.pairs_reused;
            continue;
        }
        p.l.resize(3 * streams.count);
        if (need.half_vectors) {
            p.h.resize(3 * streams.count);
        }
        LightVectorRequest req;
        req.kind = l.kind;
        req.light = glm::vec3(lb);
        req.eye = glm::vec3(eye);
        req.want_half = need.half_vectors;
        compute_light_vectors(streams, req, pm.referenced, p.l.data(),
                              need.half_vectors ? p.h.data() : nullptr);
        p.has_h = need.half_vectors;
        p.version = next_version++;
        p.light = lb;
        p.eye = eye;
        p.streams_version = st.streams_version;
        ++stats.pairs_recomputed;
        for (const VertexRange& r : pm.referenced) {
            stats.vertices_updated += r.end - r.begin;
            stats.half_vectors_updated += need.half_vectors ? r.end - r.begin : 0;
        }
    }
}

void FramePreparer::State::link_spans() {
    for (std::size_t i = 0; i < out.size(); ++i) {
        const auto [first, count, first_vector] = spans[i];
        out[i].lights = std::span<const std::uint32_t>(light_pool.data() + first, count);
        const std::size_t nvec = out[i].draw && first_vector < vector_pool.size()
                                     ? std::min(count, vector_pool.size() - first_vector)
                                     : 0;
        out[i].vectors =
            std::span<const PairVectors* const>(vector_pool.data() + first_vector, nvec);
    }
}

void FramePreparer::State::forget(int keep_frames) {
    for (auto it = items.begin(); it != items.end();) {
        ItemState& st = it->second;
        if (frame - st.last_frame > std::uint64_t(keep_frames)) {
            it = items.erase(it);
            continue;
        }
        for (auto p = st.pairs.begin(); p != st.pairs.end();) {
            p = frame - p->second.last_frame > std::uint64_t(keep_frames) ? st.pairs.erase(p)
                                                                          : std::next(p);
        }
        ++it;
    }
}

void FramePreparer::State::prepare_item(const FrameDesc& f, std::size_t i, const PlannedItem& plan,
                                        glm::dvec3 eye_world, PrepStats& stats) {
    const DrawItem& item = f.items[i];
    PreparedItem& o = out[i];
    ItemState& st = items[item.id != 0 ? item.id : (std::uint64_t(1) << 63) | i];
    st.last_frame = frame;
    // The polar decomposition is the costly part of a static item: redo it only on change.
    if (!st.has_frame || st.world != item.world) {
        st.frame = decompose_world(item.world);
        st.world = item.world;
        st.has_frame = true;
    }
    o.frame = st.frame;
    o.draw = !o.frame.singular;  // zero volume: nothing to light or see
    if (!o.draw) {
        return;
    }
    const auto [first_light, count, first_vector] = spans[i];
    update_shape(st, *plan.mesh, o);
    if (plan.needs.light_vectors) {  // perpixel and gouraud need nothing per vertex
        update_pairs(f, st, *plan.mesh, plan.needs, first_light, count, first_vector, o, eye_world,
                     stats);
    }
}

// The frame is the last one but for some world matrices, and each changed item was drawn (an
// item that was singular has no spans to fill in place).
bool FramePreparer::State::can_update(const FrameDesc& f, std::span<const PlannedItem> plan) const {
    if (f.version == 0 || f.base_version != prepared_version || out.size() != f.items.size() ||
        !std::equal(plan.begin(), plan.end(), last_plan.begin(), last_plan.end())) {
        return false;
    }
    return std::all_of(f.changed_items.begin(), f.changed_items.end(), [&](std::uint32_t i) {
        return i < out.size() &&
               (out[i].draw || i >= plan.size() || !plan[i].mesh || !plan[i].needs.draw);
    });
}

const std::vector<PreparedItem>& FramePreparer::prepare(const FrameDesc& f,
                                                        std::span<const PlannedItem> plan,
                                                        PrepStats& stats) {
    State& s = *state_;
    const glm::dvec3 eye_world = glm::dvec3(glm::inverse(f.camera.view)[3]);
    if (s.can_update(f, plan)) {
        // Only the moved items; the others keep their output, pairs and age (the frame counter
        // does not advance, so nothing unchanged is forgotten for standing still).
        const std::size_t before = stats.pairs_recomputed;
        for (const std::uint32_t i : f.changed_items) {
            if (s.out[i].draw) {
                s.prepare_item(f, i, plan[i], eye_world, stats);
            }
        }
        stats.pairs_reused += s.vector_pool.size() - (stats.pairs_recomputed - before);
        s.prepared_version = f.version;  // the pools did not move: the spans stand
        return s.out;
    }
    ++s.frame;
    s.out.assign(f.items.size(), PreparedItem{});
    s.light_pool.clear();
    s.vector_pool.clear();
    s.spans.assign(f.items.size(), {0, 0, 0});
    for (std::size_t i = 0; i < f.items.size() && i < plan.size(); ++i) {
        if (!plan[i].mesh || !plan[i].needs.draw) {
            continue;
        }
        const std::size_t first_light = s.light_pool.size();
        s.gather_lights(f, f.items[i]);
        const std::size_t count = s.light_pool.size() - first_light;
        const bool vectors = plan[i].needs.light_vectors;
        const std::size_t first_vector = vectors ? s.vector_pool.size() : kNoVectors;
        if (vectors) {
            s.vector_pool.resize(first_vector + count);
        }
        s.spans[i] = {first_light, count, first_vector};
        s.prepare_item(f, i, plan[i], eye_world, stats);
        if (!s.out[i].draw) {  // singular: nothing of it is drawn
            s.light_pool.resize(first_light);
            s.vector_pool.resize(vectors ? first_vector : s.vector_pool.size());
            s.spans[i] = {first_light, 0, kNoVectors};
        }
    }
    s.link_spans();
    s.forget(keep_frames);
    s.prepared_version = f.version;
    s.last_plan.assign(plan.begin(), plan.end());
    return s.out;
}

void FramePreparer::clear() {
    state_->items.clear();
    state_->out.clear();
}

void FramePreparer::forget_mesh(std::uint64_t mesh_id) {
    std::erase_if(state_->items, [&](const auto& kv) { return kv.second.mesh_id == mesh_id; });
}

std::size_t FramePreparer::cached_pairs() const {
    std::size_t n = 0;
    for (const auto& [id, st] : state_->items) {
        n += st.pairs.size();
    }
    return n;
}

Viewport screen_rect(const Aabb& bounds, const glm::dmat4& world, const CameraDesc& camera,
                     const Viewport& viewport) {
    if (!bounds.valid) {
        return viewport;
    }
    const glm::dmat4 mvp = camera.projection * camera.view * world;
    glm::dvec2 lo(std::numeric_limits<double>::infinity());
    glm::dvec2 hi(-std::numeric_limits<double>::infinity());
    for (int c = 0; c < 8; ++c) {
        const glm::dvec3 p((c & 1) ? bounds.max.x : bounds.min.x,
                           (c & 2) ? bounds.max.y : bounds.min.y,
                           (c & 4) ? bounds.max.z : bounds.min.z);
        const glm::dvec4 clip = mvp * glm::dvec4(p, 1.0);
        // Behind or at the eye plane the projection folds over: anything may be covered.
        if (!(clip.w > 1e-9) || !std::isfinite(clip.x) || !std::isfinite(clip.y)) {
            return viewport;
        }
        const glm::dvec2 ndc = glm::dvec2(clip) / clip.w;
        lo = glm::min(lo, ndc);
        hi = glm::max(hi, ndc);
    }
    auto to_px = [](double ndc, int origin, int size) { return origin + (ndc + 1.0) * 0.5 * size; };
    const double x0 =
        std::max(double(viewport.x), std::floor(to_px(lo.x, viewport.x, viewport.width)) - 1.0);
    const double y0 =
        std::max(double(viewport.y), std::floor(to_px(lo.y, viewport.y, viewport.height)) - 1.0);
    const double x1 = std::min(double(viewport.x + viewport.width),
                               std::ceil(to_px(hi.x, viewport.x, viewport.width)) + 1.0);
    const double y1 = std::min(double(viewport.y + viewport.height),
                               std::ceil(to_px(hi.y, viewport.y, viewport.height)) + 1.0);
    if (!(x1 > x0) || !(y1 > y0)) {
        return Viewport{viewport.x, viewport.y, 0, 0};
    }
    return Viewport{int(x0), int(y0), int(x1 - x0), int(y1 - y0)};
}

Viewport rect_union(const Viewport& a, const Viewport& b) {
    if (a.width <= 0 || a.height <= 0) {
        return b;
    }
    if (b.width <= 0 || b.height <= 0) {
        return a;
    }
    const int x0 = std::min(a.x, b.x), y0 = std::min(a.y, b.y);
    const int x1 = std::max(a.x + a.width, b.x + b.width);
    const int y1 = std::max(a.y + a.height, b.y + b.height);
    return Viewport{x0, y0, x1 - x0, y1 - y0};
}

}  // namespace tangent
