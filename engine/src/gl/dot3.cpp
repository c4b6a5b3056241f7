// The dot3 tier: the paper's method.
//
// Per light, with N from the normal map on unit 0 and the normalization cube map on unit 1 fed the
// CPU's tangent-space L (or H) as 3-component texture coordinates, GL_DOT3_RGB(A) gives N.L (N.H)
// per pixel. Passes, after one that lays down depth and black:
//  - diffuse, 4+ units (diffuse_one_pass): unit 2 the diffuse texture, unit 3 x the vertex colour
//    (material diffuse x light colour x self-shadow), added with ONE, ONE;
//  - diffuse, 2-3 units (diffuse_two_passes): N.L into destination alpha (DOT3_RGBA), then the
//    textured, coloured surface added with DST_ALPHA, ONE;
//  - specular (specular_passes): N.H into destination alpha, squared on each spare unit
//    (MODULATE(PREVIOUS, PREVIOUS)), multiplied by itself in further alpha passes (ZERO,
//    SRC_ALPHA), then the specular colour added with DST_ALPHA, ONE. The exponent becomes
//    2^squarings x passes (dot3_exponent).
//  - specular in one pass (specular_one_pass), where the squarings, the specular map and the
//    colour fit the units (dot3_specular_fits_one_pass: m = 32 on 8 units): the same product kept
//    in the combiners' RGB and added with SRC_ALPHA, ONE, the self-shadow as the source alpha.
// Self-shadowing: the vertex colour carries clamp(8 Lz / |L|, 0, 1), Lz being the tangent-space
// (geometric-normal) component, so a bump never lights a surface that faces away from the light.
#include "environment_passes.hpp"
#include "tier_module.hpp"

#include <tangent/pbr.hpp>

#include <tangent/lighting.hpp>
#include <tangent/texture_math.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <unordered_map>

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

bool dot3_specular_fits_one_pass(const Dot3Exponent& ex, int texture_units, bool specular_map,
                                 bool blend) {
    return ex.passes == 1 && !blend &&
           2 + ex.squarings + (specular_map ? 1 : 0) + 1 <= texture_units;
}

namespace {

// `operand1`: GL_SRC_ALPHA takes source 1's alpha into all three channels (a coverage weight).
// The GL objects every dot3 material shares, made on first use.
struct Dot3Shared {
    GLuint cube_map = 0;     // normalization cube map
    GLuint white = 0;        // spare units
    GLuint flat_normal = 0;  // materials without a normal map
};

// One (item, light) pair's per-vertex arrays as GL reads them: L, H and the self-shadow factor
// clamp(8 Lz / |L|, 0, 1) as an RGBA byte colour (the same value in all four). In one buffer
// object, written only when the pair's vectors were recomputed (PairVectors::version), or, without
// buffers, in client memory (the shadow colours kept here, L and H in the pair).
// A spot's cone in the item's baked space: the shining axis and spot_scale_offset. The falloff is
// taken per vertex into the pair's colour stream with the self-shadow (dot3 has no per-pixel cone).
struct BakedSpot {
    glm::dvec3 axis{0.0};
    glm::dvec2 scale_offset{0.0};
    const Mesh* mesh = nullptr;  // the item's vertices, in the same baked space
    bool operator==(const BakedSpot&) const = default;
};

struct PairStream {
    GLuint buffer = 0;
    std::uint64_t version = 0;
    std::uint64_t last_frame = 0;
    std::uint64_t mesh_id = 0;
    std::vector<std::uint8_t> shadow;  // client arrays only
    const void* l = nullptr;
    const void* h = nullptr;
    const void* colors = nullptr;
    // Double-sided materials: the back faces' self-shadow, of -Lz (their shading normal is -N).
    const void* colors_back = nullptr;
    bool two_sided = false;
    std::size_t bytes = 0;                                  // held in `buffer`
    std::optional<BakedSpot> spot;                          // the cone the colours were made for
    const std::vector<glm::vec4>* vertex_colors = nullptr;  // the COLOR_0 they were made with
};

class PairStreams {
  public:
    // `colors`: the mesh's COLOR_0 (null without), folded into the colours' RGB. `two_sided`:
    // the back faces' colours too.
    const PairStream& get(TierContext& ctx, const PairVectors& p, std::uint64_t mesh_id,
                          std::size_t nv, const std::optional<BakedSpot>& spot,
                          const std::vector<glm::vec4>* colors, bool two_sided) {
        PairStream& s = streams_[&p];
        s.last_frame = ctx.frame;
        s.mesh_id = mesh_id;
        if (s.version == p.version && s.spot == spot && s.vertex_colors == colors &&
            s.two_sided == two_sided && (s.buffer != 0) == ctx.buffers) {
            return s;
        }
        s.version = p.version;
        s.spot = spot;
        s.vertex_colors = colors;
        s.two_sided = two_sided;
        std::vector<std::uint8_t>& shadow = ctx.buffers ? scratch_ : s.shadow;
        shadow.clear();
        self_shadow(p, nv, shadow, spot, colors, 1.0f);
        if (two_sided) {
            self_shadow(p, nv, shadow, spot, colors, -1.0f);
        }
        if (!ctx.buffers) {
            free(ctx, s);
            s.l = p.l.data();
            s.h = p.has_h ? p.h.data() : nullptr;
            s.colors = s.shadow.data();
            s.colors_back = two_sided ? s.shadow.data() + 4 * nv : nullptr;
            return s;
        }
        s.shadow = {};
        upload(ctx, s, p, shadow);
        return s;
    }
    void evict(TierContext& ctx, int keep_frames, std::optional<std::uint64_t> mesh_id = {}) {
        for (auto it = streams_.begin(); it != streams_.end();) {
            PairStream& s = it->second;
            const bool old = ctx.frame - s.last_frame > std::uint64_t(keep_frames);
            if (!old && (!mesh_id || s.mesh_id != *mesh_id) && (s.buffer != 0) == ctx.buffers) {
                ++it;
                continue;
            }
            free(ctx, s);
            it = streams_.erase(it);
        }
    }
    void release(TierContext& ctx) {
        for (auto& [p, s] : streams_) {
            free(ctx, s);
        }
        streams_.clear();
    }
    int buffers() const { return buffers_; }
    std::size_t bytes() const { return bytes_; }

  private:
    // RGBA = the self-shadow (x the spot's falloff); with COLOR_0, RGB x its colour (the diffuse
    // passes read RGB, the specular colour pass alpha only). Appended to `out`; `side` -1: the
    // back faces', of -Lz.
    static void self_shadow(const PairVectors& p, std::size_t nv, std::vector<std::uint8_t>& out,
                            const std::optional<BakedSpot>& spot,
                            const std::vector<glm::vec4>* colors, float side) {
        const std::size_t first = out.size();
        out.resize(first + 4 * nv);
        for (std::size_t v = 0; v < nv; ++v) {
            const float x = p.l[3 * v], y = p.l[3 * v + 1], z = side * p.l[3 * v + 2];
            const float len = std::sqrt(x * x + y * y + z * z);
            float ss = len > 0.0f ? std::clamp(8.0f * z / len, 0.0f, 1.0f) : 0.0f;
            if (spot && v < spot->mesh->positions.size()) {
                const glm::dvec3 from = glm::dvec3(spot->mesh->positions[v]) - p.light;
                const double d = glm::length(from);
                const double a =
                    d > 0.0 ? std::clamp(glm::dot(from / d, spot->axis) * spot->scale_offset.x +
                                             spot->scale_offset.y,
                                         0.0, 1.0)
                            : 1.0;
                ss *= float(a * a);
            }
            std::uint8_t* o = out.data() + first + 4 * v;
            std::fill_n(o, 4, std::uint8_t(ss * 255.0f + 0.5f));
            if (colors && v < colors->size()) {
                for (int c = 0; c < 3; ++c) {
                    o[c] = std::uint8_t(ss * (*colors)[v][c] * 255.0f + 0.5f);
                }
            }
        }
    }
    void upload(TierContext& ctx, PairStream& s, const PairVectors& p,
                const std::vector<std::uint8_t>& shadow) {
        const std::size_t lb = p.l.size() * sizeof(float);
        const std::size_t hb = p.has_h ? p.h.size() * sizeof(float) : 0;
        const std::size_t total = lb + hb + shadow.size();
        if (!s.buffer) {
            ctx.count(Feature::VertexBufferObject);
            glGenBuffers(1, &s.buffer);
            ++buffers_;
        }
        ctx.bind_array_buffer(s.buffer);
        ctx.count(Feature::VertexBufferObject);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(total), nullptr, GL_DYNAMIC_DRAW);
        glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(lb), p.l.data());
        if (hb) {
            glBufferSubData(GL_ARRAY_BUFFER, GLintptr(lb), GLsizeiptr(hb), p.h.data());
        }
        glBufferSubData(GL_ARRAY_BUFFER, GLintptr(lb + hb), GLsizeiptr(shadow.size()),
                        shadow.data());
        s.l = nullptr;  // offset 0
        s.h = hb ? reinterpret_cast<const void*>(lb) : nullptr;
        s.colors = reinterpret_cast<const void*>(lb + hb);
        s.colors_back =
            s.two_sided ? reinterpret_cast<const void*>(lb + hb + shadow.size() / 2) : nullptr;
        bytes_ += total - s.bytes;
        s.bytes = total;
        ctx.stats->bytes_uploaded += total;
    }
    void free(TierContext& ctx, PairStream& s) {
        if (s.buffer) {
            ctx.count(Feature::VertexBufferObject);
            ctx.forget_buffer(s.buffer);
            glDeleteBuffers(1, &s.buffer);
            s.buffer = 0;
            --buffers_;
            bytes_ -= s.bytes;
            s.bytes = 0;
        }
    }
    // By address: a pair lives in the preparer's node-based maps until forgotten; an address
    // reused by a new pair comes with a new version, so its data is written again.
    std::unordered_map<const PairVectors*, PairStream> streams_;
    std::vector<std::uint8_t> scratch_;  // shadow colours on their way into a buffer
    int buffers_ = 0;
    std::size_t bytes_ = 0;
};

// One item's passes. The first pass lays depth (LESS, writing) and the first that writes colour
// replaces what was there (blend destination factor ZERO); every later pass tests EQUAL and adds.
// So no depth-only pass is drawn, except for an item that no light reaches (drawn black). Colours:
// the material's and the light's as the last unit's constant (GL_TEXTURE_ENV_COLOR), the per-vertex
// self-shadow as the primary colour, so nothing per vertex is computed per pass or per frame.
// Each pass begins (begin_pass), binds the units it needs, and draws; a draw first switches off the
// units an earlier pass left on that this one did not bind, and finish() puts every unit back to
// GL_MODULATE with no target and no coordinates, so no pass undoes another's state by hand.
class Dot3Passes {
  public:
    Dot3Passes(TierContext& ctx, const TierItem& t, const Dot3Shared& shared)
        : ctx_(ctx),
          t_(t),
          a_(t.arrays),
          shared_(shared),
          units_(std::size_t(std::max(2, ctx.active->max_texture_units))) {
        have_uvs_ = a_.uvs != nullptr;
        normal_ = t.desc.normal_map ? ctx.normal_texture(t.gl, t.desc) : shared.flat_normal;
        normal_map_ = t.desc.normal_map ? &t.desc.normal_uv : nullptr;
        // kd (the diffuse texture) and the specular map (tangent/pbr.hpp), each read through its
        // mapping; white (read as it is) without one.
        const bool kd_map = t.desc.diffuse_texture && have_uvs_;
        albedo_ = kd_map ? ctx.diffuse_texture(t.gl, t.desc) : shared.white;
        albedo_map_ = kd_map ? &t.desc.diffuse_uv : nullptr;
        const bool spec_map = t.desc.specular_texture && have_uvs_;
        spec_ = spec_map ? ctx.color_texture(t.gl.specular_tex, t.desc.specular_texture,
                                             t.desc.specular_uv, ctx.srgb_maps(t.desc))
                         : shared.white;
        spec_map_ = spec_map ? &t.desc.specular_uv : nullptr;
        blend_ = t.desc.alpha_mode == AlphaMode::Blend;
        weight_ = blend_ ? std::clamp(t.desc.alpha, 0.0f, 1.0f) : 1.0f;
    }

    // What no light reaches is black, and hides what is behind it.
    int black_pass() {
        begin_pass();
        ctx_.state.no_blend();
        ctx_.state.color_mask(true, true);
        alpha_written_ = true;
        glColor4f(0.0f, 0.0f, 0.0f, 0.0f);
        draw();
        return 1;
    }
    bool drew_colour() const { return rgb_written_; }

    // MASK: the item's coverage first, an alpha-tested pass that lays only depth (alpha x the
    // diffuse texture's alpha >= the cutoff); the colour passes then draw where it is, at EQUAL.
    int coverage_pass() {
        begin_pass();
        const MaterialDesc& d = t_.desc;
        bind_2d(0, albedo_, albedo_map_);
        combine_rgb(ctx_, GL_REPLACE, GL_TEXTURE, GL_TEXTURE);
        alpha(GL_MODULATE, GL_TEXTURE, GL_PRIMARY_COLOR);
        glColor4f(1.0f, 1.0f, 1.0f, d.alpha);
        ctx_.state.no_blend();
        ctx_.state.color_mask(false, false);
        glEnable(GL_ALPHA_TEST);
        glAlphaFunc(GL_GEQUAL, d.alpha_cutoff);
        draw();
        glDisable(GL_ALPHA_TEST);
        return 1;
    }

    // BLEND: what is behind scaled by 1 - coverage (ZERO, ONE_MINUS_SRC_ALPHA; the coverage is
    // the diffuse map's alpha x the material's), laying depth. Every colour pass after it adds
    // coverage x its term, the coverage taken from the source (a texture unit, the constant
    // colour), never from destination alpha: the scratch N.L and (N.H)^m passes write alpha only,
    // so they cannot leak into the blend, and the renderer puts alpha back to 1 after the frame.
    int attenuate_pass() {
        begin_pass();
        bind_2d(0, albedo_, albedo_map_);
        combine_rgb(ctx_, GL_REPLACE, GL_TEXTURE, GL_TEXTURE);
        alpha(GL_MODULATE, GL_TEXTURE, GL_PRIMARY_COLOR);
        glColor4f(1.0f, 1.0f, 1.0f, weight_);
        ctx_.state.blend(GL_ZERO, GL_ONE_MINUS_SRC_ALPHA);
        ctx_.state.color_mask(true, false);
        rgb_written_ = true;
        draw();
        return 1;
    }

    // The ambient and emissive term (ka kd ao + emissive, baked): the item's first colour pass,
    // laying depth and replacing; the lights' passes add to it. BLEND: added by the coverage (the
    // map's alpha x the material's, as the source alpha).
    int ambient_pass(GLuint map) {
        // An occlusion map on another texture-coordinate set than the bake: x it on unit 1
        // (uploaded first: an upload binds on the active unit).
        const GLuint ao =
            ambient_bake_split(t_.desc).occlusion_apart ? ctx_.ao_factor_map(t_.gl, t_.desc) : 0;
        begin_pass();
        const TextureMapping mapping = ambient_emissive_mapping(t_.desc);
        bind_2d(0, map, &mapping);
        // COLOR_0 multiplies the pass (its emissive part too: an approximation, README).
        const bool coloured = a_.colors != nullptr;
        combine_rgb(ctx_, coloured ? GL_MODULATE : GL_REPLACE, GL_TEXTURE, GL_PRIMARY_COLOR);
        if (blend_) {
            alpha(GL_MODULATE, GL_TEXTURE, GL_PRIMARY_COLOR);
            glColor4f(1.0f, 1.0f, 1.0f, weight_);
        }
        if (ao) {
            bind_2d(1, ao, &t_.desc.occlusion_uv);
            combine_rgb(ctx_, GL_MODULATE, GL_PREVIOUS, GL_TEXTURE);
        }
        if (coloured) {
            ctx_.bind_array_buffer(a_.vertex_buffer);
            glEnableClientState(GL_COLOR_ARRAY);
            glColorPointer(4, GL_FLOAT, 0, a_.colors);
            colour_bytes_ = 4 * sizeof(float);
        }
        colour_blend(blend_ ? GL_SRC_ALPHA : GL_ONE);
        draw();
        if (coloured) {
            glDisableClientState(GL_COLOR_ARRAY);
            colour_bytes_ = 0;
        }
        return 1;
    }

    // The emissive apart from the ambient bake (pbr.hpp: a map on the other texture-coordinate
    // set, or any emissive where the occlusion is apart): its own pass, the map (the white one
    // without) x the emissive colour, added (BLEND: by the material's alpha).
    int emissive_pass(GLuint map) {
        begin_pass();
        bind_2d(0, map, &t_.desc.emissive_uv);
        combine_rgb(ctx_, GL_MODULATE, GL_TEXTURE, GL_CONSTANT);
        const glm::vec4 k(t_.desc.emissive, weight_);  // GL clamps it to [0, 1]
        glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, &k.x);
        alpha(GL_REPLACE, GL_CONSTANT, GL_CONSTANT);
        colour_blend(blend_ ? GL_SRC_ALPHA : GL_ONE);
        draw();
        return 1;
    }

    int diffuse_one_pass(const PairStream& s, const LightDesc& l) {
        begin_pass();
        normal_dot(s.l, GL_DOT3_RGB);
        alpha(GL_REPLACE, GL_PREVIOUS, GL_PREVIOUS);
        activate(0);
        alpha(GL_REPLACE, GL_PRIMARY_COLOR, GL_PRIMARY_COLOR);
        bind_2d(2, albedo_, albedo_map_);
        combine_rgb(ctx_, GL_MODULATE, GL_PREVIOUS, GL_TEXTURE);
        alpha(GL_REPLACE, GL_PREVIOUS, GL_PREVIOUS);
        bind_2d(3, shared_.white);
        constant_colour(t_.desc.diffuse, l);
        alpha(GL_REPLACE, GL_PREVIOUS, GL_PREVIOUS);
        shadow_colours(s);
        colour_blend(GL_SRC_ALPHA);  // x self-shadow (the primary alpha)
        draw();
        glDisableClientState(GL_COLOR_ARRAY);
        return 1;
    }

    int diffuse_two_passes(const PairStream& s, const LightDesc& l) {
        begin_pass();
        normal_dot(s.l, GL_DOT3_RGBA);
        ctx_.state.no_blend();
        ctx_.state.color_mask(false, true);
        alpha_written_ = true;
        draw();
        begin_pass();
        bind_2d(0, albedo_, albedo_map_);
        combine_rgb(ctx_, GL_MODULATE, GL_TEXTURE, GL_PRIMARY_COLOR);  // x self-shadow
        bind_2d(1, shared_.white);
        constant_colour(t_.desc.diffuse, l);
        weight_by_coverage(2);
        return 1 + add_colour(s);
    }

    int specular_passes(const PairStream& s, const LightDesc& l, const Dot3Exponent& ex) {
        begin_pass();
        normal_dot(s.h, GL_DOT3_RGBA);
        square(ex.squarings);
        ctx_.state.color_mask(false, true);
        alpha_written_ = true;
        for (int k = 0; k < ex.passes; ++k) {
            if (k == 0) {
                ctx_.state.no_blend();
            } else {
                ctx_.state.blend(GL_ZERO, GL_SRC_ALPHA);  // dst.a *= (N.H)^(2^squarings)
            }
            draw();
        }
        begin_pass();
        bind_2d(0, spec_, spec_map_);
        // ks map x self-shadow (the stream's alpha: its RGB carries COLOR_0 for the diffuse).
        combine_rgb(ctx_, GL_MODULATE, GL_TEXTURE, GL_PRIMARY_COLOR, false, GL_SRC_ALPHA);
        bind_2d(1, shared_.white);
        constant_colour(t_.desc.specular, l);
        weight_by_coverage(2);
        return ex.passes + add_colour(s);
    }

    // (N.H)^(2^squarings) x the ks map x ks x the light's colour, all in the combiners' RGB, the
    // self-shadow (the stream's alpha) as the source alpha: nothing goes through destination alpha.
    int specular_one_pass(const PairStream& s, const LightDesc& l, const Dot3Exponent& ex) {
        begin_pass();
        normal_dot(s.h, GL_DOT3_RGB);
        int u = square(ex.squarings);
        if (spec_map_) {
            bind_2d(u++, spec_, spec_map_);
            combine_rgb(ctx_, GL_MODULATE, GL_PREVIOUS, GL_TEXTURE);
        }
        bind_2d(u, shared_.white);
        constant_colour(t_.desc.specular, l);
        alpha(GL_REPLACE, GL_PRIMARY_COLOR, GL_PRIMARY_COLOR);
        shadow_colours(s);
        colour_blend(GL_SRC_ALPHA);
        draw();
        glDisableClientState(GL_COLOR_ARRAY);
        return 1;
    }
    bool has_spec_map() const { return spec_map_ != nullptr; }
    bool wrote_alpha() const { return alpha_written_; }

    void finish() {
        for (std::size_t u = 0; u < units_.size(); ++u) {
            release(int(u));
        }
        ctx_.reset_texture_matrices();
        ctx_.active_texture(0);
        ctx_.client_active_texture(0);
        glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
    }

  private:
    // Units 0 and 1: the normal map, dotted with the cube map's unit `vectors`.
    void normal_dot(const void* vectors, GLenum dot) {
        bind_2d(0, normal_, normal_map_);
        combine_rgb(ctx_, GL_REPLACE, GL_TEXTURE, GL_TEXTURE);
        bind_cube(1, vectors);
        combine_rgb(ctx_, dot, GL_PREVIOUS, GL_TEXTURE, true);
    }
    // N.H squared `squarings` times, RGB and alpha, on the units after normal_dot's (each with the
    // white texture); the first unit after them.
    int square(int squarings) {
        int u = 2;
        for (; u < 2 + squarings; ++u) {
            bind_2d(u, shared_.white);
            combine_rgb(ctx_, GL_MODULATE, GL_PREVIOUS, GL_PREVIOUS);
            alpha(GL_MODULATE, GL_PREVIOUS, GL_PREVIOUS);
        }
        return u;
    }
    // The active unit's alpha combiner. A unit whose alpha a pass does not set passes the previous
    // alpha on (draw() sets that): the driver keys its programs on every enabled unit's combiners,
    // so alpha left from earlier passes would make a program per history (the soak saw RSS grow
    // without end when the one-pass specular began leaving its own).
    void alpha(GLenum mode, GLenum src0, GLenum src1) {
        combine_alpha(ctx_, mode, src0, src1);
        units_[std::size_t(active_)].alpha_set = true;
    }
    // The active unit multiplies by the constant `c` x the light's colour.
    void constant_colour(glm::vec3 c, const LightDesc& l) {
        combine_rgb(ctx_, GL_MODULATE, GL_PREVIOUS, GL_CONSTANT);
        set_env_colour(c, l);
    }
    // BLEND: x the material's alpha (the coverage's constant part).
    void set_env_colour(glm::vec3 c, const LightDesc& l) {
        const glm::vec4 k(c * l.color * l.intensity * weight_, 1.0f);  // GL clamps it to [0, 1]
        glTexEnvfv(GL_TEXTURE_ENV, GL_TEXTURE_ENV_COLOR, &k.x);
    }
    // BLEND: the colour so far x the diffuse map's alpha on unit `u` (the material's alpha is in
    // the constant colour). Without a unit to spare the texture's alpha is left out (noted).
    void weight_by_coverage(int u) {
        if (!blend_) {
            return;
        }
        if (u >= int(units_.size())) {
            ctx_.note("material '" + t_.desc.name + "': dot3 with " +
                      std::to_string(units_.size()) +
                      " texture units blends by the material's alpha only, not its texture's");
            return;
        }
        bind_2d(u, albedo_, albedo_map_);
        combine_rgb(ctx_, GL_MODULATE, GL_PREVIOUS, GL_TEXTURE, false, GL_SRC_ALPHA);
    }
    // The surface the pass's units make, weighted by destination alpha (N.L, or (N.H)^m).
    int add_colour(const PairStream& s) {
        shadow_colours(s);
        colour_blend(GL_DST_ALPHA);
        draw();
        glDisableClientState(GL_COLOR_ARRAY);
        return 1;
    }
    // The item's first colour pass replaces, the others add.
    void colour_blend(GLenum src) {
        ctx_.state.blend(src, rgb_written_ ? GL_ONE : GL_ZERO);
        ctx_.state.color_mask(true, false);
        rgb_written_ = true;
    }
    void shadow_colours(const PairStream& s) {
        ctx_.bind_array_buffer(s.buffer);
        glEnableClientState(GL_COLOR_ARRAY);
        glColorPointer(4, GL_UNSIGNED_BYTE, 0, back_ ? s.colors_back : s.colors);
        colours_on_ = true;
    }

    // What each fixed-function unit has on: its texture target and whether coordinates flow.
    struct Unit {
        GLenum target = 0;
        bool coords = false;
        bool bound = false;      // by the current pass
        bool alpha_set = false;  // its alpha combiner, by the current pass
    };
    void activate(int u) {
        ctx_.active_texture(u);
        active_ = u;
    }
    void begin_pass() {
        for (Unit& u : units_) {
            u.bound = false;
            u.alpha_set = false;
        }
        colours_on_ = false;
    }
    // Switches a unit's target and coordinates to `target` (0: none), its array to `coords`.
    void set_unit(int u, GLenum target, bool coords) {
        Unit& s = units_[std::size_t(u)];
        activate(u);
        if (s.target != target && s.target != 0) {
            if (s.target == GL_TEXTURE_CUBE_MAP) {
                ctx_.count(Feature::TextureCubeMap);
            }
            glDisable(s.target);
        }
        if (target != 0 && s.target != target) {
            if (target == GL_TEXTURE_CUBE_MAP) {
                ctx_.count(Feature::TextureCubeMap);
            }
            glEnable(target);
        }
        s.target = target;
        ctx_.client_active_texture(u);
        if (coords != s.coords) {
            coords ? glEnableClientState(GL_TEXTURE_COORD_ARRAY)
                   : glDisableClientState(GL_TEXTURE_COORD_ARRAY);
            s.coords = coords;
        }
        s.bound = target != 0;
    }
    // set_unit leaves unit `u` active (and client-active) for what follows.
    void release(int u) {
        if (units_[std::size_t(u)].target != 0 || units_[std::size_t(u)].coords) {
            set_unit(u, 0, false);
            glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
        }
    }
    // Leaves unit `u` active, for the combiner set-up that follows. `map`: how the texture is
    // read (its coordinate set and transform); null: TEXCOORD_0 as it is (the white texture).
    void bind_2d(int u, GLuint tex, const TextureMapping* map = nullptr) {
        set_unit(u, GL_TEXTURE_2D, have_uvs_);
        if (have_uvs_) {
            ctx_.bind_array_buffer(a_.vertex_buffer);
            glTexCoordPointer(2, GL_FLOAT, 0, a_.texcoords(map ? map->texcoord : 0));
        }
        ctx_.texture_matrix(u, map);
        glBindTexture(GL_TEXTURE_2D, tex);
    }
    // The back faces (back_) read -L and -H: N.L of their shading normal -N, as perpixel flips it.
    void bind_cube(int u, const void* vectors) {
        set_unit(u, GL_TEXTURE_CUBE_MAP, true);
        if (back_) {
            ctx_.texture_matrix_scale(u, -1.0f);
        } else {
            ctx_.texture_matrix(u, nullptr);
        }
        ctx_.bind_array_buffer(stream_buffer_);
        glTexCoordPointer(3, GL_FLOAT, 0, vectors);
        ctx_.count(Feature::TextureCubeMap);
        glBindTexture(GL_TEXTURE_CUBE_MAP, shared_.cube_map);
    }
    // Units an earlier pass left on and this one did not bind go off before it draws; the first
    // draw lays depth, the rest test EQUAL.
    void draw() {
        std::size_t client = 0;
        for (std::size_t u = 0; u < units_.size(); ++u) {
            if (!units_[u].bound) {
                release(int(u));
                continue;
            }
            if (!units_[u].alpha_set) {
                activate(int(u));
                alpha(GL_REPLACE, GL_PREVIOUS, GL_PREVIOUS);
            }
            if (units_[u].coords) {
                client += (units_[u].target == GL_TEXTURE_CUBE_MAP ? 3 : 2) * sizeof(float);
            }
        }
        client += colours_on_ ? 4 : colour_bytes_;
        const bool from_client = !a_.in_buffers();
        ctx_.state.depth(lay_depth_ ? GL_LESS : GL_EQUAL, lay_depth_);
        lay_depth_ = false;
        ctx_.draw_triangles(a_, a_.client_bytes(false, false, false) +
                                    (from_client ? client * a_.vertex_count : 0));
    }

  public:
    GLuint stream_buffer_ = 0;  // the pair stream the next passes read (set per pair)
    bool back_ = false;         // drawing a double-sided item's back faces

  private:
    TierContext& ctx_;
    const TierItem& t_;
    const MeshArrays& a_;
    const Dot3Shared& shared_;
    bool have_uvs_ = false;
    bool lay_depth_ = true;
    int active_ = 0;  // the active texture unit
    bool rgb_written_ = false;
    bool alpha_written_ = false;  // some pass used destination alpha (the frame puts it back)
    bool colours_on_ = false;
    std::size_t colour_bytes_ = 0;  // per vertex, of a colour array other than the pair's
    bool blend_ = false;            // AlphaMode::Blend
    float weight_ = 1.0f;           // the material's alpha under BLEND, else 1
    GLuint normal_ = 0, albedo_ = 0, spec_ = 0;
    const TextureMapping* albedo_map_ = nullptr;
    const TextureMapping* normal_map_ = nullptr;
    const TextureMapping* spec_map_ = nullptr;
    std::vector<Unit> units_;
};

class Dot3Tier final : public TierModule {
  public:
    ItemNeeds needs(bool diffuse, bool specular) const override {
        ItemNeeds n;
        n.draw = diffuse || specular;
        n.light_vectors = n.draw;
        n.half_vectors = n.draw && specular;
        return n;
    }

    // A double-sided material's back faces are drawn apart, culled the other way, with the
    // vectors negated (bind_cube) and their own self-shadow: lit as perpixel lights them.
    TierDrawn draw(TierContext& ctx, const TierItem& t) override {
        ensure_shared(ctx, !t.desc.normal_map);
        ctx.fixed_function_colour_notes(t.desc);
        return {each_side(t.desc,
                          [&](bool back) {
                              return draw_side(ctx, t, back) + environment_.draw(ctx, t, back);
                          }),
                {}};
    }

    int draw_side(TierContext& ctx, const TierItem& t, bool back) {
        const int units = ctx.active->max_texture_units;
        const Dot3Exponent ex = dot3_exponent(sanitize_shininess(t.desc.shininess), units,
                                              ctx.desc->max_specular_passes);
        if (t.specular) {
            // Said when it changes, per material (live tweaks would otherwise fill the once-only
            // set).
            ctx.note_changed("material '" + t.desc.name + "': " + note(ctx, t.desc),
                             t.gl.last_note);
        }
        Dot3Passes passes(ctx, t, shared_);
        passes.back_ = back;
        const bool blend = t.desc.alpha_mode == AlphaMode::Blend;
        const bool one_specular_pass =
            ctx.desc->dot3_fused_specular &&
            dot3_specular_fits_one_pass(ex, units, passes.has_spec_map(), blend);
        int n = 0;
        if (t.desc.alpha_mode == AlphaMode::Mask) {
            n += passes.coverage_pass();
        } else if (blend) {
            n += passes.attenuate_pass();
        }
        if (const GLuint ambient = ctx.ambient_map(t.gl, t.desc, t.frame.ambient)) {
            n += passes.ambient_pass(ambient);
        }
        if (has_emissive_pass(t.desc)) {
            const GLuint map = t.desc.emissive_texture ? ctx.emissive_map(t.gl, t.desc) : 0;
            n += passes.emissive_pass(map ? map : shared_.white);
        }
        const std::size_t nv = t.arrays.vertex_count;
        const std::vector<glm::vec4>* colours =
            t.arrays.colors && t.item.mesh->colors.size() == nv ? &t.item.mesh->colors : nullptr;
        for (std::size_t k = 0; k < t.item.lights.size() && k < t.item.vectors.size(); ++k) {
            const LightDesc& light = t.frame.lights[t.item.lights[k]];
            std::optional<BakedSpot> spot;
            if (light.spot) {
                spot = BakedSpot{
                    glm::normalize(world_direction_to_baked(t.item.frame, -light.direction)),
                    spot_scale_offset(*light.spot), t.item.mesh};
            }
            const PairStream& s = streams_.get(ctx, *t.item.vectors[k], t.item.mesh_id, nv, spot,
                                               colours, t.desc.double_sided);
            passes.stream_buffer_ = s.buffer;
            const LightDesc& l = t.frame.lights[t.item.lights[k]];
            if (t.diffuse) {
                // One pass blends by the self-shadow and ignores the colour stream's RGB; BLEND
                // needs that weight for coverage, COLOR_0 that RGB.
                n += units >= 4 && !blend && !colours ? passes.diffuse_one_pass(s, l)
                                                      : passes.diffuse_two_passes(s, l);
            }
            if (t.specular) {
                n += one_specular_pass ? passes.specular_one_pass(s, l, ex)
                                       : passes.specular_passes(s, l, ex);
            }
        }
        if (!passes.drew_colour()) {
            n += passes.black_pass();
        }
        passes.finish();
        if (passes.wrote_alpha()) {
            ctx.alpha_scratch = true;  // N.L or (N.H)^m went through destination alpha
        }
        return n;
    }

    Renderer::GlObjects held() const override {
        Renderer::GlObjects o;
        o.textures =
            (shared_.cube_map ? 1 : 0) + (shared_.white ? 1 : 0) + (shared_.flat_normal ? 1 : 0);
        o.buffers = streams_.buffers();
        return o;
    }
    std::size_t held_bytes() const override { return streams_.bytes() + environment_.held_bytes(); }

    // Streams of pairs not drawn lately go, and all of them when the mask took buffers away.
    void end_frame(TierContext& ctx, int keep_frames) override {
        streams_.evict(ctx, keep_frames);
        environment_.end_frame(ctx.frame, keep_frames);
    }
    void forget_mesh(TierContext& ctx, std::uint64_t mesh_id) override {
        streams_.evict(ctx, std::numeric_limits<int>::max(), mesh_id);
        environment_.forget_mesh(mesh_id);
    }
    void forget_vectors(TierContext& ctx) override { streams_.release(ctx); }

    void release(TierContext& ctx) override {
        streams_.release(ctx);
        environment_.release();
        for (GLuint* t : {&shared_.cube_map, &shared_.white, &shared_.flat_normal}) {
            ctx.delete_texture(*t);
        }
    }

    bool uses_normal_map() const override { return true; }

    std::string note(const TierContext& ctx, const MaterialDesc& d) const override {
        if (!material_needs(d).specular) {
            return {};
        }
        const int units = ctx.active->max_texture_units;
        const Dot3Exponent ex =
            dot3_exponent(sanitize_shininess(d.shininess), units, ctx.desc->max_specular_passes);
        const bool one_pass = ctx.desc->dot3_fused_specular &&
                              dot3_specular_fits_one_pass(ex, units, d.specular_texture != nullptr,
                                                          d.alpha_mode == AlphaMode::Blend);
        return "dot3 specular exponent " + std::to_string(int(std::lround(d.shininess))) +
               " approximated as " + std::to_string(int(ex.effective())) + " (" +
               std::to_string(ex.squarings) + " squarings x " + std::to_string(ex.passes) +
               " passes on " + std::to_string(units) + " units" +
               (one_pass ? ", in one pass with its colour" : "") + ")";
    }

  private:
    void ensure_shared(TierContext& ctx, bool flat_normal) {
        if (!shared_.white) {
            Image8 w;
            w.width = w.height = 1;
            w.channels = 3;
            w.pixels = {255, 255, 255};
            shared_.white = ctx.upload_color_texture(w);
        }
        if (flat_normal && !shared_.flat_normal) {
            shared_.flat_normal = ctx.upload_normal_map(*flat_normal_map());
        }
        if (!shared_.cube_map) {
            shared_.cube_map = make_cube_map(ctx);
        }
    }

    static GLuint make_cube_map(TierContext& ctx) {
        const CubeMap cube =
            make_normalization_cubemap(ctx.desc->cube_map_size, SnormCentre::Centre127_5);
        GLuint id = 0;
        glGenTextures(1, &id);
        ctx.count(Feature::TextureCubeMap);
        glBindTexture(GL_TEXTURE_CUBE_MAP, id);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        for (int f = 0; f < 6; ++f) {
            ctx.count(Feature::TextureCubeMap);
            glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), 0, GL_RGB8, cube.size,
                         cube.size, 0, GL_RGB, GL_UNSIGNED_BYTE, cube.faces[f].pixels.data());
        }
        // CLAMP_TO_EDGE is core in 1.2; before it, GL_CLAMP with linear filtering would blend in
        // the border colour at face edges.
        const GLint wrap = ctx.active->has(Feature::TextureEdgeClamp) ? GL_CLAMP_TO_EDGE : GL_CLAMP;
        ctx.count(Feature::TextureCubeMap);
        glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_S, wrap);
        glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_T, wrap);
        glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_R, wrap);
        glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
        ctx.held_texture(id, 6 * cube.faces[0].pixels.size());
        return id;
    }

    Dot3Shared shared_;
    PairStreams streams_;
    EnvironmentPasses environment_;
};

}  // namespace

std::unique_ptr<TierModule> make_dot3_tier() {
    return std::make_unique<Dot3Tier>();
}

}  // namespace tangent
