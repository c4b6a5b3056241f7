// Renderer management: meshes, materials, tier choice, the capability mask, resources, the frame.
#include "renderer_impl.hpp"

#include <tangent/texture_math.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace tangent {

Dot3Exponent dot3_exponent(double shininess, int texture_units, int max_passes) {
    Dot3Exponent e;
    const double m = std::max(1.0, std::min(shininess, 1e6));
    const int max_squarings = std::max(0, texture_units - 2);
    e.squarings = std::clamp(int(std::lround(std::log2(m))), 0, max_squarings);
    e.passes =
        std::clamp(int(std::lround(m / double(1 << e.squarings))), 1, std::max(1, max_passes));
    return e;
}

void Renderer::Impl::note(const std::string& line) {
    if (logged.size() >= kMaxLogged) {
        logged.clear();
    }
    if (logged.insert(line).second) {
        log.push_back(line);
    }
}

void Renderer::Impl::choose(MaterialEntry& m, std::string_view name) {
    std::optional<Tier> cap = m.forced ? m.forced : mask.technique;
    if (m.perpixel_failed && (!cap || *cap > Tier::Dot3)) {
        cap = Tier::Dot3;
    }
    m.choice = choose_tier(active, cap, material_needs(m.desc));
    if (m.perpixel_failed) {
        m.choice.reason = "perpixel shader failed to build; " + m.choice.reason;
    }
    note(describe_choice(name, m.choice));
}

void Renderer::Impl::release_unused() {
    bool any_dot3 = false, any_perpixel = false;
    for (MaterialEntry& m : materials) {
        if (!m.alive) {
            continue;
        }
        any_dot3 |= m.choice.tier == Tier::Dot3;
        any_perpixel |= m.choice.tier == Tier::PerPixel;
        if (m.choice.tier == Tier::Gouraud && m.normal_tex) {
            glDeleteTextures(1, &m.normal_tex);
            m.normal_tex = 0;
        }
    }
    if (!any_dot3) {
        for (GLuint* t : {&cube_map, &white_tex, &flat_normal}) {
            if (*t) {
                glDeleteTextures(1, t);
                *t = 0;
            }
        }
    }
    if (!any_perpixel && !programs.empty()) {
        for (auto& [key, prog] : programs) {
            glsl_delete(prog, true);
        }
        programs.clear();
    }
}

void Renderer::Impl::active_texture(int unit) {
    count(Feature::Multitexture);
    glActiveTexture(GLenum(GL_TEXTURE0 + unit));
}

void Renderer::Impl::client_active_texture(int unit) {
    count(Feature::Multitexture);
    glClientActiveTexture(GLenum(GL_TEXTURE0 + unit));
}

namespace {

void upload_levels(const std::vector<Image8>& levels) {
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (std::size_t i = 0; i < levels.size(); ++i) {
        const Image8& l = levels[i];
        const GLenum fmt = l.channels == 4 ? GL_RGBA : GL_RGB;
        glTexImage2D(GL_TEXTURE_2D, GLint(i), l.channels == 4 ? GL_RGBA8 : GL_RGB8, l.width,
                     l.height, 0, fmt, GL_UNSIGNED_BYTE, l.pixels.data());
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                    levels.size() > 1 ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
}

Image8 rgb_only(const Image8& img) {
    if (img.channels == 3) {
        return img;
    }
    Image8 out;
    out.width = img.width;
    out.height = img.height;
    out.channels = 3;
    out.pixels.resize(std::size_t(img.width) * img.height * 3);
    for (std::size_t i = 0; i < std::size_t(img.width) * img.height; ++i) {
        for (int c = 0; c < 3; ++c) {
            out.pixels[3 * i + c] = img.pixels[i * img.channels + std::min(c, img.channels - 1)];
        }
    }
    return out;
}

}  // namespace

GLuint Renderer::Impl::upload_color_texture(const Image8& img) {
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    upload_levels(color_mip_chain(img));
    return t;
}

GLuint Renderer::Impl::upload_normal_map(const Image8& img) {
    // Mips of a normal map are renormalized averages, not averaged texels (texture_math.hpp).
    const auto chain = normal_mip_chain(decode_normal_map(rgb_only(img), 1.0f));
    std::vector<Image8> levels;
    for (const NormalField& f : chain) {
        levels.push_back(encode_normal_map(f));
    }
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    upload_levels(levels);
    return t;
}

GLuint Renderer::Impl::ensure_cube_map() {
    if (cube_map) {
        return cube_map;
    }
    const CubeMap cube = make_normalization_cubemap(desc.cube_map_size, SnormCentre::Centre127_5);
    glGenTextures(1, &cube_map);
    count(Feature::TextureCubeMap);
    glBindTexture(GL_TEXTURE_CUBE_MAP, cube_map);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (int f = 0; f < 6; ++f) {
        count(Feature::TextureCubeMap);
        glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), 0, GL_RGB8, cube.size, cube.size,
                     0, GL_RGB, GL_UNSIGNED_BYTE, cube.faces[f].pixels.data());
    }
    // CLAMP_TO_EDGE is core in 1.2; before it, GL_CLAMP with linear filtering would blend in the
    // border colour at face edges.
    const bool edge_clamp = active.gl_version >= GlVersion{1, 2} ||
                            active.extensions.has("GL_EXT_texture_edge_clamp") ||
                            active.extensions.has("GL_SGIS_texture_edge_clamp");
    const GLint wrap = edge_clamp ? GL_CLAMP_TO_EDGE : GL_CLAMP;
    count(Feature::TextureCubeMap);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_S, wrap);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_T, wrap);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_R, wrap);
    glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
    return cube_map;
}

GLuint Renderer::Impl::ensure_white() {
    if (!white_tex) {
        Image8 w;
        w.width = w.height = 1;
        w.channels = 3;
        w.pixels = {255, 255, 255};
        white_tex = upload_color_texture(w);
    }
    return white_tex;
}

GLuint Renderer::Impl::ensure_flat_normal() {
    if (!flat_normal) {
        flat_normal = upload_normal_map(*flat_normal_map());
    }
    return flat_normal;
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Renderer::~Renderer() {
    for (MaterialEntry& m : impl_->materials) {
        impl_->release_textures(m);
    }
    for (GLuint* t : {&impl_->cube_map, &impl_->white_tex, &impl_->flat_normal}) {
        if (*t) {
            glDeleteTextures(1, t);
        }
    }
    for (auto& [key, prog] : impl_->programs) {
        impl_->glsl_delete(prog, true);
    }
    if (impl_->gpu_timing) {
        glDeleteQueries(GLsizei(impl_->timer_queries.size()), impl_->timer_queries.data());
    }
}

void Renderer::Impl::begin_gpu_timer() {
    if (!gpu_timing) {
        return;
    }
    // Collect whatever finished (oldest first); never wait for the GPU.
    for (std::size_t k = 1; k <= timer_queries.size(); ++k) {
        const std::size_t q = (timer_next + k) % timer_queries.size();
        if (!timer_pending[q]) {
            continue;
        }
        GLint available = 0;
        glGetQueryObjectiv(timer_queries[q], GL_QUERY_RESULT_AVAILABLE, &available);
        if (!available) {
            break;
        }
        GLuint64 ns = 0;
        glGetQueryObjectui64v(timer_queries[q], GL_QUERY_RESULT, &ns);
        last_gpu_ms = double(ns) * 1e-6;
        timer_pending[q] = false;
    }
    if (timer_pending[timer_next]) {
        // The ring is full of unfinished queries: skip timing this frame rather than stall.
        return;
    }
    glBeginQuery(GL_TIME_ELAPSED, timer_queries[timer_next]);
    timer_pending[timer_next] = true;
}

void Renderer::Impl::end_gpu_timer() {
    if (!gpu_timing || !timer_pending[timer_next]) {
        return;
    }
    GLint current = 0;
    glGetQueryiv(GL_TIME_ELAPSED, GL_CURRENT_QUERY, &current);
    if (GLuint(current) != timer_queries[timer_next]) {
        return;  // this frame was skipped
    }
    glEndQuery(GL_TIME_ELAPSED);
    timer_next = (timer_next + 1) % timer_queries.size();
}

Result<std::unique_ptr<Renderer>> Renderer::create(const Capabilities& supported,
                                                   const RendererDesc& desc) {
    if (desc.cube_map_size < 1 || desc.cube_map_size > 4096) {
        return Error{"renderer: cube_map_size " + std::to_string(desc.cube_map_size) +
                     " out of range 1..4096"};
    }
    auto impl = std::make_unique<Impl>();
    impl->supported = supported;
    impl->desc = desc;
    impl->mask = desc.mask;
    impl->active = apply_mask(supported, desc.mask);
    // Timer queries are the host's measuring tool, not a rendering feature: they follow what the
    // driver supports, whatever the mask.
    impl->gpu_timing = desc.gpu_timing && (supported.gl_version >= GlVersion{3, 3} ||
                                           (supported.gl_version >= GlVersion{1, 5} &&
                                            supported.extensions.has("GL_ARB_timer_query")));
    if (impl->gpu_timing) {
        glGenQueries(GLsizei(impl->timer_queries.size()), impl->timer_queries.data());
    }
    return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

MeshHandle Renderer::add_mesh(Mesh mesh) {
    return add_mesh(prepare_mesh(std::move(mesh), "mesh " + std::to_string(impl_->meshes.size())));
}

namespace {

// Puts `entry` in a free slot (its generation already bumped by the removal) or a new one.
template <class Entry>
std::uint32_t place(std::vector<Entry>& table, std::vector<std::uint32_t>& free, Entry entry) {
    entry.alive = true;
    if (free.empty()) {
        table.push_back(std::move(entry));
        return std::uint32_t(table.size() - 1);
    }
    const std::uint32_t i = free.back();
    free.pop_back();
    entry.generation = table[i].generation;
    table[i] = std::move(entry);
    return i;
}

template <class Table, class Handle>
auto* lookup(Table& t, Handle h) {
    return h.index < t.size() && t[h.index].alive && t[h.index].generation == h.generation
               ? &t[h.index]
               : nullptr;
}

}  // namespace

MeshHandle Renderer::add_mesh(std::shared_ptr<const PreparedMesh> mesh) {
    if (!mesh) {
        return {};
    }
    for (const std::string& w : mesh->warnings) {
        impl_->note(w);
    }
    MeshEntry e;
    e.data = std::move(mesh);
    const std::uint32_t i = place(impl_->meshes, impl_->free_meshes, std::move(e));
    ++impl_->live_meshes;
    return {i, impl_->meshes[i].generation};
}

Status Renderer::remove_mesh(MeshHandle h) {
    MeshEntry* e = lookup(impl_->meshes, h);
    if (!e) {
        return Error{"remove_mesh: stale or invalid mesh handle " + std::to_string(h.index) +
                     " (generation " + std::to_string(h.generation) + ")"};
    }
    e->data.reset();
    e->alive = false;
    ++e->generation;
    impl_->free_meshes.push_back(h.index);
    --impl_->live_meshes;
    return Ok{};
}

MaterialHandle Renderer::add_material(MaterialDesc material) {
    for (const std::string& w : sanitize_material(material)) {
        impl_->note(w);
    }
    MaterialEntry e;
    e.desc = std::move(material);
    impl_->choose(e, e.desc.name);
    const std::uint32_t i = place(impl_->materials, impl_->free_materials, std::move(e));
    impl_->live_materials.push_back(i);
    return {i, impl_->materials[i].generation};
}

void Renderer::Impl::release_textures(MaterialEntry& m) {
    for (GLuint* t : {&m.diffuse_tex, &m.normal_tex}) {
        if (*t) {
            glDeleteTextures(1, t);
            *t = 0;
        }
    }
}

Status Renderer::remove_material(MaterialHandle h) {
    Impl& s = *impl_;
    MaterialEntry* e = lookup(s.materials, h);
    if (!e) {
        return Error{"remove_material: stale or invalid material handle " +
                     std::to_string(h.index) + " (generation " + std::to_string(h.generation) +
                     ")"};
    }
    for (std::size_t i = 0; i < s.last_items.size(); ++i) {
        const auto& [mesh, mat] = s.last_items[i];
        if (mat.index == h.index && mat.generation == h.generation && lookup(s.meshes, mesh)) {
            return Error{"remove_material: material '" + e->desc.name +
                         "' is still used by draw item " + std::to_string(i) +
                         " of the last frame (remove its mesh or stop drawing it first)"};
        }
    }
    s.release_textures(*e);
    const std::uint32_t generation = e->generation + 1;
    *e = MaterialEntry{};
    e->generation = generation;
    s.free_materials.push_back(h.index);
    s.live_materials.erase(std::find(s.live_materials.begin(), s.live_materials.end(), h.index));
    s.release_unused();
    return Ok{};
}

Status Renderer::update_material(MaterialHandle h, MaterialDesc material) {
    MaterialEntry* e = lookup(impl_->materials, h);
    if (!e) {
        return Error{"update_material: stale or invalid material handle " +
                     std::to_string(h.index)};
    }
    for (const std::string& w : sanitize_material(material)) {
        impl_->note(w);
    }
    if (material.diffuse_texture != e->desc.diffuse_texture && e->diffuse_tex) {
        glDeleteTextures(1, &e->diffuse_tex);
        e->diffuse_tex = 0;
    }
    if (material.normal_map != e->desc.normal_map && e->normal_tex) {
        glDeleteTextures(1, &e->normal_tex);
        e->normal_tex = 0;
    }
    e->desc = std::move(material);
    impl_->choose(*e, e->desc.name);
    impl_->release_unused();
    return Ok{};
}

const MaterialDesc* Renderer::material(MaterialHandle h) const {
    const MaterialEntry* e = lookup(impl_->materials, h);
    return e ? &e->desc : nullptr;
}

Status Renderer::force_material_tier(MaterialHandle h, std::optional<Tier> tier) {
    MaterialEntry* e = lookup(impl_->materials, h);
    if (!e) {
        return Error{"force_material_tier: stale or invalid material handle " +
                     std::to_string(h.index)};
    }
    e->forced = tier;
    impl_->choose(*e, e->desc.name);
    impl_->release_unused();
    return Ok{};
}

std::optional<Tier> Renderer::material_forced_tier(MaterialHandle h) const {
    const MaterialEntry* e = lookup(impl_->materials, h);
    return e ? e->forced : std::nullopt;
}

const PreparedMesh* Renderer::mesh(MeshHandle h) const {
    const MeshEntry* e = lookup(impl_->meshes, h);
    return e ? e->data.get() : nullptr;
}

const TierChoice* Renderer::material_tier(MaterialHandle h) const {
    const MaterialEntry* e = lookup(impl_->materials, h);
    return e ? &e->choice : nullptr;
}

std::size_t Renderer::material_count() const {
    return impl_->live_materials.size();
}

MaterialHandle Renderer::material_at(std::size_t i) const {
    if (i >= impl_->live_materials.size()) {
        return {};
    }
    const std::uint32_t slot = impl_->live_materials[i];
    return {slot, impl_->materials[slot].generation};
}

std::size_t Renderer::mesh_count() const {
    return impl_->live_meshes;
}

void Renderer::set_mask(const CapabilityMask& mask) {
    impl_->mask = mask;
    impl_->active = apply_mask(impl_->supported, mask);
    for (MaterialEntry& m : impl_->materials) {
        if (m.alive) {
            impl_->choose(m, m.desc.name);
        }
    }
    impl_->release_unused();
    impl_->preparer.clear();  // vectors of tiers that may no longer run
}

Renderer::GlObjects Renderer::live_gl_objects() const {
    GlObjects o;
    for (const MaterialEntry& m : impl_->materials) {
        o.textures += (m.diffuse_tex ? 1 : 0) + (m.normal_tex ? 1 : 0);
    }
    o.textures +=
        (impl_->cube_map ? 1 : 0) + (impl_->white_tex ? 1 : 0) + (impl_->flat_normal ? 1 : 0);
    o.programs = int(impl_->programs.size());
    return o;
}

const CapabilityMask& Renderer::mask() const {
    return impl_->mask;
}
const Capabilities& Renderer::supported() const {
    return impl_->supported;
}
const Capabilities& Renderer::active() const {
    return impl_->active;
}
const FrameStats& Renderer::last_stats() const {
    return impl_->stats;
}

std::vector<std::string> Renderer::take_log() {
    std::vector<std::string> out;
    out.swap(impl_->log);
    return out;
}

const FrameStats& Renderer::render(const FrameDesc& f) {
    Impl& s = *impl_;
    const auto t0 = std::chrono::steady_clock::now();
    const FeatureCalls calls = s.stats.feature_calls;
    s.stats = FrameStats{};
    s.stats.feature_calls = calls;
    ++s.frame;
    s.stats.item_passes.assign(f.items.size(), 0);
    s.last_items.clear();
    for (const DrawItem& item : f.items) {
        s.last_items.emplace_back(item.mesh, item.material);
    }

    s.begin_gpu_timer();
    glViewport(0, 0, f.width, f.height);
    glClearColor(f.clear_color.x, f.clear_color.y, f.clear_color.z, 1.0f);
    glDepthMask(GL_TRUE);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(glm::value_ptr(glm::mat4(f.camera.projection)));
    glMatrixMode(GL_MODELVIEW);
    const glm::dvec3 eye_world = glm::dvec3(glm::inverse(f.camera.view)[3]);

    // CPU half: object frames, baked meshes, light vectors where the tier needs them.
    auto mesh_of = [&](MeshHandle h) -> const PreparedMesh* {
        const MeshEntry* me = lookup(s.meshes, h);
        return me ? me->data.get() : nullptr;
    };
    auto needs_of = [&](const DrawItem& item) {
        ItemNeeds n;
        const MaterialEntry* mat = lookup(s.materials, item.material);
        if (!mat) {
            n.draw = false;
            return n;
        }
        const bool diffuse = f.diffuse && mat->desc.diffuse_enabled;
        const bool specular = f.specular && material_needs(mat->desc).specular;
        n.draw = diffuse || specular;  // both passes off: nothing drawn, nothing computed
        n.light_vectors = n.draw && mat->choice.tier == Tier::Dot3;
        n.half_vectors = n.light_vectors && specular;
        return n;
    };
    PrepStats prep;
    const auto prep_start = std::chrono::steady_clock::now();
    const std::vector<PreparedItem>& prepared = s.preparer.prepare(f, mesh_of, needs_of, prep);
    s.stats.cpu_update_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - prep_start)
            .count();
    s.stats.pairs_recomputed = prep.pairs_recomputed;
    s.stats.pairs_reused = prep.pairs_reused;
    s.stats.vertices_updated = prep.vertices_updated;
    s.stats.half_vectors_updated = prep.half_vectors_updated;

    for (std::size_t i = 0; i < f.items.size(); ++i) {
        const DrawItem& item = f.items[i];
        MaterialEntry* mat = lookup(s.materials, item.material);
        if (!mesh_of(item.mesh) || !mat) {
            s.note("draw item " + std::to_string(i) +
                   ": stale or invalid mesh/material handle, skipped");
            continue;
        }
        const PreparedItem& it = prepared[i];
        if (!it.draw) {
            continue;
        }
        const bool diffuse = f.diffuse && mat->desc.diffuse_enabled;
        const bool specular = f.specular && material_needs(mat->desc).specular;
        glLoadMatrixf(glm::value_ptr(glm::mat4(f.camera.view * it.model)));
        glFrontFace(it.frame.mirrored ? GL_CW : GL_CCW);
        if (mat->desc.double_sided) {
            glDisable(GL_CULL_FACE);
        } else {
            glEnable(GL_CULL_FACE);
            glCullFace(GL_BACK);
        }
        glEnableClientState(GL_VERTEX_ARRAY);
        glVertexPointer(3, GL_FLOAT, 0, it.mesh->positions.data());
        int passes = 0;
        if (mat->choice.tier == Tier::PerPixel) {
            passes = s.draw_perpixel(it, *mat, f, eye_world, diffuse, specular);
            if (mat->perpixel_failed) {
                // Its shader did not build: from the next frame on it is prepared for dot3 or
                // lower.
                s.choose(*mat, mat->desc.name);
            }
        } else if (mat->choice.tier == Tier::Dot3) {
            passes = s.draw_dot3(it, *mat, f, diffuse, specular);
        } else {
            passes = s.draw_gouraud(it, *mat, f, diffuse, specular);
        }
        glDisableClientState(GL_VERTEX_ARRAY);
        s.stats.passes += passes;
        s.stats.item_passes[i] = passes;
        s.stats.passes_per_tier[static_cast<std::size_t>(mat->choice.tier)] += passes;
    }
    glFrontFace(GL_CCW);
    s.end_gpu_timer();
    s.stats.gpu_ms = s.last_gpu_ms;
    s.stats.cpu_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return s.stats;
}

}  // namespace tangent
