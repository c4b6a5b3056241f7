#pragma once
// The renderer: meshes and materials in, frames out, each material drawn by the tier the
// capability mask allows (perpixel, dot3 or gouraud). The host owns the context; create the
// renderer while it is current and use it only on that thread.
//
// Tier choice happens when a material is added or changed and whenever the mask changes; the reason
// for each choice is logged once (take_log()). Changing the mask releases what tiers no longer in
// use held (the normalization cube map, shader programs).
#include <tangent/capabilities.hpp>
#include <tangent/debug.hpp>
#include <tangent/environment.hpp>
#include <tangent/frame.hpp>
#include <tangent/frame_prep.hpp>
#include <tangent/light_vectors.hpp>
#include <tangent/mask.hpp>
#include <tangent/material.hpp>
#include <tangent/mesh.hpp>
#include <tangent/mesh_lod.hpp>
#include <tangent/result.hpp>
#include <tangent/tier.hpp>

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace tangent {

struct RendererDesc {
    CapabilityMask mask;
    int cube_map_size = 128;      // normalization cube map face size (dot3)
    int max_specular_passes = 8;  // dot3: alpha passes allowed for the exponent
    // dot3: where the units hold the squarings, the specular colour and map too (8 units, m = 32,
    // no specular map), (N.H)^m stays in the combiners and is added in the same pass, weighted by
    // the self-shadow as source alpha: one specular pass, not an alpha pass and a colour pass.
    // False: always through destination alpha (the paper's way; for side-by-side measurement).
    bool dot3_fused_specular = true;
    // dot3: an item with a specular pass whose triangles are large for its lights and eye (the
    // half vectors at their corners differ by more than 0.2 rad, so a highlight would smear) is
    // drawn from a midpoint-subdivided copy of its mesh, made once per level and kept with the
    // mesh (FrameStats::subdivided_items). False: always the mesh itself (side-by-side
    // measurement).
    bool dot3_subdivide = true;
    bool gpu_timing = true;  // FrameStats::gpu_ms through timer queries where the driver has them
    // Put the host's GL state back after render() (the contract below). False: the state is left
    // as the last pass had it (a host that sets everything itself each frame saves ~100 glGet).
    bool restore_host_state = true;
    // perpixel draws a run of items that share mesh, material and lights as one instanced call
    // where the driver has instancing. nullopt or true: on; false: one draw per item.
    std::optional<bool> instance_runs;
    // Levels of detail (tangent/mesh_lod.hpp), an opt-in: each perpixel item, and each dot3 item
    // whose lights and eye are far (vertex_lighting_allows_lod), draws the coarsest level of its
    // mesh whose geometric error, projected at the item's nearest point, is at most this many
    // pixels. 0 (the default): every item draws its full mesh. The bound is geometric:
    // normals and texture coordinates are re-interpolated across a level's larger faces, so the
    // shading moves by more (README, "Levels of detail", has the measured cost).
    double lod_pixels = 0.0;
    // Texture compression, an opt-in: colour maps (kd, ks, emissive, occlusion and the
    // fixed-function tiers' ambient bake) are uploaded as S3TC DXT1 (RGB) or DXT5 (RGBA), which the
    // driver compresses, where it has texture_compression_s3tc; perpixel's normal maps as RGTC2
    // (x and y; it rebuilds z) where it has texture_compression_rgtc, the fixed-function tiers'
    // stay 8-bit RGB. A 2048^2 map then holds 2.8 or 5.6 MB of the driver's memory, not 22.4;
    // the picture moves by the compression's error (README, "Memory of a heavy asset", has it
    // measured). Without a feature those maps are uploaded as they are (the log says so for S3TC).
    bool compress_textures = false;
    // A material map that has a source (MapImage: the glTF loader's textures, resolve_pbr's kd and
    // ks) is released after the frame that uploaded it, or baked the ambient map from it: GL holds
    // its texels, so the CPU copy goes, and what reads it later (the reference, the panel's
    // accuracy tab, an ambient change's bake, a re-upload after a tier change) decodes it again,
    // once. False: every map stays decoded (a host that reads them itself every frame).
    bool release_uploaded_images = true;
    // For a host that applied apply_llvmpipe_heap_trim (workarounds.hpp), whose kept heap would
    // otherwise hold the freed buffers of a frame's uploads while that frame's draws compile their
    // shaders (llvmpipe compiles at the first draw: LLVM's code paged in, its working memory):
    // after each upload that released its decoded map, the freed heap goes back to the kernel
    // (return_freed_heap; FrameStats::heap_returns counts them). The demo's heavy asset peaked 8 MB
    // lower with it (README, "Memory of a heavy asset"). Off by default: a library does not trim
    // the host's allocator unasked.
    bool return_heap_after_uploads = false;
    // Where the renderer's lines go (tier choices, warnings, the dot3 exponent) as they are said,
    // for the host's own logger. Unset: they queue for take_log().
    std::function<void(std::string_view line)> log;
};

// How the dot3 tier approximates m on this driver: (N.H)^(2^squarings * passes).
struct Dot3Exponent {
    int squarings = 0;  // combiner stages squaring (N.H), one per spare texture unit
    int passes = 1;     // alpha-multiply passes
    double effective() const { return double(1 << squarings) * passes; }
};
Dot3Exponent dot3_exponent(double shininess, int texture_units, int max_passes);
// Whether dot3's specular term fits one pass (RendererDesc::dot3_fused_specular): a single alpha
// pass (ex.passes == 1) whose units 0-1 (N.H), squarings, the specular map (when the material has
// one) and the constant colour fit in `texture_units`. Blended materials keep the two passes (their
// coverage needs a unit more).
bool dot3_specular_fits_one_pass(const Dot3Exponent& ex, int texture_units, bool specular_map,
                                 bool blend);

class Renderer {
  public:
    static Result<std::unique_ptr<Renderer>> create(const Capabilities& supported,
                                                    const RendererDesc& desc = {});
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // Takes a mesh; missing normals are generated (flat), missing or unusable tangents generated
    // (MikkTSpace semantics), imported frames sanitized.
    MeshHandle add_mesh(Mesh mesh);
    // Shares a mesh prepared once (tangent/frame_prep.hpp), e.g. with a Scene.
    MeshHandle add_mesh(std::shared_ptr<const PreparedMesh> mesh);
    // The mesh as drawn (for picking and CPU references); nullptr for a stale handle.
    const PreparedMesh* mesh(MeshHandle h) const;
    // Its levels of detail (tangent/mesh_lod.hpp), built when it was added or when lod_pixels
    // first went above 0 (they cost about 5 us a triangle here); empty before.
    std::span<const MeshLod> mesh_lods(MeshHandle h) const;
    // Removes a mesh: its slot's generation is bumped, so the handle (and every copy of it) is
    // stale from now on; its data is released at once. A stale or invalid handle is an error.
    Status remove_mesh(MeshHandle h);
    MaterialHandle add_material(MaterialDesc material);
    // Removes a material and releases its textures at once (and whatever a tier held only for it,
    // such as the cube map or shader programs). A material is in use while an item of the last
    // frame drew it with a mesh that is still alive: removing it then is an error naming the item
    // (remove the mesh, or render a frame without it, first). Removing twice is an error.
    Status remove_material(MaterialHandle h);
    // Replaces a material (live tweaking); re-picks its tier. An invalid handle is an error.
    Status update_material(MaterialHandle h, MaterialDesc material);
    const MaterialDesc* material(MaterialHandle h) const;
    // Forces one material's tier cap (nullopt: follow the mask).
    Status force_material_tier(MaterialHandle h, std::optional<Tier> tier);
    const TierChoice* material_tier(MaterialHandle h) const;
    // What the material's tier approximates for it on this driver ("" when nothing), e.g. "dot3
    // specular exponent 32 approximated as 16 (3 squarings x 2 passes on 4 units)"; where the term
    // fits one pass (dot3_specular_fits_one_pass) it ends ", in one pass with its colour)".
    std::string material_note(MaterialHandle h) const;
    // The forced tier cap of a material (nullopt: follows the mask).
    std::optional<Tier> material_forced_tier(MaterialHandle h) const;
    // Live materials, in the order they were added (removals close the gaps).
    std::size_t material_count() const;
    MaterialHandle material_at(std::size_t i) const;
    std::size_t mesh_count() const;  // live meshes

    // Environments (tangent/environment.hpp): `cube` is prepared (SH irradiance, the prefiltered
    // reflection chain) on a worker thread, and a frame naming it draws it once that is done (the
    // environment drawn before it until then). Handles go stale on removal, as meshes' do.
    // Drawn by perpixel (the fixed-function tiers do not draw it yet: they say so in the log).
    // No cube, a size outside 1..4096 or a face of the wrong texel count: an error naming it.
    Result<EnvironmentHandle> add_environment(std::shared_ptr<const EnvironmentCube> cube,
                                              std::string name);
    Status remove_environment(EnvironmentHandle h);
    bool has_environment(EnvironmentHandle h) const;  // false for a stale handle
    // The prepared environment, nullptr while it is being prepared or for a stale handle.
    std::shared_ptr<const PreparedEnvironment> environment(EnvironmentHandle h) const;
    // Blocks until `h` is prepared (a headless run that wants its first frame lit).
    void wait_for_environment(EnvironmentHandle h);

    void set_mask(const CapabilityMask& mask);
    // Levels of detail, live (RendererDesc::lod_pixels; the panel's Stats tab): above 0 builds the
    // levels of every mesh that has none yet, once (about 5 us a triangle), and of meshes added
    // later; 0 draws full meshes again and keeps the levels for the next time. Negative or not
    // finite: an error naming the value, and nothing changes.
    Status set_lod_pixels(double pixels);
    // Texture compression, live (RendererDesc::compress_textures; the panel's Stats tab): a change
    // frees every material's textures, which are uploaded again, in the new form, when next drawn
    // (the fixed-function tiers' ambient bake is baked again). Without texture_compression_s3tc
    // the maps stay uncompressed and the log says so.
    void set_compress_textures(bool on);
    const CapabilityMask& mask() const;
    const RendererDesc& desc() const;  // as created, lod_pixels as last set (its mask: mask())
    const Capabilities& supported() const;
    const Capabilities& active() const;

    // Draws one frame into the host's current draw framebuffer.
    //
    // The GL state contract (DESIGN §13). render() *sets*, for its own drawing: the viewport (the
    // frame's, or the whole framebuffer), a scissored clear (FrameDesc::clear), vertex array 0
    // and buffer bindings 0 for client arrays (compatibility) or its own vertex array object and
    // buffers (core), its programs, texture units from 0 up, blend, depth, colour mask, culling
    // and, in compatibility profiles, both matrices and the fixed-function state of its tier.
    // It *restores* on return (RendererDesc::restore_host_state, on by default): the vertex array,
    // array and element buffer bindings, the generic attribute and client arrays that were
    // enabled, the program, the active (and client active) texture unit, the 2D and cube map
    // binding and enables of every unit it may use, the enables of blend, depth test, cull face,
    // scissor test, stencil test, polygon offset fill, alpha to coverage and (compatibility)
    // lighting, lights 0-7, normalize, rescale normal, alpha test, fog and colour material; the
    // blend functions, depth function and mask, colour mask, cull face mode, front face,
    // viewport, scissor box, clear colour, GL_UNPACK_ALIGNMENT and (compatibility) the matrix
    // mode, projection and modelview matrices, the texture matrix of every unit it may use (set
    // to identity while it draws; the fixed-function tiers load texture transforms there), the
    // texture coordinate generation enables of every such unit and unit 0's S, T and R modes (off
    // while it draws; the environment's reflection pass uses GL_REFLECTION_MAP), seamless cube-map
    // filtering (on while a frame draws an environment, where the driver has it),
    // GL_FRAMEBUFFER_SRGB (on while a frame with sRGB output draws into an sRGB-capable
    // framebuffer, off otherwise), the current colour and the shade model. It *reads*, each frame,
    // of the draw framebuffer: whether that framebuffer is sRGB-capable and its alpha bits; where
    // destination alpha comes or goes every material's tier is chosen again (dot3 needs it: in a
    // framebuffer without alpha its materials are drawn by gouraud, saying so). It *leaves*
    // (documented exceptions): the back buffer's alpha at 1 over the viewport (dot3 keeps N.L there
    // between passes and clears it to 1 when done); the depth buffer as drawn; the array pointers
    // of vertex array 0 (a host using client arrays specifies them per draw); texture environments
    // of the units it used at GL_MODULATE; fixed-function light, material and light-model
    // parameters as gouraud set them; texture parameters of its own textures. It never changes the
    // bound framebuffer, the debug callback or any GLFW or ImGui state.
    const FrameStats& render(const FrameDesc& frame);
    // GL objects the renderer holds now, for leak checks.
    struct GlObjects {
        int textures = 0;
        int programs = 0;
        int buffers = 0;        // buffer objects (core profile: the vertex stream)
        int vertex_arrays = 0;  // vertex array objects (core profile)
        int total() const { return textures + programs + buffers + vertex_arrays; }
    };
    GlObjects live_gl_objects() const;
    // (item, light) pairs whose light vectors are kept for reuse (CPU memory, for leak checks).
    std::size_t cached_light_vector_pairs() const;
    const FrameStats& last_stats() const;
    // Tier choices, warnings; each line once. Empty when RendererDesc::log takes them.
    std::vector<std::string> take_log();

  private:
    struct Impl;  // engine/src/gl/renderer_impl.hpp
    explicit Renderer(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace tangent
