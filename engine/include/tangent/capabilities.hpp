#pragma once
// What the GL driver can do, as one plain struct. Probed once (tangent/platform.hpp) and kept as
// the *supported* set; a CapabilityMask turns it into the *active* set the engine may use. Nothing
// else in Tangent parses extension strings.
#include <tangent/result.hpp>

#include <array>
#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tangent {

struct GlVersion {
    int major = 0;
    int minor = 0;
    auto operator<=>(const GlVersion&) const = default;
    std::string str() const;  // "4.5"
};

// Parses the leading "major.minor" of a GL_VERSION string such as "4.5 (Compatibility Profile) Mesa
// 22.3.6", "1.2 Mesa 22.3.6" or "2.1 NVIDIA 390.25". OpenGL ES strings ("OpenGL ES 3.2 ...") and
// garbage give nullopt: the tiers need desktop GL.
std::optional<GlVersion> parse_gl_version(std::string_view version_string);
// Parses GL_SHADING_LANGUAGE_VERSION ("4.50", "1.20 NVIDIA via Cg compiler") into 4.50 -> {4, 50}.
std::optional<GlVersion> parse_glsl_version(std::string_view glsl_string);
// Strict "X.Y" as written by a user (flags, environment): digits, one dot, digits, nothing else.
std::optional<GlVersion> parse_version_value(std::string_view text);

// Which desktop-GL profile a context has (what Tangent's own contexts ask for). Compatibility runs
// every tier; core (3.2+, as modern game hosts create) runs perpixel only (DESIGN §2).
enum class GlProfile : std::uint8_t { Compatibility, Core };
// "compat"/"compatibility" or "core"; anything else is an error naming `source`.
Result<GlProfile> parse_gl_profile(std::string_view value, std::string_view source);

// A set of extension names, matched as whole tokens: GL_ARB_texture_cube_map never matches
// GL_ARB_texture_cube_map_array.
class ExtensionSet {
  public:
    ExtensionSet() = default;
    // Splits a space-separated GL_EXTENSIONS string (any run of whitespace separates names).
    static ExtensionSet from_string(std::string_view extensions);
    static ExtensionSet from_list(std::vector<std::string> names);

    bool has(std::string_view name) const;
    void remove(std::string_view name);
    const std::vector<std::string>& names() const { return names_; }  // sorted, unique
    std::size_t size() const { return names_.size(); }

  private:
    std::vector<std::string> names_;
};

// The features the tiers are built from.
enum class Feature : std::uint8_t {
    Multitexture,       // GL_ARB_multitexture, core in 1.3
    TextureCubeMap,     // GL_ARB_texture_cube_map, core in 1.3
    TextureEnvCombine,  // GL_ARB_texture_env_combine, core in 1.3
    TextureEnvDot3,     // GL_ARB_texture_env_dot3, core in 1.3
    Glsl,  // GL 2.0, or GL_ARB_shader_objects + GL_ARB_vertex_shader + GL_ARB_fragment_shader
    TextureEdgeClamp,  // GL_EXT_texture_edge_clamp or GL_SGIS_texture_edge_clamp, core in 1.2
    SeparateSpecular,  // GL_EXT_separate_specular_color, core in 1.2
    TimerQuery,        // GL_ARB_timer_query, core in 3.3 (the renderer's GPU timing)
    // GL_ARB_vertex_buffer_object, core in 1.5: static mesh data and dot3's light vectors live in
    // buffer objects, uploaded once; without it every draw hands GL client arrays.
    VertexBufferObject,
    // GL_ARB_draw_instanced + GL_ARB_instanced_arrays, core in 3.3: perpixel draws a run of items
    // that share mesh, material and lights in one call, their model matrices per instance.
    Instancing,
    // GL_ARB_texture_storage, core in 4.2: a texture's whole mip chain is allocated once, so the
    // driver never holds a level-0 copy beside the chain while it uploads.
    TextureStorage,
    // GL_ARB_texture_mirrored_repeat, core in 1.4: glTF's MIRRORED_REPEAT wrap. Without it the
    // tiers draw REPEAT and say so.
    MirroredRepeat,
    // GL_EXT_texture_compression_s3tc, core in no GL version (BC1-3): where
    // RendererDesc::compress_textures asks for it, colour maps are uploaded as DXT1 (RGB) or DXT5
    // (RGBA) and the driver compresses them, 1/8 and 1/4 of its RGBA copy.
    TextureCompressionS3tc,
    // GL_ARB_texture_compression_rgtc, core in 3.0 (BC4-5): with compress_textures, perpixel's
    // normal maps go up as RGTC2, their x and y (z rebuilt in the shader), 1/4 of the RGBA copy.
    TextureCompressionRgtc,
    // GL_SGIS_texture_lod, core in 1.2: GL_TEXTURE_MIN_LOD / MAX_LOD, the fixed-function tiers'
    // environment reflection at the material's level (without: the level GL picks, said once).
    TextureLod,
    // GL_ARB_shader_texture_lod, core in 3.0: perpixel's GLSL 1.10 shaders read the environment's
    // level with textureCubeLod (without: textureCube's bias on the level GL picks).
    ShaderTextureLod,
    // GL_ARB_seamless_cube_map, core in 3.2: the environment's cube map filtered across face edges
    // while a frame draws it (without: each face clamped at its edges, seams at the blurry levels).
    SeamlessCubeMap,
    // GL_EXT_texture_sRGB, core in 2.1: an sRGB material's colour maps decoded by the texture
    // unit, filtered in linear light (without: perpixel decodes in its shader, the fixed-function
    // tiers light with the encoded bytes, said once).
    TextureSrgb,
    // GL_ARB_framebuffer_sRGB or GL_EXT_framebuffer_sRGB, core in 3.0: a frame with sRGB output
    // (FrameDesc::output) on an sRGB-capable framebuffer is encoded by GL_FRAMEBUFFER_SRGB, its
    // passes blended in linear light (without: perpixel encodes in its shader, the
    // fixed-function tiers draw unencoded, said once).
    FramebufferSrgb,
};
inline constexpr std::size_t kFeatureCount = 19;
std::string_view feature_name(Feature f);  // "multitexture", ...
// The extension names that provide a feature: all of them (the ARB trio for Glsl), or any one
// where feature_any_extension() (edge clamp's EXT and SGIS names). The first is the canonical one.
const std::vector<std::string_view>& feature_extensions(Feature f);
bool feature_any_extension(Feature f);
// The GL version in which the feature became core; {0, 0} for one that is an extension in every
// version (texture_compression_s3tc).
GlVersion feature_core_version(Feature f);

struct Capabilities {
    std::string vendor;
    std::string renderer;
    std::string version_string;       // GL_VERSION as reported
    std::string glsl_version_string;  // GL_SHADING_LANGUAGE_VERSION, empty without GLSL
    GlVersion gl_version;             // {0,0} when the string did not parse
    GlVersion glsl_version;           // {0,0} without GLSL
    ExtensionSet extensions;
    // Fixed-function texture units (GL_MAX_TEXTURE_UNITS); 1 without multitexture.
    int max_texture_units = 1;
    // Destination alpha bits of the framebuffer the probe saw (GL_ALPHA_BITS). The dot3 tier keeps
    // N.L and (N.H)^m there between passes.
    int alpha_bits = 8;
    // A core-profile context (GL_CONTEXT_PROFILE_MASK has the core bit on GL >= 3.2, or GL 3.1
    // without GL_ARB_compatibility): no fixed-function pipeline, no client arrays. Only perpixel
    // runs there (on vertex buffers and a vertex array object). A mask cannot change it.
    bool core_profile = false;

    // Derived by compute_features(); a feature is present when its extension is listed or it is
    // core in gl_version, and not removed by a mask. `why_missing` says why an absent feature is
    // absent.
    std::array<bool, kFeatureCount> features{};
    std::array<std::string, kFeatureCount> why_missing{};

    bool has(Feature f) const { return features[static_cast<std::size_t>(f)]; }
    const std::string& missing_reason(Feature f) const {
        return why_missing[static_cast<std::size_t>(f)];
    }
};

// Builds a Capabilities from the raw driver strings and integer limits, as the probe reads them.
Capabilities capabilities_from_strings(std::string vendor, std::string renderer,
                                       std::string version_string, std::string glsl_version_string,
                                       const ExtensionSet& extensions, int max_texture_units);
// Recomputes `features`/`why_missing` from gl_version and extensions.
void compute_features(Capabilities& caps);

}  // namespace tangent
