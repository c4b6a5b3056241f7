// Renderer management: meshes, materials, tier choice, the capability mask, resources, the frame.
// What each tier does lives in its own file (gouraud.cpp, dot3.cpp, perpixel.cpp) behind
// TierModule; nothing here branches on a tier.
#include "renderer_impl.hpp"

#include "core/subdivide.hpp"

#include <tangent/mesh_lod.hpp>
#include <tangent/pbr.hpp>
#include <tangent/scene.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tuple>

namespace tangent {

void Renderer::Impl::choose(MaterialEntry& m) {
    std::optional<Tier> cap = m.forced ? m.forced : mask.technique;
    if (m.failed_tier && *m.failed_tier > Tier::Gouraud) {
        const Tier below = Tier(int(*m.failed_tier) - 1);
        cap = cap ? std::min(*cap, below) : below;
    }
    m.choice = choose_tier(active, cap, material_needs(m.desc));
    if (m.failed_tier) {
        m.choice.reason = m.failure + "; " + m.choice.reason;
    }
    ctx.note(describe_choice(m.desc.name, m.choice));
}

void Renderer::Impl::release_unused() {
    std::array<bool, 3> used{};
    for (MaterialEntry& m : materials) {
        if (!m.alive) {
            continue;
        }
        used[static_cast<std::size_t>(m.choice.tier)] = true;
        if (!tier(m.choice.tier).uses_normal_map()) {
            ctx.delete_texture(m.gl.normal_tex);
        }
    }
    for (std::size_t t = 0; t < tiers.size(); ++t) {
        if (!used[t]) {
            tiers[t]->release(ctx);
        }
    }
}

void GpuTimer::create() {
    enabled_ = true;
    glGenQueries(GLsizei(queries_.size()), queries_.data());
}

void GpuTimer::destroy() {
    if (enabled_) {
        glDeleteQueries(GLsizei(queries_.size()), queries_.data());
        enabled_ = false;
    }
}

void GpuTimer::begin() {
    if (!enabled_) {
        return;
    }
    // Collect whatever finished (oldest first); never wait for the GPU.
    for (std::size_t k = 1; k <= queries_.size(); ++k) {
        const std::size_t q = (next_ + k) % queries_.size();
        if (!pending_[q]) {
            continue;
        }
        GLint available = 0;
        glGetQueryObjectiv(queries_[q], GL_QUERY_RESULT_AVAILABLE, &available);
        if (!available) {
            break;
        }
        GLuint64 ns = 0;
        glGetQueryObjectui64v(queries_[q], GL_QUERY_RESULT, &ns);
        last_ms_ = double(ns) * 1e-6;
        pending_[q] = false;
    }
    if (pending_[next_]) {
        // The ring is full of unfinished queries: skip timing this frame rather than stall.
        return;
    }
    glBeginQuery(GL_TIME_ELAPSED, queries_[next_]);
    pending_[next_] = true;
}

void GpuTimer::end() {
    if (!enabled_ || !pending_[next_]) {
        return;
    }
    GLint current = 0;
    glGetQueryiv(GL_TIME_ELAPSED, GL_CURRENT_QUERY, &current);
    if (GLuint(current) != queries_[next_]) {
        return;  // this frame was skipped
    }
    glEndQuery(GL_TIME_ELAPSED);
    next_ = (next_ + 1) % queries_.size();
}

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Renderer::~Renderer() {
    impl_->release_environments();
    for (MaterialEntry& m : impl_->materials) {
        impl_->release_textures(m);
    }
    for (const auto& t : impl_->tiers) {
        t->release(impl_->ctx);
    }
    impl_->mesh_buffers.release(impl_->ctx);
    impl_->timer.destroy();
}

namespace {

Status check_lod_pixels(double pixels) {
    if (!std::isfinite(pixels) || pixels < 0.0) {
        return Error{"renderer: lod_pixels " + std::to_string(pixels) +
                     " must be a finite number >= 0 (0: no levels of detail)"};
    }
    return Ok{};
}

// A mesh's levels, built the first time lod_pixels > 0 meets it (add_mesh, set_lod_pixels).
void ensure_lods(MeshEntry& e) {
    if (!e.lods_built) {
        e.lods = build_lods(e.data->mesh);
        e.lods_built = true;
    }
}

}  // namespace

Result<std::unique_ptr<Renderer>> Renderer::create(const Capabilities& supported,
                                                   const RendererDesc& desc) {
    if (desc.cube_map_size < 1 || desc.cube_map_size > 4096) {
        return Error{"renderer: cube_map_size " + std::to_string(desc.cube_map_size) +
                     " out of range 1..4096"};
    }
    if (Status st = check_lod_pixels(desc.lod_pixels); !st) {
        return Error{st.error()};
    }
    auto impl = std::make_unique<Impl>();
    impl->supported = supported;
    impl->desc = desc;
    impl->mask = desc.mask;
    impl->active = apply_mask(supported, desc.mask);
    impl->ctx.active = &impl->active;
    impl->ctx.desc = &impl->desc;
    impl->ctx.stats = &impl->stats;
    impl->ctx.sink = desc.log;
    impl->tiers[static_cast<std::size_t>(Tier::Gouraud)] = make_gouraud_tier();
    impl->tiers[static_cast<std::size_t>(Tier::Dot3)] = make_dot3_tier();
    impl->tiers[static_cast<std::size_t>(Tier::PerPixel)] = make_perpixel_tier(impl->active);
    // Timer queries are the host's measuring tool, not a rendering feature: they follow what the
    // driver supports, whatever the mask (query objects themselves are GL 1.5).
    if (desc.gpu_timing && supported.has(Feature::TimerQuery) &&
        supported.gl_version >= GlVersion{1, 5}) {
        impl->timer.create();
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
        impl_->ctx.note(w);
    }
    MeshEntry e;
    e.data = std::move(mesh);
    if (impl_->desc.lod_pixels > 0.0) {
        ensure_lods(e);
    }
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
    std::vector<std::uint64_t> ids = {e->data->id};
    for (const auto& copy : e->subdivided) {
        if (copy) {
            ids.push_back(copy->id);
        }
    }
    for (const std::uint64_t id : ids) {
        impl_->preparer.forget_mesh(id);
        impl_->mesh_buffers.forget(impl_->ctx, id);
        for (const auto& t : impl_->tiers) {
            t->forget_mesh(impl_->ctx, id);
        }
    }
    e->data.reset();
    e->subdivided = {};
    e->longest_edge = -1.0;
    e->alive = false;
    ++e->generation;
    impl_->free_meshes.push_back(h.index);
    --impl_->live_meshes;
    return Ok{};
}

MaterialHandle Renderer::add_material(MaterialDesc material) {
    for (const std::string& w : sanitize_material(material)) {
        impl_->ctx.note(w);
    }
    MaterialEntry e;
    e.desc = std::move(material);
    impl_->choose(e);
    const std::uint32_t i = place(impl_->materials, impl_->free_materials, std::move(e));
    impl_->live_materials.push_back(i);
    return {i, impl_->materials[i].generation};
}

void Renderer::Impl::release_textures(MaterialEntry& m) {
    for (GLuint* t :
         {&m.gl.diffuse_tex, &m.gl.normal_tex, &m.gl.specular_tex, &m.gl.occlusion_tex,
          &m.gl.emissive_tex, &m.gl.ambient_tex, &m.gl.environment_tex, &m.gl.ao_factor_tex}) {
        ctx.delete_texture(*t);
    }
}

// An edit keeps the uploads of what it did not change; the bakes go when anything they read did.
void Renderer::Impl::drop_changed_textures(MaterialEntry& e, const MaterialDesc& next) {
    const MaterialDesc& was = e.desc;
    // A texture goes with its image or its mapping (the sampler is the texture object's state); a
    // colour map with its encoding too (the texture's format).
    const bool encoding = next.color_encoding != was.color_encoding;
    const std::pair<bool, GLuint*> uploads[] = {
        {encoding || next.diffuse_texture != was.diffuse_texture ||
             next.diffuse_uv != was.diffuse_uv,
         &e.gl.diffuse_tex},
        {next.normal_map != was.normal_map || next.normal_uv != was.normal_uv, &e.gl.normal_tex},
        {encoding || next.specular_texture != was.specular_texture ||
             next.specular_uv != was.specular_uv,
         &e.gl.specular_tex},
        {next.occlusion_texture != was.occlusion_texture || next.occlusion_uv != was.occlusion_uv,
         &e.gl.occlusion_tex},
        {encoding || next.emissive_texture != was.emissive_texture ||
             next.emissive_uv != was.emissive_uv,
         &e.gl.emissive_tex}};
    bool any = false;
    for (const auto& [changed, tex] : uploads) {
        if (changed) {
            ctx.delete_texture(*tex);
            any = true;
        }
    }
    e.maps_released = e.maps_released && !any;
    if (any || encoding || next.diffuse != was.diffuse || next.emissive != was.emissive ||
        next.occlusion_strength != was.occlusion_strength) {
        ctx.delete_texture(e.gl.ambient_tex);
        ctx.delete_texture(e.gl.environment_tex);
        ctx.delete_texture(e.gl.ao_factor_tex);
        e.gl.mean_specular.reset();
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
    // An edit of the glTF inputs, or of their encoding: kd and ks again, per texel.
    if (material.pbr && (material.pbr != material.resolved_from ||
                         material.color_encoding != e->desc.color_encoding)) {
        resolve_pbr(material);
    }
    for (const std::string& w : sanitize_material(material)) {
        impl_->ctx.note(w);
    }
    impl_->drop_changed_textures(*e, material);
    e->desc = std::move(material);
    impl_->choose(*e);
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
    impl_->choose(*e);
    impl_->release_unused();
    return Ok{};
}

std::string Renderer::material_note(MaterialHandle h) const {
    const MaterialEntry* e = lookup(impl_->materials, h);
    return e ? impl_->tiers[static_cast<std::size_t>(e->choice.tier)]->note(impl_->ctx, e->desc)
             : std::string();
}

std::optional<Tier> Renderer::material_forced_tier(MaterialHandle h) const {
    const MaterialEntry* e = lookup(impl_->materials, h);
    return e ? e->forced : std::nullopt;
}

std::span<const MeshLod> Renderer::mesh_lods(MeshHandle h) const {
    const MeshEntry* e = lookup(impl_->meshes, h);
    return e ? std::span<const MeshLod>(e->lods) : std::span<const MeshLod>{};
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
    Impl& s = *impl_;
    const bool glsl_core = s.active.gl_version >= GlVersion{2, 0};
    const bool srgb_textures = s.active.has(Feature::TextureSrgb);
    s.mask = mask;
    s.active = apply_mask(s.supported, mask);
    if (srgb_textures != s.active.has(Feature::TextureSrgb)) {
        for (MaterialEntry& m : s.materials) {  // colour maps go up again in the other format
            s.release_textures(m);
        }
    }
    if (glsl_core != (s.active.gl_version >= GlVersion{2, 0})) {
        // The GLSL entry points (core or ARB) are chosen once per module: a new module for the
        // new version, its programs built again with the other names.
        s.tier(Tier::PerPixel).release(s.ctx);
        s.tiers[static_cast<std::size_t>(Tier::PerPixel)] = make_perpixel_tier(s.active);
    }
    for (MaterialEntry& m : impl_->materials) {
        if (m.alive) {
            impl_->choose(m);
        }
    }
    impl_->release_unused();
    impl_->preparer.clear();  // vectors of tiers that may no longer run
    for (const auto& t : s.tiers) {
        t->forget_vectors(s.ctx);  // their GL copies with them
    }
    if (!s.active.has(Feature::VertexBufferObject)) {
        s.mesh_buffers.release(s.ctx);  // client arrays from now on (tiers drop theirs too)
    }
}

Renderer::GlObjects Renderer::live_gl_objects() const {
    GlObjects o;
    for (const MaterialEntry& m : impl_->materials) {
        for (const GLuint t :
             {m.gl.diffuse_tex, m.gl.normal_tex, m.gl.specular_tex, m.gl.occlusion_tex,
              m.gl.emissive_tex, m.gl.ambient_tex, m.gl.environment_tex, m.gl.ao_factor_tex}) {
            o.textures += t ? 1 : 0;
        }
    }
    for (const auto& t : impl_->tiers) {
        const GlObjects h = t->held();
        o.textures += h.textures;
        o.programs += h.programs;
        o.buffers += h.buffers;
        o.vertex_arrays += h.vertex_arrays;
    }
    o.buffers += impl_->mesh_buffers.buffers();
    for (const EnvironmentEntry& e : impl_->environments) {
        o.textures += e.texture ? 1 : 0;
    }
    return o;
}

const CapabilityMask& Renderer::mask() const {
    return impl_->mask;
}
std::size_t Renderer::cached_light_vector_pairs() const {
    return impl_->preparer.cached_pairs();
}

void Renderer::set_compress_textures(bool on) {
    if (impl_->desc.compress_textures == on) {
        return;
    }
    impl_->desc.compress_textures = on;
    for (MaterialEntry& m : impl_->materials) {
        if (m.alive) {
            impl_->release_textures(m);
        }
    }
}

Status Renderer::set_lod_pixels(double pixels) {
    if (Status st = check_lod_pixels(pixels); !st) {
        return st;
    }
    impl_->desc.lod_pixels = pixels;
    if (pixels > 0.0) {
        for (MeshEntry& e : impl_->meshes) {
            if (e.alive) {
                ensure_lods(e);  // its buffers follow on its next draw
            }
        }
    }
    return Ok{};
}

const RendererDesc& Renderer::desc() const {
    return impl_->desc;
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
    return impl_->ctx.take_log();
}

namespace {

Viewport frame_viewport(const FrameDesc& f) {
    return f.viewport.value_or(Viewport{0, 0, f.width, f.height});
}

// Clears `bits` inside `v` only (glClear ignores the viewport, not the scissor).
void clear_rect(const Viewport& v, GLbitfield bits) {
    glScissor(v.x, v.y, v.width, v.height);
    glEnable(GL_SCISSOR_TEST);
    glClear(bits);
    glDisable(GL_SCISSOR_TEST);
}

void clear_viewport(const FrameDesc& f, GLbitfield bits) {
    clear_rect(frame_viewport(f), bits);
}

// The frame's clear; with `stencil` the stencil too, to 0 through a full write mask, the host's
// mask and clear value put back (they are not in the state render() saves).
void clear_frame(const FrameDesc& f, GLbitfield bits, bool stencil) {
    if (!stencil) {
        clear_viewport(f, bits);
        return;
    }
    GLint mask = 0, value = 0;
    glGetIntegerv(GL_STENCIL_WRITEMASK, &mask);
    glGetIntegerv(GL_STENCIL_CLEAR_VALUE, &value);
    glStencilMask(~0u);
    glClearStencil(0);
    clear_viewport(f, bits | GL_STENCIL_BUFFER_BIT);
    glStencilMask(GLuint(mask));
    glClearStencil(value);
}

}  // namespace

void Renderer::Impl::begin_frame(const FrameDesc& f) {
    const FeatureCalls calls = stats.feature_calls;
    stats = FrameStats{};
    stats.feature_calls = calls;
    ++frame;
    stats.item_passes.assign(f.items.size(), 0);
    last_items.clear();
    for (const DrawItem& item : f.items) {
        last_items.emplace_back(item.mesh, item.material);
    }
    timer.begin();
    if (desc.restore_host_state) {
        // Core: the units perpixel binds (its five maps and the environment's cube map).
        const int units = active.core_profile ? 6 : std::min(supported.max_texture_units, 16);
        host.save(supported, units);
        host.neutral();
    }
    ctx.alpha_scratch = false;
    alpha_rect = Viewport{};
    ctx.frame = frame;
    ctx.buffers = active.has(Feature::VertexBufferObject);
    ctx.texture_storage = active.has(Feature::TextureStorage);
    ctx.compress = desc.compress_textures && active.has(Feature::TextureCompressionS3tc);
    ctx.compress_normals = desc.compress_textures && active.has(Feature::TextureCompressionRgtc);
    ctx.release_images = desc.release_uploaded_images;
    ctx.return_heap = desc.return_heap_after_uploads;
    if (desc.compress_textures && !ctx.compress) {
        ctx.note(active.missing_reason(Feature::TextureCompressionS3tc) +
                 ": textures are uploaded uncompressed");
    }
    ctx.mirrored_repeat = active.has(Feature::MirroredRepeat);
    ctx.edge_clamp = active.has(Feature::TextureEdgeClamp);
    ctx.instancing = active.has(Feature::Instancing) && desc.instance_runs.value_or(true);
    ctx.begin_buffers(desc.restore_host_state, supported.has(Feature::VertexBufferObject));
    follow_target_alpha();
    begin_output(f);
    const Viewport v = frame_viewport(f);
    glViewport(v.x, v.y, v.width, v.height);
    ctx.state.invalidate();
    ctx.state.reset();  // colour and depth writes on, so the clear reaches both
    if (f.clear != FrameClear::None) {
        // Linear: GL encodes it where it encodes the frame; the shader's encoding is applied here.
        glm::vec3 c = f.clear_color;
        if (ctx.shader_encodes) {
            c = glm::vec3(float(linear_to_srgb(c.x)), float(linear_to_srgb(c.y)),
                          float(linear_to_srgb(c.z)));
        }
        glClearColor(c.x, c.y, c.z, 1.0f);
        const bool colour = f.clear == FrameClear::ColorAndDepth || f.clear == FrameClear::All;
        clear_frame(f, colour ? GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT : GL_DEPTH_BUFFER_BIT,
                    f.clear == FrameClear::All);
    }
    glEnable(GL_DEPTH_TEST);
    if (!active.core_profile) {
        glMatrixMode(GL_PROJECTION);
        glLoadMatrixf(glm::value_ptr(glm::mat4(f.camera.projection)));
        glMatrixMode(GL_MODELVIEW);
    }
}

namespace {

// Whether the draw framebuffer's colour buffer is sRGB-capable (GL 3.0's attachment query; before
// it EXT_framebuffer_sRGB's GL_FRAMEBUFFER_SRGB_CAPABLE_EXT).
bool framebuffer_is_srgb(const Capabilities& c) {
    if (c.gl_version < GlVersion{3, 0}) {
        if (!c.extensions.has("GL_EXT_framebuffer_sRGB")) {
            return false;  // ARB_framebuffer_sRGB has no GL query before 3.0
        }
        GLboolean capable = GL_FALSE;
        glGetBooleanv(GL_FRAMEBUFFER_SRGB_CAPABLE_EXT, &capable);
        return capable == GL_TRUE;
    }
    GLint fbo = 0, buffer = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &fbo);
    glGetIntegerv(GL_DRAW_BUFFER, &buffer);
    GLenum attachment = GLenum(buffer);
    if (fbo == 0) {  // the default framebuffer names its buffers as left ones
        attachment = buffer == GL_FRONT || buffer == GL_FRONT_LEFT ? GL_FRONT_LEFT : GL_BACK_LEFT;
    } else if (attachment == GL_NONE) {
        return false;
    }
    GLint type = GL_NONE;  // an attachment of nothing has no encoding to ask for (an error)
    glGetFramebufferAttachmentParameteriv(GL_DRAW_FRAMEBUFFER, attachment,
                                          GL_FRAMEBUFFER_ATTACHMENT_OBJECT_TYPE, &type);
    if (type == GL_NONE) {
        return false;
    }
    GLint encoding = GL_LINEAR;
    glGetFramebufferAttachmentParameteriv(GL_DRAW_FRAMEBUFFER, attachment,
                                          GL_FRAMEBUFFER_ATTACHMENT_COLOR_ENCODING, &encoding);
    return encoding == GL_SRGB;
}

}  // namespace

void Renderer::Impl::follow_target_alpha() {
    // Every frame (one glGet beside HostState's hundred): a host may re-attach its framebuffer
    // object, reuse a deleted one's name or make another surface current.
    if (supported.core_profile) {
        return;  // no fixed-function tiers, so no destination alpha to need
    }
    GLint alpha = 0;
    glGetIntegerv(GL_ALPHA_BITS, &alpha);  // the bound draw framebuffer's (compatibility)
    const bool had = supported.alpha_bits > 0;
    supported.alpha_bits = active.alpha_bits = alpha;
    if (had == (alpha > 0)) {
        return;
    }
    // Chosen again, each tier's objects and light vectors kept: a host that alternates targets
    // (an RGB8 pass, then its window) switches tiers without releasing or recomputing anything.
    for (MaterialEntry& m : materials) {
        if (m.alive) {
            choose(m);
        }
    }
}

void Renderer::Impl::begin_output(const FrameDesc& f) {
    ctx.srgb_textures = active.has(Feature::TextureSrgb);
    const bool srgb = f.output == ColorEncoding::Srgb;
    const bool fb = active.has(Feature::FramebufferSrgb);
    // Read each frame that asks for sRGB, as the alpha bits are (a linear frame asks nothing).
    const bool encodes = srgb && fb && framebuffer_is_srgb(supported);
    ctx.shader_encodes = srgb && !encodes;
    stats.output = f.output;
    stats.srgb_framebuffer = encodes;
    if (fb) {
        ctx.count(Feature::FramebufferSrgb);
        encodes ? glEnable(GL_FRAMEBUFFER_SRGB) : glDisable(GL_FRAMEBUFFER_SRGB);
        srgb_on = encodes;
    } else if (supported.has(Feature::FramebufferSrgb)) {
        // Masked away but there: off, so that a host's encoding does not encode the frame again
        // (over the shader's, or a linear frame's values).
        glDisable(GL_FRAMEBUFFER_SRGB);
    }
}

void Renderer::Impl::release_uploaded() {
    for (const MapImage& img : ctx.take_uploaded()) {
        img.release();
    }
}

void Renderer::Impl::report_failed_decodes(const MaterialEntry& mat) {
    static constexpr const char* kNames[] = {"diffuse texture", "normal map", "specular texture",
                                             "occlusion texture", "emissive texture"};
    for (const auto& [id, why] : ctx.take_failed_decodes()) {
        const auto maps = mat.desc.maps();
        std::size_t k = 0;
        while (k < maps.size() && maps[k]->id() != id) {
            ++k;
        }
        const bool flat = k < maps.size() && maps[k]->get() == flat_normal_map().get();
        ctx.note("material '" + mat.desc.name + "': " +
                 (k < maps.size() ? kNames[k] : "a texture") + " could not be decoded (" + why +
                 "), drawn with " + (flat ? "a flat normal map" : "the missing-texture checker"));
    }
}

void Renderer::Impl::end_frame() {
    if (alpha_rect.width > 0 && alpha_rect.height > 0) {
        // Destination alpha held N.L and (N.H)^m between dot3's passes (or a BLEND item's
        // coverage): opaque again where those items can be, so a host that composites or captures
        // with alpha sees 1. An alpha-only clear is a read-modify-write of each pixel on software
        // drivers (1.2 ms over 1280x720 here), so not over the whole viewport.
        ctx.state.color_mask(false, true);
        glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
        clear_rect(alpha_rect, GL_COLOR_BUFFER_BIT);
        ctx.state.reset();
    }
    glFrontFace(GL_CCW);
    mesh_buffers.evict(ctx, frame, preparer.keep_frames);
    for (const auto& t : tiers) {
        t->end_frame(ctx, preparer.keep_frames);
    }
    stats.buffer_bytes = mesh_buffers.bytes();
    stats.texture_bytes = ctx.texture_bytes();
    for (const auto& t : tiers) {
        stats.buffer_bytes += t->held_bytes();
    }
    if (desc.restore_host_state) {
        host.restore();
    } else {
        if (seamless_on) {
            glDisable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
        }
        if (srgb_on) {
            glDisable(GL_FRAMEBUFFER_SRGB);
        }
    }
    seamless_on = srgb_on = false;
    ctx.state.invalidate();  // the host owns the state between frames
}

void Renderer::Impl::plan(const FrameDesc& f, std::vector<PlannedItem>& out) {
    out.assign(f.items.size(), PlannedItem{});
    item_passes.assign(f.items.size(), {});
    item_subdivision.assign(f.items.size(), 0);
    for (std::size_t i = 0; i < f.items.size(); ++i) {
        const DrawItem& item = f.items[i];
        MeshEntry* me = lookup(meshes, item.mesh);
        const MaterialEntry* mat = lookup(materials, item.material);
        if (!me || !mat) {
            out[i].needs.draw = false;
            continue;
        }
        if (!mat->choice.available) {
            out[i] = {me->data.get(),
                      ItemNeeds{false, false, false}};  // the choice's log line says why
            continue;
        }
        ItemPasses& p = item_passes[i];
        p.diffuse = f.diffuse && mat->desc.diffuse_enabled;
        p.specular = f.specular && material_needs(mat->desc).specular;
        out[i] = {me->data.get(), tier(mat->choice.tier).needs(p.diffuse, p.specular)};
        if (desc.dot3_subdivide && mat->choice.tier == Tier::Dot3 && p.specular) {
            if (const int levels = subdivision_for(f, i, *me); levels > 0) {
                out[i].mesh = subdivided(*me, levels);
                item_subdivision[i] = levels;
                ++stats.subdivided_items;
                stats.subdivided_triangles += out[i].mesh->mesh.triangle_count();
            }
        }
    }
}

namespace {

// From `p` to the nearest point of `b`'s surface (inside it, to its nearest face: an eye or a light
// in a room is as far from its walls as from that face, not 0).
double distance_to(const Aabb& b, glm::dvec3 p) {
    const glm::dvec3 q = glm::clamp(p, b.min, b.max);
    if (q != p) {
        return glm::length(p - q);
    }
    const glm::dvec3 lo = p - b.min, hi = b.max - p;
    return std::min({lo.x, lo.y, lo.z, hi.x, hi.y, hi.z});
}

}  // namespace

int Renderer::Impl::subdivision_for(const FrameDesc& f, std::size_t i, MeshEntry& e) const {
    const PreparedMesh& m = *e.data;
    if (!m.bounds.valid) {
        return 0;
    }
    if (e.longest_edge < 0.0) {
        e.longest_edge = longest_edge(m.mesh);
    }
    const DrawItem& item = f.items[i];
    const double edge = e.longest_edge * max_axis_scale(item.world);
    const Aabb box = transform_bounds(m.bounds, item.world);
    const double eye = distance_to(box, glm::dvec3(glm::inverse(f.camera.view)[3]));
    double spread = 0.0;
    const std::size_t n = item.all_lights ? f.lights.size() : item.lights.size();
    for (std::size_t k = 0; k < n; ++k) {
        const LightDesc& l = f.lights[item.all_lights ? k : item.lights[k]];
        const double light = l.kind == LightKind::Point ? distance_to(box, l.position) : 1e300;
        spread = std::max(spread, half_vector_spread(edge, light, eye));
    }
    return subdivision_levels(spread, m.mesh.triangle_count());
}

const PreparedMesh* Renderer::Impl::subdivided(MeshEntry& e, int levels) {
    auto& copy = e.subdivided[std::size_t(levels)];
    if (!copy) {
        copy = prepare_mesh(subdivide_mesh(e.data->mesh, levels), "subdivided");
    }
    return copy.get();
}

// The level of detail item i draws (tangent/mesh_lod.hpp): from its mesh's bounding sphere, where
// the camera sees it, and the viewport's height. perpixel items take one; dot3 items where their
// interpolated light and half vectors would not move (vertex_lighting_allows_lod); gouraud items,
// lit wholly at the vertices, none.
int Renderer::Impl::choose_lod(const FrameDesc& f, std::size_t i, const PreparedItem& it,
                               const MeshEntry& e, const MaterialEntry& mat, glm::dvec3 eye) const {
    const PreparedMesh& m = *e.data;
    // Levels are built once lod_pixels > 0 and kept when it goes back to 0 (select_lod: none).
    if (e.lods.empty() || !m.bounds.valid || mat.choice.tier == Tier::Gouraud ||
        item_subdivision[i] > 0) {
        return 0;
    }
    const glm::dvec3 centre = (m.bounds.min + m.bounds.max) * 0.5;
    const double radius = glm::length(m.bounds.max - m.bounds.min) * 0.5;
    const glm::dmat4& world = f.items[i].world;
    if (mat.choice.tier == Tier::Dot3 &&
        !vertex_lighting_allows_lod(glm::dvec3(world * glm::dvec4(centre, 1.0)),
                                    radius * max_axis_scale(world), eye, f.lights, it.lights)) {
        return 0;
    }
    // The bounds and the errors are in the mesh's own units, also where the item draws a baked
    // copy.
    const double px =
        lod_pixels_per_unit(world, centre, radius, f.camera, frame_viewport(f).height);
    return select_lod(e.lods, px, desc.lod_pixels);
}

// Drawn items in the order that changes the least state between them: by tier (programs and
// fixed-function set-up), then material (textures, uniforms), then mesh (buffers); ties keep the
// frame's order, so a frame draws the same way every time. BLEND items come after all the others,
// back to front: by the eye-space z of their bounds' centres, farthest (most negative) first.
void Renderer::Impl::sort_items(const FrameDesc& f, const std::vector<PreparedItem>& prepared,
                                glm::dvec3 eye) {
    order.clear();
    blend_depth.assign(f.items.size(), 0.0);
    item_lod.assign(f.items.size(), 0);
    for (std::uint32_t i = 0; i < f.items.size(); ++i) {
        if (!prepared[i].draw) {
            continue;
        }
        order.push_back(i);
        const MeshEntry& me = *lookup(meshes, f.items[i].mesh);
        const MaterialEntry& mat = *lookup(materials, f.items[i].material);
        item_lod[i] = choose_lod(f, i, prepared[i], me, mat, eye);
        stats.lod_items += item_lod[i] > 0 ? 1 : 0;
        if (mat.desc.alpha_mode == AlphaMode::Blend) {
            const Aabb& b = me.data->bounds;
            const glm::dvec3 centre = b.valid ? (b.min + b.max) * 0.5 : glm::dvec3(0.0);
            blend_depth[i] = (f.camera.view * f.items[i].world * glm::dvec4(centre, 1.0)).z;
        }
    }
    auto key = [&](std::uint32_t i) {
        const MaterialHandle m = f.items[i].material;
        const MaterialEntry& e = *lookup(materials, m);
        const bool blend = e.desc.alpha_mode == AlphaMode::Blend;
        return std::tuple(blend, blend ? blend_depth[i] : 0.0, int(e.choice.tier), m.index,
                          prepared[i].mesh_key, item_lod[i]);
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
}

MeshArrays Renderer::Impl::set_up_item(const FrameDesc& f, std::size_t i, const PreparedItem& it,
                                       const MaterialEntry& mat) {
    static const std::vector<MeshLod> kNoLods;  // a subdivided copy has none
    const std::vector<MeshLod>& lods =
        item_subdivision[i] > 0 ? kNoLods : lookup(meshes, f.items[i].mesh)->lods;
    const MeshArrays arrays =
        mesh_buffers.arrays(ctx, *it.mesh, lods, it.mesh_key, it.mesh_id, ctx.buffers, frame)
            .at_lod(item_lod[i]);
    if (!active.core_profile) {
        glLoadMatrixf(glm::value_ptr(glm::mat4(f.camera.view * it.model)));
        glEnableClientState(GL_VERTEX_ARRAY);
        ctx.bind_array_buffer(arrays.vertex_buffer);
        glVertexPointer(3, GL_FLOAT, 0, arrays.positions);
    }
    glFrontFace(it.frame.mirrored ? GL_CW : GL_CCW);
    if (mat.desc.double_sided) {
        glDisable(GL_CULL_FACE);
    } else {
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
    }
    return arrays;
}

void Renderer::Impl::finish_item(const FrameDesc& f, MaterialEntry& mat, const TierDrawn& drawn,
                                 std::span<const std::uint32_t> items) {
    ctx.state.reset();
    report_failed_decodes(mat);
    release_uploaded();
    if (!mat.maps_released && desc.release_uploaded_images) {
        // What the tier uploaded went as it was uploaded; this lets go of what it does not read
        // (an occlusion map without ambient light, say) until something does.
        for (const MapImage* map : mat.desc.maps()) {
            map->release();
        }
        mat.maps_released = true;
    }
    if (ctx.alpha_scratch) {  // set by this draw (begin_frame and the last finish_item clear it)
        ctx.alpha_scratch = false;
        const Viewport v = frame_viewport(f);
        for (const std::uint32_t i : items) {
            alpha_rect =
                rect_union(alpha_rect, screen_rect(lookup(meshes, f.items[i].mesh)->data->bounds,
                                                   f.items[i].world, f.camera, v));
        }
    }
    if (!active.core_profile) {
        glDisableClientState(GL_VERTEX_ARRAY);
    }
    const Tier t = mat.choice.tier;
    if (!drawn.failure.empty()) {
        // Re-picked after the frame, below the tier that failed (never inside the draw loop).
        ctx.note("material '" + mat.desc.name + "': " + drawn.failure);
        mat.failed_tier = t;
        mat.failure = std::string(tier_name(t)) + " failed: " + drawn.failure;
    }
    for (const std::uint32_t i : items) {
        stats.passes += drawn.passes;
        stats.item_passes[i] = drawn.passes;
        stats.passes_per_tier[static_cast<std::size_t>(t)] += drawn.passes;
    }
}

void Renderer::Impl::draw_item(const FrameDesc& f, std::size_t i, const PreparedItem& it,
                               glm::dvec3 eye) {
    MaterialEntry& mat = *lookup(materials, f.items[i].material);
    const auto [diffuse, specular] = item_passes[i];
    const MeshArrays arrays = set_up_item(f, i, it, mat);
    const TierDrawn drawn =
        tier(mat.choice.tier)
            .draw(ctx, TierItem{it, arrays, mat.desc, mat.gl, f, eye, diffuse, specular});
    const std::uint32_t index = std::uint32_t(i);
    finish_item(f, mat, drawn, std::span(&index, 1));
}

std::size_t Renderer::Impl::run_end(const FrameDesc& f, const std::vector<PreparedItem>& prepared,
                                    std::size_t k) const {
    const std::uint32_t first = order[k];
    const MaterialHandle m = f.items[first].material;
    const MaterialEntry& mat = *lookup(materials, m);
    const PreparedItem& a = prepared[first];
    if (!tiers[static_cast<std::size_t>(mat.choice.tier)]->draws_runs(ctx) || !a.frame.uniform ||
        a.frame.mirrored) {
        return k + 1;
    }
    std::size_t end = k + 1;
    for (; end < order.size(); ++end) {
        const std::uint32_t i = order[end];
        const PreparedItem& b = prepared[i];
        const bool same =
            f.items[i].material.index == m.index &&
            f.items[i].material.generation == m.generation && b.mesh_key == a.mesh_key &&
            item_lod[i] == item_lod[first] && b.frame.uniform && !b.frame.mirrored &&
            std::equal(a.lights.begin(), a.lights.end(), b.lights.begin(), b.lights.end()) &&
            item_passes[i].diffuse == item_passes[first].diffuse &&
            item_passes[i].specular == item_passes[first].specular;
        if (!same) {
            break;
        }
    }
    return end;
}

void Renderer::Impl::draw_run(const FrameDesc& f, const std::vector<PreparedItem>& prepared,
                              std::size_t k, std::size_t end, glm::dvec3 eye) {
    const std::uint32_t first = order[k];
    MaterialEntry& mat = *lookup(materials, f.items[first].material);
    const auto [diffuse, specular] = item_passes[first];
    const MeshArrays arrays = set_up_item(f, first, prepared[first], mat);
    run_scratch.clear();
    for (std::size_t r = k; r < end; ++r) {
        run_scratch.push_back(
            TierItem{prepared[order[r]], arrays, mat.desc, mat.gl, f, eye, diffuse, specular});
    }
    const TierDrawn drawn = tier(mat.choice.tier).draw_run(ctx, run_scratch);
    finish_item(f, mat, drawn, std::span(order).subspan(k, end - k));
}

const FrameStats& Renderer::render(const FrameDesc& f) {
    Impl& s = *impl_;
    const auto t0 = std::chrono::steady_clock::now();
    s.begin_frame(f);
    s.resolve_environment(f);
    const glm::dvec3 eye_world = glm::dvec3(glm::inverse(f.camera.view)[3]);

    // CPU half: object frames, baked meshes, light vectors where the tier needs them.
    std::vector<PlannedItem>& plan = s.plan_scratch;
    s.plan(f, plan);
    PrepStats prep;
    const auto prep_start = std::chrono::steady_clock::now();
    const std::vector<PreparedItem>& prepared = s.preparer.prepare(f, plan, prep);
    s.stats.cpu_update_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - prep_start)
            .count();
    s.stats.pairs_recomputed = prep.pairs_recomputed;
    s.stats.pairs_reused = prep.pairs_reused;
    s.stats.vertices_updated = prep.vertices_updated;
    s.stats.half_vectors_updated = prep.half_vectors_updated;

    for (std::size_t i = 0; i < f.items.size(); ++i) {
        if (!plan[i].mesh) {
            s.ctx.note("draw item " + std::to_string(i) +
                       ": stale or invalid mesh/material handle, skipped");
        }
    }
    s.sort_items(f, prepared, eye_world);
    for (std::size_t k = 0; k < s.order.size();) {
        const std::size_t end = s.run_end(f, prepared, k);
        if (end - k > 1) {
            s.draw_run(f, prepared, k, end, eye_world);
        } else {
            s.draw_item(f, s.order[k], prepared[s.order[k]], eye_world);
        }
        k = end;
    }
    for (MaterialEntry& m : s.materials) {
        if (m.alive && m.failed_tier && m.choice.tier == *m.failed_tier) {
            s.choose(m);
        }
    }
    s.end_frame();
    s.timer.end();
    s.stats.gpu_ms = s.timer.last_ms();
    s.stats.cpu_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return s.stats;
}

}  // namespace tangent
