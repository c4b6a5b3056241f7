// Renderer environments (Renderer::add_environment): prepared on a worker thread, uploaded once as
// a cube map whose mip k is the prefiltered level k, resolved per frame into the FrameEnvironment
// the tiers read.
#include "renderer_impl.hpp"

#include <algorithm>

namespace tangent {

namespace {

// The chain as one mipmapped cube map: level k is mip k, exactly (size >> k) wide as GL's mip chain
// wants (any size, not only powers of two). A level the chain holds at another size (kept at
// kMinLevelSize) is resampled to its mip's: the widest lobes are the smoothest, and their 4^2 and
// 2^2 texels hold them where GL samples between texel centres.
// `float_textures`: GL 3.0 or GL_ARB_texture_float (RGB16F); without, 8 bits, clamped at 1.
GLuint upload_chain(const PrefilteredEnvironment& pre, bool float_textures) {
    GLuint id = 0;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_CUBE_MAP, id);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    const int top = pre.levels[0].size;
    for (std::size_t k = 0; k < pre.levels.size(); ++k) {
        const EnvironmentCube level = resample_cube(pre.levels[k], std::max(top >> k, 1));
        for (int f = 0; f < 6; ++f) {
            glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), GLint(k),
                         float_textures ? GL_RGB16F : GL_RGB8, level.size, level.size, 0, GL_RGB,
                         GL_FLOAT, level.faces[std::size_t(f)].data());
        }
    }
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, GLint(pre.levels.size()) - 1);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) {
        glTexParameteri(GL_TEXTURE_CUBE_MAP, wrap, GL_CLAMP_TO_EDGE);
    }
    glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
    return id;
}

}  // namespace

Result<EnvironmentHandle> Renderer::add_environment(std::shared_ptr<const EnvironmentCube> cube,
                                                    std::string name) {
    if (!cube || cube->size < 1 || cube->size > 4096) {
        return Error{"renderer: add_environment '" + name + "': " +
                     (cube ? "a cube of " + std::to_string(cube->size) + "^2 faces (1 to 4096)"
                           : std::string("no cube"))};
    }
    for (const auto& face : cube->faces) {
        if (face.size() != std::size_t(cube->size) * std::size_t(cube->size)) {
            return Error{"renderer: add_environment '" + name + "': a face holds " +
                         std::to_string(face.size()) + " texels, not " +
                         std::to_string(cube->size) + "^2"};
        }
    }
    Impl& s = *impl_;
    std::uint32_t slot = 0;
    while (slot < s.environments.size() && s.environments[slot].alive) {
        ++slot;
    }
    if (slot == s.environments.size()) {
        s.environments.emplace_back();
    }
    EnvironmentEntry& e = s.environments[slot];
    e.alive = true;
    e.pending =
        std::async(std::launch::async, [cube = std::move(cube), name = std::move(name)] {
            return std::make_shared<const PreparedEnvironment>(prepare_environment(*cube, name));
        }).share();
    return EnvironmentHandle{slot, e.generation};
}

EnvironmentEntry* Renderer::Impl::environment_entry(EnvironmentHandle h) {
    if (h.index >= environments.size() || !environments[h.index].alive ||
        environments[h.index].generation != h.generation) {
        return nullptr;
    }
    return &environments[h.index];
}

Status Renderer::remove_environment(EnvironmentHandle h) {
    EnvironmentEntry* e = impl_->environment_entry(h);
    if (!e) {
        return Error{"renderer: remove_environment: stale or invalid environment handle"};
    }
    if (e->pending.valid()) {
        e->pending.wait();
    }
    if (e->texture) {
        glDeleteTextures(1, &e->texture);
    }
    const std::uint32_t generation = e->generation + 1;
    *e = EnvironmentEntry{};
    e->generation = generation;
    if (impl_->shown_environment == h.index) {
        impl_->shown_environment.reset();
    }
    return Ok{};
}

bool Renderer::has_environment(EnvironmentHandle h) const {
    return impl_->environment_entry(h) != nullptr;
}

std::shared_ptr<const PreparedEnvironment> Renderer::environment(EnvironmentHandle h) const {
    const EnvironmentEntry* e = impl_->environment_entry(h);
    return e && e->ready() ? e->pending.get() : nullptr;  // a shared_future: any number of reads
}

void Renderer::wait_for_environment(EnvironmentHandle h) {
    if (const EnvironmentEntry* e = impl_->environment_entry(h); e && e->pending.valid()) {
        e->pending.wait();
    }
}

void Renderer::Impl::resolve_environment(const FrameDesc& f) {
    ctx.environment = nullptr;
    EnvironmentEntry* e = environment_entry(f.environment);
    if (!e) {
        if (f.environment.valid()) {
            ctx.note("frame: stale or invalid environment handle, drawn without one");
        }
        return;
    }
    if (e->ready()) {
        shown_environment = f.environment.index;
    } else if (!shown_environment || !environments[*shown_environment].ready()) {
        return;  // nothing prepared yet: no term this frame
    }
    EnvironmentEntry& shown = environments[*shown_environment];
    const PreparedEnvironment& prepared = *shown.ready();
    if (!shown.texture) {
        const bool floats =
            active.gl_version >= GlVersion{3, 0} || active.extensions.has("GL_ARB_texture_float");
        if (!floats) {
            ctx.note("environment: no float textures (GL " + active.version_string +
                     " without GL_ARB_texture_float): its reflections are held in 8 bits, "
                     "clipped at 1");
        }
        shown.texture = upload_chain(prepared.reflection, floats);
    }
    FrameEnvironment& fe = frame_environment;
    fe.texture = shown.texture;
    fe.intensity = f.environment_intensity;
    for (std::size_t i = 0; i < 9; ++i) {
        fe.sh[i] = prepared.irradiance.coefficients[i] * f.environment_intensity;
    }
    // GL's chain stops at 1x1: a small cube has fewer mips than the chain has levels.
    const int top = prepared.reflection.levels[0].size;
    fe.size = float(top);
    fe.last_level =
        std::min(float(prepared.reflection.levels.size() - 1), std::floor(std::log2(float(top))));
    fe.from_world = environment_from_world(f.environment_rotation);
    ctx.environment = &fe;
    if (active.has(Feature::SeamlessCubeMap)) {
        ctx.count(Feature::SeamlessCubeMap);
        glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);  // off again at the frame's end
        seamless_on = true;
    }
}

void Renderer::Impl::release_environments() {
    for (EnvironmentEntry& e : environments) {
        if (e.pending.valid()) {
            e.pending.wait();
        }
        if (e.texture) {
            glDeleteTextures(1, &e.texture);
            e.texture = 0;
        }
    }
}

}  // namespace tangent
