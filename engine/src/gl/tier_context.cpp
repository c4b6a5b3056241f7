// What the renderer lends its tiers: counted entry points, the log, texture uploads.
#include "tier_module.hpp"

#include <tangent/pbr.hpp>
#include <tangent/texture_math.hpp>
#include <tangent/workarounds.hpp>

#include <algorithm>
#include <chrono>

namespace tangent {

void TierContext::active_texture(int unit) {
    count(Feature::Multitexture);
    glActiveTexture(GLenum(GL_TEXTURE0 + unit));
}

void TierContext::client_active_texture(int unit) {
    count(Feature::Multitexture);
    glClientActiveTexture(GLenum(GL_TEXTURE0 + unit));
}

void TierContext::begin_buffers(bool known_zero, bool driver_has_buffers) {
    driver_has_buffers_ = driver_has_buffers;
    array_buffer_ = element_buffer_ = known_zero ? 0 : kUnknown;
    vertex_array_ = kUnknown;
}

void TierContext::bind_buffer(GLenum target, GLuint b, GLuint& known) {
    if (known == b) {
        return;
    }
    if (b == 0 && !buffers) {
        // Client arrays after a host that left a buffer bound (restore_host_state off): unbind it,
        // or the addresses would be read as offsets. Hygiene the host skipped, not a feature use.
        if (driver_has_buffers_) {
            glBindBuffer(target, 0);
        }
        known = 0;
        return;
    }
    count(Feature::VertexBufferObject);
    glBindBuffer(target, b);
    known = b;
}

void TierContext::bind_array_buffer(GLuint b) {
    bind_buffer(GL_ARRAY_BUFFER, b, array_buffer_);
}

void TierContext::bind_element_buffer(GLuint b) {
    bind_buffer(GL_ELEMENT_ARRAY_BUFFER, b, element_buffer_);
}

void TierContext::bind_vertex_array(GLuint vao) {
    if (vertex_array_ != vao) {
        glBindVertexArray(vao);
        vertex_array_ = vao;
        element_buffer_ = kUnknown;
    }
}

void TierContext::forget_buffer(GLuint b) {
    for (GLuint* known : {&array_buffer_, &element_buffer_}) {
        if (*known == b) {
            *known = kUnknown;
        }
    }
}

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

}  // namespace

void TierContext::draw_triangles(const MeshArrays& a, std::size_t client_bytes) {
    bind_element_buffer(a.index_buffer);
    const auto t0 = Clock::now();
    glDrawElements(GL_TRIANGLES, a.index_count, a.index_type, a.indices);
    stats->draw_call_ms += ms_since(t0);
    ++stats->draw_calls;
    stats->triangles += std::size_t(a.index_count / 3);
    stats->bytes_uploaded += client_bytes;
}

void TierContext::draw_instanced(const MeshArrays& a, GLsizei instances, std::size_t client_bytes) {
    bind_element_buffer(a.index_buffer);
    count(Feature::Instancing);
    const auto t0 = Clock::now();
    glDrawElementsInstanced(GL_TRIANGLES, a.index_count, a.index_type, a.indices, instances);
    stats->draw_call_ms += ms_since(t0);
    ++stats->draw_calls;
    stats->triangles += std::size_t(a.index_count / 3) * std::size_t(instances);
    stats->bytes_uploaded += client_bytes;
}

void TierContext::note(const std::string& line) {
    if (logged_.size() >= kMaxLogged) {
        logged_.clear();
    }
    if (logged_.insert(line).second) {
        say(line);
    }
}

void TierContext::note_changed(const std::string& line, std::string& last) {
    if (line != last) {
        say(line);
        last = line;
    }
}

void TierContext::say(const std::string& line) {
    if (sink) {
        sink(line);
    } else {
        log_.push_back(line);
    }
}

std::vector<std::string> TierContext::take_log() {
    std::vector<std::string> out;
    out.swap(log_);
    return out;
}

namespace {

// How a map is held: as handed (8-bit RGB or RGBA), S3TC (DXT1 for RGB, DXT5 for RGBA) or RGTC2
// (the first two channels: a normal map's x and y).
enum class Packing : std::uint8_t { None, S3tc, Rgtc2 };

// `srgb`: the RGB decoded from sRGB when sampled (EXT_texture_sRGB), alpha linear.
GLenum internal_format(int channels, Packing p, bool srgb) {
    switch (p) {
        case Packing::S3tc:
            if (srgb) {
                return channels == 4 ? GL_COMPRESSED_SRGB_ALPHA_S3TC_DXT5_EXT
                                     : GL_COMPRESSED_SRGB_S3TC_DXT1_EXT;
            }
            return channels == 4 ? GL_COMPRESSED_RGBA_S3TC_DXT5_EXT
                                 : GL_COMPRESSED_RGB_S3TC_DXT1_EXT;
        case Packing::Rgtc2:
            return GL_COMPRESSED_RG_RGTC2;
        case Packing::None:
            break;
    }
    if (srgb) {
        return channels == 4 ? GL_SRGB8_ALPHA8 : GL_SRGB8;
    }
    return channels == 4 ? GL_RGBA8 : GL_RGB8;
}

// What a level of w x h texels holds in the driver: 8 (DXT1) or 16 (DXT5, RGTC2) bytes per 4x4
// block, compressed; otherwise the bytes handed to GL.
std::size_t level_bytes(int w, int h, int channels, Packing p) {
    if (p == Packing::None) {
        return std::size_t(w) * std::size_t(h) * std::size_t(channels);
    }
    const std::size_t blocks = std::size_t((w + 3) / 4) * std::size_t((h + 3) / 4);
    return blocks * (p == Packing::S3tc && channels != 4 ? 8 : 16);
}
std::size_t level_bytes(const Image8& l, Packing p) {
    return level_bytes(l.width, l.height, l.channels, p);
}

// Rows per glTexSubImage2D call: the driver converts (and compresses) what one call hands it in a
// buffer of its own, as big as the call's rows (heaptrack, a 2048^2 RGTC2 normal map: 8.4 MB for a
// whole level), so a band bounds it. A multiple of 4, the compressed formats' block height: a band
// starts on a block and is whole blocks tall, or ends at the level's last row.
constexpr int kBandRows = 64;

// Makes room for level `level` of w x h texels, without pixels. With ARB_texture_storage level 0
// allocates the whole chain at once, immutable, and each level is copied in; without it llvmpipe
// allocates level 0 alone and, when the texture is first drawn, the full chain and copies the
// levels across (heaptrack: the driver's peak for two 2048^2 maps 89 MB with glTexImage2D, 56 MB
// with storage). A compressed format is compressed by the driver from the 8-bit rows (S3TC and
// RGTC allow it for bands of whole blocks; RGTC2 keeps R and G).
void allocate_level(bool storage, int level, int w, int h, int channels, Packing packing,
                    bool srgb = false) {
    const GLenum internal = internal_format(channels, packing, srgb);
    if (!storage) {
        glTexImage2D(GL_TEXTURE_2D, level, GLint(internal), w, h, 0,
                     channels == 4 ? GL_RGBA : GL_RGB, GL_UNSIGNED_BYTE, nullptr);
        return;
    }
    if (level == 0) {
        int levels = 1;
        for (int size = std::max(w, h); size > 1; size /= 2) {
            ++levels;
        }
        glTexStorage2D(GL_TEXTURE_2D, levels, internal, w, h);
    }
}

// Rows [y, y + rows) of a level `w` texels wide, tightly packed.
void upload_rows(int level, int y, int w, int rows, int channels, const std::uint8_t* bytes) {
    glTexSubImage2D(GL_TEXTURE_2D, level, 0, y, w, rows, channels == 4 ? GL_RGBA : GL_RGB,
                    GL_UNSIGNED_BYTE, bytes);
}

// Uploads one level, kBandRows rows per call.
void upload_level(bool storage, int level, const Image8& l, Packing packing, bool srgb) {
    allocate_level(storage, level, l.width, l.height, l.channels, packing, srgb);
    for (int y = 0; y < l.height; y += kBandRows) {
        upload_rows(level, y, l.width, std::min(kBandRows, l.height - y), l.channels, l.at(0, y));
    }
}

// `img` with at least three channels: itself, or (a grey map) its channel repeated into `rgb`.
const Image8& at_least_rgb(const Image8& img, Image8& rgb) {
    if (img.channels >= 3) {
        return img;
    }
    rgb = rgb_channels(img);
    return rgb;
}

// Creates and binds a texture object; level 0 is uploaded by the caller.
GLuint new_texture() {
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    return t;
}

}  // namespace

// Both uploads stream their mip chains: a colour map a level at a time (a 2048^2 map holds its own
// pixels plus two smaller levels while it uploads, not a copy of the chain), a normal map a band
// of rows at a time (its float levels are 4x the 8-bit image). The levels equal color_mip_chain /
// normal_mip_chain's (TextureMathTest).
GLint TierContext::wrap_of(Wrap w) {
    if (w == Wrap::MirroredRepeat) {
        if (mirrored_repeat) {
            count(Feature::MirroredRepeat);
            return GL_MIRRORED_REPEAT;
        }
        note("mirrored_repeat missing: MIRRORED_REPEAT textures are drawn with REPEAT");
        return GL_REPEAT;
    }
    if (w == Wrap::ClampToEdge) {
        if (edge_clamp) {
            count(Feature::TextureEdgeClamp);
            return GL_CLAMP_TO_EDGE;
        }
        note(
            "texture_edge_clamp missing: CLAMP_TO_EDGE textures are drawn with GL_CLAMP (the "
            "border blends in at the edges)");
        return GL_CLAMP;
    }
    return GL_REPEAT;
}

void TierContext::apply_sampling(const TextureMapping& t, bool mipmapped) {
    const bool mips = mipmapped && t.mipmaps;
    const GLint min = mips ? (t.nearest_min ? GL_NEAREST_MIPMAP_LINEAR : GL_LINEAR_MIPMAP_LINEAR)
                           : (t.nearest_min ? GL_NEAREST : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, min);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, t.nearest_mag ? GL_NEAREST : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap_of(t.wrap_s));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap_of(t.wrap_t));
}

void TierContext::texture_matrix(int unit, const TextureMapping* t) {
    const bool set = t && !t->identity();
    if (std::size_t(unit) >= matrix_set_.size()) {
        matrix_set_.resize(std::size_t(unit) + 1, false);
    }
    if (!set && !matrix_set_[std::size_t(unit)]) {
        return;
    }
    glMatrixMode(GL_TEXTURE);
    if (set) {
        const auto [r0, r1] = t->rows();
        const float m[16] = {float(r0.x), float(r1.x), 0, 0, float(r0.y), float(r1.y), 0, 0,
                             0,           0,           1, 0, float(r0.z), float(r1.z), 0, 1};
        glLoadMatrixf(m);
    } else {
        glLoadIdentity();
    }
    glMatrixMode(GL_MODELVIEW);
    matrix_set_[std::size_t(unit)] = set;
}

void TierContext::texture_matrix_scale(int unit, float s) {
    if (std::size_t(unit) >= matrix_set_.size()) {
        matrix_set_.resize(std::size_t(unit) + 1, false);
    }
    glMatrixMode(GL_TEXTURE);
    glLoadIdentity();
    glScalef(s, s, s);
    glMatrixMode(GL_MODELVIEW);
    matrix_set_[std::size_t(unit)] = s != 1.0f;
}

void TierContext::texture_unit_on(int unit, GLuint tex, const MeshArrays& a,
                                  const TextureMapping& map) {
    if (active->has(Feature::Multitexture)) {
        active_texture(unit);
        client_active_texture(unit);
    }
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, tex);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    if (a.uvs) {
        bind_array_buffer(a.vertex_buffer);
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(2, GL_FLOAT, 0, a.texcoords(map.texcoord));
        texture_matrix(unit, &map);
    }
}

void TierContext::texture_unit_off(int unit, const MeshArrays& a) {
    const bool units = active->has(Feature::Multitexture);
    if (units) {
        active_texture(unit);
        client_active_texture(unit);
    }
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    if (a.uvs) {
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    glDisable(GL_TEXTURE_2D);
    reset_texture_matrices();
    if (units) {
        active_texture(0);
        client_active_texture(0);
    }
}

void TierContext::reset_texture_matrices() {
    // Without multitexture (GL 1.1) there is one unit, always the active one: no call to select it.
    const bool units = active->has(Feature::Multitexture);
    for (std::size_t u = 0; u < matrix_set_.size(); ++u) {
        if (matrix_set_[u]) {
            if (units) {
                active_texture(int(u));
            }
            texture_matrix(int(u), nullptr);
        }
    }
}

GLuint TierContext::upload_color_texture(const Image8& grey_or_colour,
                                         const TextureMapping& sampling, bool srgb) {
    Image8 rgb;  // a grey map (occlusion, kept as one channel) goes up as RGB
    const Image8& img = at_least_rgb(grey_or_colour, rgb);
    const GLuint t = new_texture();
    if (texture_storage) {
        count(Feature::TextureStorage);
    }
    // Compressed only where a level 0 has whole blocks to save (a 1x1 constant stays as it is).
    // The sRGB S3TC formats are EXT_texture_sRGB's (not GL 2.1's): without it, uncompressed.
    const bool s3tc_srgb = !srgb || active->extensions.has("GL_EXT_texture_sRGB");
    const Packing packing =
        compress && s3tc_srgb && img.width >= 4 && img.height >= 4 ? Packing::S3tc : Packing::None;
    if (packing == Packing::S3tc) {
        count(Feature::TextureCompressionS3tc);
    }
    if (srgb) {
        count(Feature::TextureSrgb);
    }
    upload_level(texture_storage, 0, img, packing, srgb);
    std::size_t bytes = level_bytes(img, packing);
    Image8 level;
    const Image8* above = &img;
    for (int i = 1; above->width > 1 || above->height > 1; ++i) {
        level = color_mip_next(*above);
        upload_level(texture_storage, i, level, packing, srgb);
        bytes += level_bytes(level, packing);
        above = &level;
    }
    held_texture(t, bytes);
    apply_sampling(sampling, img.width > 1 || img.height > 1);
    return t;
}

GLuint TierContext::upload_normal_map(const Image8& img, const TextureMapping& sampling, bool rg) {
    // Mips of a normal map are renormalized averages, not averaged texels (texture_math.hpp), made
    // and handed over a band at a time: level 0's renormalized copy and level 1's normals (12.6 MB
    // each at 2048^2) are never held whole.
    Image8 rgb;
    const Image8& src = at_least_rgb(img, rgb);
    const GLuint t = new_texture();
    if (texture_storage) {
        count(Feature::TextureStorage);
    }
    // RGTC2 from the RGB levels: the driver keeps R and G (x and y), the shader rebuilds z.
    const Packing packing = rg ? Packing::Rgtc2 : Packing::None;
    if (rg) {
        count(Feature::TextureCompressionRgtc);
    }
    for (int level = 0, w = src.width, h = src.height;; ++level) {
        allocate_level(texture_storage, level, w, h, 3, packing);
        if (w == 1 && h == 1) {
            break;
        }
        w = std::max(1, w / 2), h = std::max(1, h / 2);
    }
    std::size_t bytes = 0;
    stream_normal_mip_chain(src, kBandRows, [&](const NormalBand& b) {
        upload_rows(b.level, b.y, b.width, b.rows, 3, b.rgb);
        if (b.y == 0) {
            bytes += level_bytes(b.width, b.height, 3, packing);
        }
    });
    apply_sampling(sampling, src.width > 1 || src.height > 1);
    held_texture(t, bytes);
    return t;
}

void TierContext::held_texture(GLuint t, std::size_t bytes) {
    texture_sizes_[t] = bytes;
    texture_bytes_ += bytes;
}

void TierContext::delete_texture(GLuint& t) {
    if (!t) {
        return;
    }
    if (auto it = texture_sizes_.find(t); it != texture_sizes_.end()) {
        texture_bytes_ -= it->second;
        texture_sizes_.erase(it);
    }
    glDeleteTextures(1, &t);
    t = 0;
}

GLuint TierContext::color_texture(GLuint& slot, const MapImage& img, const TextureMapping& sampling,
                                  bool srgb) {
    if (!slot && img) {
        slot = upload_color_texture(*img, sampling, srgb);
        uploaded(img);
    }
    return slot;
}

void TierContext::uploaded(const MapImage& img, bool after_item) {
    if (!img.source()) {
        return;
    }
    if (std::string why = img.error(); !why.empty()) {
        failed_decodes_.emplace_back(img.id(), std::move(why));
    }
    if (!release_images) {
        return;
    }
    if (after_item) {
        uploaded_.push_back(img);
        return;
    }
    // Only a release that dropped pixels gives the heap anything to return (a map the ambient bake
    // decoded for itself was never held by its map).
    if (img.release() && return_heap) {
        return_freed_heap();
        stats->heap_returns += 1;
    }
}

namespace {

// Times a bake into the frame's stats.
template <class F>
auto timed_bake(FrameStats& stats, F&& bake) {
    const auto t0 = std::chrono::steady_clock::now();
    auto img = bake();
    stats.bakes += 1;
    stats.bake_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return img;
}

}  // namespace

GLuint TierContext::ambient_map(MaterialGl& m, const MaterialDesc& d, glm::vec3 ambient) {
    if (!has_ambient_bake(d, ambient)) {
        return 0;
    }
    if (m.ambient_tex && m.ambient_of == ambient) {
        return m.ambient_tex;
    }
    delete_texture(m.ambient_tex);
    const auto img =
        timed_bake(*stats, [&] { return bake_ambient_emissive(d, ambient, release_images); });
    // What the bake read goes before the bake's upload (the tiers read occlusion and emissive for
    // it alone); kd once its own texture is up, else after the item, whose lit pass uploads it.
    uploaded(d.occlusion_texture);
    uploaded(d.emissive_texture);
    uploaded(d.diffuse_texture, !m.diffuse_tex);
    m.ambient_tex = upload_color_texture(*img, ambient_emissive_mapping(d), srgb_maps(d));
    m.ambient_of = ambient;
    return m.ambient_tex;
}

GLuint TierContext::environment_map(MaterialGl& m, const MaterialDesc& d) {
    if (m.environment_tex) {
        return m.environment_tex;
    }
    MaterialDesc kd_ao = d;
    kd_ao.emissive = glm::vec3(0.0f);
    kd_ao.emissive_texture = {};
    const auto img =
        timed_bake(*stats, [&] { return bake_ambient_emissive(kd_ao, glm::vec3(1.0f), false); });
    uploaded(d.occlusion_texture);
    uploaded(d.diffuse_texture, !m.diffuse_tex);
    if (!img) {
        return 0;  // kd is black
    }
    m.environment_tex =
        upload_color_texture(*img, ambient_emissive_mapping(d, false), srgb_maps(d));
    return m.environment_tex;
}

void TierContext::fixed_function_colour_notes(const MaterialDesc& d) {
    if (shader_encodes) {
        note(
            "the framebuffer is not sRGB-capable: dot3 and gouraud draw linear light without the "
            "sRGB encoding the frame asks for (darker mid-tones; perpixel encodes in its shader)");
    }
    if (d.color_encoding == ColorEncoding::Srgb && !srgb_textures) {
        note(active->missing_reason(Feature::TextureSrgb) +
             ": dot3 and gouraud light with the encoded bytes of sRGB colour maps");
    }
}

GLuint TierContext::ao_factor_map(MaterialGl& m, const MaterialDesc& d) {
    if (!m.ao_factor_tex && d.occlusion_texture) {
        const auto img = occlusion_factor_map(d);
        uploaded(d.occlusion_texture);
        if (img) {
            m.ao_factor_tex = upload_color_texture(*img, d.occlusion_uv);
        }
    }
    return m.ao_factor_tex;
}

glm::vec3 TierContext::mean_specular(MaterialGl& m, const MaterialDesc& d) {
    if (!d.specular_texture) {
        return glm::vec3(1.0f);
    }
    if (!m.mean_specular) {
        const std::shared_ptr<const Image8> img =
            d.specular_texture.pixels();  // held through the release below
        uploaded(d.specular_texture);
        glm::dvec3 sum(0.0);
        const std::size_t n = std::size_t(img->width) * std::size_t(img->height);
        const int c = img->channels;
        const ColorEncoding e = d.color_encoding;  // the mean of the linear values
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint8_t* p = img->pixels.data() + i * std::size_t(c);
            sum += glm::dvec3(linear_of(p[0], e), linear_of(p[std::min(1, c - 1)], e),
                              linear_of(p[std::min(2, c - 1)], e));
        }
        m.mean_specular = glm::vec3(sum / double(std::max<std::size_t>(n, 1)));
    }
    return *m.mean_specular;
}

GLuint TierContext::diffuse_texture(MaterialGl& m, const MaterialDesc& d, bool baked_from) {
    if (!m.diffuse_tex && d.diffuse_texture) {
        m.diffuse_tex = upload_color_texture(*d.diffuse_texture, d.diffuse_uv, srgb_maps(d));
        uploaded(d.diffuse_texture, baked_from);
    }
    return m.diffuse_tex;
}

GLuint TierContext::normal_texture(MaterialGl& m, const MaterialDesc& d, bool rg) {
    if (m.normal_tex && m.normal_rg != rg) {
        delete_texture(m.normal_tex);  // a tier change, or compression switched
    }
    if (!m.normal_tex && d.normal_map) {
        m.normal_tex = upload_normal_map(*d.normal_map, d.normal_uv, rg);
        m.normal_rg = rg;
        uploaded(d.normal_map);
    }
    return m.normal_tex;
}

void combine_rgb(TierContext& ctx, GLenum mode, GLenum src0, GLenum src1, bool dot3,
                 GLenum operand1) {
    ctx.count(Feature::TextureEnvCombine);
    if (dot3) {
        ctx.count(Feature::TextureEnvDot3);
    }
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GLint(mode));
    glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_RGB, GLint(src0));
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB, GL_SRC_COLOR);
    glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE1_RGB, GLint(src1));
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_RGB, GLint(operand1));
    glTexEnvi(GL_TEXTURE_ENV, GL_RGB_SCALE, 1);
}

void combine_alpha(TierContext& ctx, GLenum mode, GLenum src0, GLenum src1) {
    ctx.count(Feature::TextureEnvCombine);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GLint(mode));
    glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_ALPHA, GLint(src0));
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_ALPHA, GL_SRC_ALPHA);
    glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE1_ALPHA, GLint(src1));
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_ALPHA, GL_SRC_ALPHA);
    glTexEnvi(GL_TEXTURE_ENV, GL_ALPHA_SCALE, 1);
}

}  // namespace tangent
