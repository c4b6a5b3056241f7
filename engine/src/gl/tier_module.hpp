#pragma once
// A tier is a module (DESIGN §3): one file each (gouraud.cpp, dot3.cpp, perpixel.cpp) behind this
// interface. The renderer holds the three in an array indexed by Tier and never branches on a tier
// elsewhere: what a tier needs the frame preparer to compute, how it draws an item, which GL
// objects it holds and how it frees them, and what it reports (the dot3 exponent) all live in its
// file. Adding a material feature touches each tier's file once.
#include "gl_state.hpp"
#include "mesh_buffers.hpp"

#include <tangent/frame_prep.hpp>
#include <tangent/renderer.hpp>

#include <epoxy/gl.h>

#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace tangent {

// GL objects of one material that every tier sampling its textures shares.
struct MaterialGl {
    GLuint diffuse_tex = 0;
    GLuint normal_tex = 0;
    bool normal_rg = false;    // normal_tex holds x and y alone (RGTC2: perpixel, compressed)
    GLuint specular_tex = 0;   // MaterialDesc::specular_texture (alpha: roughness)
    GLuint occlusion_tex = 0;  // MaterialDesc::occlusion_texture
    GLuint emissive_tex = 0;   // MaterialDesc::emissive_texture
    // The fixed-function tiers' bake (tangent/pbr.hpp), made on first use after a load or edit:
    GLuint ambient_tex = 0;      // ka kd ao + emissive, for `ambient_of`
    GLuint environment_tex = 0;  // kd ao, the environment's diffuse pass (environment_passes.hpp)
    GLuint ao_factor_tex = 0;    // occlusion_factor_map: an occlusion map drawn apart (pbr.hpp)
    glm::vec3 ambient_of{-1.0f};
    std::optional<glm::vec3> mean_specular;  // of specular_texture (gouraud's one ks)
    std::string last_note;  // the tier's per-material line last said (the dot3 exponent)
};

// The frame's environment as the tiers draw it (FrameDesc::environment, once prepared): its
// reflection chain as one cube map (level k its mip k), its SH irradiance times the frame's
// intensity, and the rotation of world directions into the environment's frame.
struct FrameEnvironment {
    GLuint texture = 0;
    std::array<glm::vec3, 9> sh{};
    float intensity = 1.0f;
    float last_level = 0.0f;
    float size = 1.0f;  // level 0's faces, texels wide
    glm::mat3 from_world{1.0f};
};

// What the renderer lends the tiers: the active capabilities, its description, counted entry
// points, the log, texture uploads and the GL state helper.
class TierContext {
  public:
    // This frame's environment; null where the frame names none (or none is prepared yet).
    const FrameEnvironment* environment = nullptr;
    const Capabilities* active = nullptr;
    const RendererDesc* desc = nullptr;
    FrameStats* stats = nullptr;
    GlState state;
    // Set by a tier that used destination alpha as scratch this frame (dot3): the renderer puts
    // the viewport's alpha back to 1 at the end of the frame.
    bool alpha_scratch = false;

    // Counted GL entry points: every call that needs a feature goes through one of these.
    void count(Feature f) { ++stats->feature_calls.calls[static_cast<std::size_t>(f)]; }
    void active_texture(int unit);
    void client_active_texture(int unit);

    // Vertex data (mesh_buffers.hpp). Static data in buffers when `buffers`; the bindings are
    // tracked so a pass binds only what differs. begin_frame() says what is bound when the frame
    // starts: 0 after HostState::neutral(), else unknown (the first bind is sent).
    bool buffers = false;
    bool instancing = false;       // Feature::Instancing and RendererDesc::instance_runs
    bool texture_storage = false;  // Feature::TextureStorage: textures allocated once, immutable
    // RendererDesc::compress_textures and Feature::TextureCompressionS3tc: colour maps as S3TC.
    bool compress = false;
    // RendererDesc::compress_textures and Feature::TextureCompressionRgtc: a tier that rebuilds z
    // (perpixel) may have its normal maps as RGTC2.
    bool compress_normals = false;
    std::uint64_t frame = 0;  // the renderer's frame counter
    void begin_buffers(bool known_zero, bool driver_has_buffers);
    void bind_array_buffer(GLuint b);
    void bind_element_buffer(GLuint b);
    // Core profiles: the element buffer binding belongs to the vertex array object bound.
    void bind_vertex_array(GLuint vao);
    void forget_buffer(GLuint b);  // about to be deleted: a binding of it is no longer known
    // glDrawElements of the mesh's triangles, counted: one draw call, and `client_bytes` (what the
    // draw copies from client memory: MeshArrays::client_bytes plus any client array of the pass).
    void draw_triangles(const MeshArrays& a, std::size_t client_bytes);
    void draw_instanced(const MeshArrays& a, GLsizei instances, std::size_t client_bytes);

    // Says a line once. The set of lines said is bounded (kMaxLogged): past it, it starts over.
    void note(const std::string& line);
    // Says a line when it differs from `last` (per-material notes that change with live edits).
    void note_changed(const std::string& line, std::string& last);
    std::vector<std::string> take_log();
    // The host's logger (RendererDesc::log): lines go there instead of the queue.
    std::function<void(std::string_view)> sink;

    // Uploads with the mapping's sampler (wrap and filters) set on the texture object. `srgb`: an
    // sRGB texture (its RGB decoded when sampled; srgb_maps).
    GLuint upload_color_texture(const Image8& img, const TextureMapping& sampling = {},
                                bool srgb = false);
    GLuint upload_normal_map(const Image8& img, const TextureMapping& sampling = {},
                             bool rg = false);
    // Deletes a texture made by the uploads above (or any, 0 ignored) and zeroes the name.
    void delete_texture(GLuint& t);
    // Counts a texture made elsewhere (dot3's cube map) in texture_bytes until delete_texture.
    void held_texture(GLuint t, std::size_t bytes);
    // Texel bytes the textures made above hold, all levels, as handed to GL (FrameStats).
    std::size_t texture_bytes() const { return texture_bytes_; }
    // The material's textures, uploaded on first use (Renderer::update_material drops one whose
    // image or mapping changed); 0 when the material has none. The fixed-function tiers' diffuse
    // map is the diffuse texture itself: ao weights only ambient_map's bake, as in the reference.
    // `baked_from`: the tier's ambient bake (ambient_map) may read the diffuse map too, so its
    // release waits for the item's end.
    GLuint diffuse_texture(MaterialGl& m, const MaterialDesc& d, bool baked_from = true);
    // The material's normal map, uploaded on first use; `rg`: as RGTC2, x and y alone (a texture
    // of the other kind is made again).
    GLuint normal_texture(MaterialGl& m, const MaterialDesc& d, bool rg = false);
    // A colour texture kept in `slot`, uploaded on first use.
    GLuint color_texture(GLuint& slot, const MapImage& img, const TextureMapping& sampling,
                         bool srgb = false);
    // Feature::TextureSrgb: an sRGB material's colour maps (MaterialDesc::color_encoding) and its
    // bakes go up as sRGB textures, decoded by GL as they are sampled (filtered in linear light).
    // Without it perpixel decodes them in its shader and the fixed-function tiers light with the
    // bytes (said once).
    bool srgb_textures = false;
    bool srgb_maps(const MaterialDesc& d) const {
        return srgb_textures && d.color_encoding == ColorEncoding::Srgb;
    }
    // The frame's output is sRGB (FrameDesc::output) and GL does not encode it (no sRGB-capable
    // framebuffer, or no Feature::FramebufferSrgb): perpixel encodes in its shader, the
    // fixed-function tiers cannot (their passes add up in the framebuffer) and draw unencoded.
    bool shader_encodes = false;
    // A fixed-function tier's lines, once each, for what of the colour encodings it cannot draw
    // for `d` this frame (the two cases above).
    void fixed_function_colour_notes(const MaterialDesc& d);
    // A map read for an upload (or a bake): released (RendererDesc::release_uploaded_images), so
    // that the CPU copy of what GL holds goes and a later read decodes it again from its source;
    // at once, or where the item may read it again (the diffuse map, which the fixed-function
    // tiers' ambient bake reads too, and the bake's inputs) after the item is drawn. So a scene's
    // first frame holds at most one item's diffuse map decoded beside GL's copies, not every map.
    void uploaded(const MapImage& img, bool after_item = false);
    bool release_images = true;  // RendererDesc::release_uploaded_images
    bool return_heap = false;    // RendererDesc::return_heap_after_uploads
    std::vector<MapImage> take_uploaded() { return std::exchange(uploaded_, {}); }
    // The maps among those uploaded whose source failed to decode (MapImage::id, error()): they
    // were drawn with the missing-texture checker; the renderer says so, naming the material.
    std::vector<std::pair<const void*, std::string>> take_failed_decodes() {
        return std::exchange(failed_decodes_, {});
    }
    // The ambient-and-emissive pass's map for the frame's ambient, rebaked when it changes; 0
    // when the material has neither term. Read through ambient_emissive_mapping (tangent/pbr.hpp).
    GLuint ambient_map(MaterialGl& m, const MaterialDesc& d, glm::vec3 ambient);
    // kd x ao baked (bake_ambient_emissive of the material without emissive, under a white
    // ambient): the fixed-function tiers' environment diffuse pass for a material with an
    // occlusion map. Read through ambient_emissive_mapping.
    GLuint environment_map(MaterialGl& m, const MaterialDesc& d);
    // The occlusion map as a factor (occlusion_factor_map), uploaded on first use; 0 without one.
    // Read through d.occlusion_uv.
    GLuint ao_factor_map(MaterialGl& m, const MaterialDesc& d);
    // The emissive map, uploaded on first use (the slot perpixel reads too); 0 without one.
    GLuint emissive_map(MaterialGl& m, const MaterialDesc& d) {
        return d.emissive_texture
                   ? color_texture(m.emissive_tex, d.emissive_texture, d.emissive_uv, srgb_maps(d))
                   : 0;
    }
    // The mean RGB of the material's specular map (white without one), worked out once and kept
    // in m.mean_specular: the one ks of gouraud's highlights and of the environment's reflection.
    glm::vec3 mean_specular(MaterialGl& m, const MaterialDesc& d);

    // Fixed function: the active unit `unit`'s texture matrix set to the mapping's transform
    // (identity for null), sent only when it differs from what the unit has; the matrix mode is
    // GL_MODELVIEW after it. reset_texture_matrices puts every unit changed back to identity (each
    // fixed-function item's draw ends with it, so the cube-map units and the host see identity).
    void texture_matrix(int unit, const TextureMapping* t);
    void reset_texture_matrices();
    // Unit `unit`'s texture matrix scales (s, t, r) by `s` (dot3's back faces read -L).
    void texture_matrix_scale(int unit, float s);
    // A pass's 2D texture on fixed-function unit `unit` (made first: an upload binds on the active
    // unit), GL_MODULATE, read through `map` (its coordinate set of `a` and its transform; no
    // coordinates where the mesh has none). Leaves `unit` active for the caller's combiner set-up.
    void texture_unit_on(int unit, GLuint tex, const MeshArrays& a, const TextureMapping& map);
    // The unit off again (target, coordinates, GL_MODULATE, identity matrices); unit 0 active.
    void texture_unit_off(int unit, const MeshArrays& a);
    bool mirrored_repeat = false;  // Feature::MirroredRepeat
    bool edge_clamp = true;        // Feature::TextureEdgeClamp

  private:
    void apply_sampling(const TextureMapping& t, bool mipmapped);
    GLint wrap_of(Wrap w);
    std::vector<MapImage> uploaded_;
    std::vector<std::pair<const void*, std::string>> failed_decodes_;
    std::vector<bool> matrix_set_;  // by unit: a non-identity texture matrix is loaded
    std::unordered_map<GLuint, std::size_t> texture_sizes_;
    std::size_t texture_bytes_ = 0;
    static constexpr GLuint kUnknown = ~GLuint(0);
    GLuint array_buffer_ = kUnknown, element_buffer_ = kUnknown, vertex_array_ = kUnknown;
    bool driver_has_buffers_ = false;
    void bind_buffer(GLenum target, GLuint b, GLuint& known);
    void say(const std::string& line);
    static constexpr std::size_t kMaxLogged = 4096;
    std::vector<std::string> log_;
    std::set<std::string> logged_;
};

// One item as a tier draws it, after the renderer's set-up: modelview = view x model, projection,
// GL_VERTEX_ARRAY bound to the mesh's positions (compatibility profiles), depth test on, culling
// as the material asks. `arrays` are the mesh's arrays (buffer offsets or client addresses).
struct TierItem {
    const PreparedItem& item;
    const MeshArrays& arrays;
    const MaterialDesc& desc;
    MaterialGl& gl;
    const FrameDesc& frame;
    glm::dvec3 eye_world;
    bool diffuse = true;  // passes enabled for this item (global and material toggles)
    bool specular = true;
};

struct TierDrawn {
    int passes = 0;
    std::string failure;  // non-empty: the tier cannot draw this material (shader did not build)
};

class TierModule {
  public:
    virtual ~TierModule() = default;
    // What the frame preparer computes for an item this tier draws with these passes; by default
    // nothing per vertex (the item is drawn when any pass is on).
    virtual ItemNeeds needs(bool diffuse, bool specular) const {
        ItemNeeds n;
        n.draw = diffuse || specular;
        return n;
    }
    virtual TierDrawn draw(TierContext& ctx, const TierItem& item) = 0;
    // Whether the tier draws a run of items at once on this driver (draw_run). A run shares
    // material, mesh data, passes and lights, and every frame in it is uniform and not mirrored.
    virtual bool draws_runs(const TierContext&) const { return false; }
    // Draws such a run (at least two items, in drawing order); `passes` is per item.
    virtual TierDrawn draw_run(TierContext&, std::span<const TierItem>) { return {}; }
    // GL objects the tier holds itself (not the materials' textures).
    virtual Renderer::GlObjects held() const = 0;
    // Bytes of vertex data it holds in buffer objects (FrameStats::buffer_bytes).
    virtual std::size_t held_bytes() const { return 0; }
    // Frees them; called when no material uses the tier any more, and by ~Renderer.
    virtual void release(TierContext& ctx) = 0;
    // After each frame: frees per-item data not drawn for `keep_frames` frames (dot3's light
    // vector buffers).
    virtual void end_frame(TierContext&, int /*keep_frames*/) {}
    // Frees per-item data of items that drew this PreparedMesh (a removed mesh).
    virtual void forget_mesh(TierContext&, std::uint64_t /*mesh_id*/) {}
    // Frees what it keeps of the frame preparer's light vectors (the preparer was cleared: a mask
    // change), instead of waiting keep_frames for pairs that no longer exist.
    virtual void forget_vectors(TierContext&) {}
    // Whether the tier samples the material's normal map (else it is freed when the tier is its).
    virtual bool uses_normal_map() const = 0;
    // What the tier approximates for this material on this driver, "" when nothing (dot3: the
    // specular exponent it really draws). The log says it when it changes; the panel shows it.
    virtual std::string note(const TierContext&, const MaterialDesc&) const { return {}; }
};

// The active unit's GL_COMBINE set up in full (ARB_texture_env_combine, counted): RGB as `mode`
// of src0 and src1 (operand1 on src1; `dot3`: a DOT3 mode, counted too) at scale 1, and alpha
// likewise (combine_alpha). Shared by the fixed-function tiers.
void combine_rgb(TierContext& ctx, GLenum mode, GLenum src0, GLenum src1, bool dot3 = false,
                 GLenum operand1 = GL_SRC_COLOR);
void combine_alpha(TierContext& ctx, GLenum mode, GLenum src0, GLenum src1);

// Draws `side(back)` once, or for a double-sided material twice: the front faces (back culled),
// then the back faces (front culled, back = true), culling off again after; the passes drawn.
template <class Side>
int each_side(const MaterialDesc& d, Side&& side) {
    if (!d.double_sided) {
        return side(false);
    }
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    int n = side(false);
    glCullFace(GL_FRONT);
    n += side(true);
    glCullFace(GL_BACK);
    glDisable(GL_CULL_FACE);
    return n;
}

std::unique_ptr<TierModule> make_gouraud_tier();
std::unique_ptr<TierModule> make_dot3_tier();
std::unique_ptr<TierModule> make_perpixel_tier(const Capabilities& active);

}  // namespace tangent
