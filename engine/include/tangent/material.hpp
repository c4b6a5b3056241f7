#pragma once
// Materials: what a surface looks like, independent of the tier that draws it.
#include <tangent/color.hpp>
#include <tangent/image.hpp>
#include <tangent/map_image.hpp>
#include <tangent/tier.hpp>

#include <glm/glm.hpp>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tangent {

// glTF metal/rough, as authored (DESIGN §11). resolve_pbr (tangent/pbr.hpp) maps it per texel onto
// the paper's model below: the tiers and the reference draw the resolved fields.
// glTF alphaMode; a pixel's coverage is alpha x the diffuse texture's alpha. MASK: drawn where it
// is >= the cutoff (an alpha test in every tier, a skipped hit in the reference). BLEND: drawn over
// what is behind as coverage x colour + (1 - coverage) x behind, after every other item, blended
// items back to front (by the view depth of their bounds' centres); each writes depth, so its own
// later passes draw at EQUAL (DESIGN §11; README "Alpha").
enum class AlphaMode : std::uint8_t { Opaque, Mask, Blend };

// glTF sampler wrap modes. MirroredRepeat needs GL 1.4 or GL_ARB_texture_mirrored_repeat
// (Feature::MirroredRepeat); without it the tiers draw REPEAT and say so.
enum class Wrap : std::uint8_t { Repeat, ClampToEdge, MirroredRepeat };

// How one texture is read (glTF textureInfo, KHR_texture_transform and the texture's sampler):
// which coordinate set, the affine transform of those coordinates, wrap and filters. Every tier and
// the reference read a texture through its mapping: perpixel with a uniform per map, the
// fixed-function tiers with the unit's texture matrix and coordinate array.
struct TextureMapping {
    int texcoord = 0;  // 0: Mesh::uvs (TEXCOORD_0), 1: Mesh::uvs1 (TEXCOORD_1)
    // uv' = T(offset) R(rotation) S(scale) uv. rotation is in radians, counter-clockwise in uv,
    // which is the image turned clockwise: u' = cos u + sin v, v' = -sin u + cos v (the extension's
    // example, offset (0,1), rotation pi/2, scale 0.5, takes the image's lower-left quadrant).
    glm::vec2 offset{0.0f};
    float rotation = 0.0f;
    glm::vec2 scale{1.0f};
    Wrap wrap_s = Wrap::Repeat, wrap_t = Wrap::Repeat;
    bool nearest_mag = false;  // magFilter NEAREST (default LINEAR)
    bool nearest_min = false;  // minFilter NEAREST or NEAREST_MIPMAP_* (default LINEAR)
    bool mipmaps = true;       // minFilter without MIPMAP: level 0 only
    bool operator==(const TextureMapping&) const = default;
    // Whether the transform is the identity (the sampler may still be anything).
    bool identity() const;
    // Rows of the 2x3 affine matrix: uv' = (dot(rows[0], (u, v, 1)), dot(rows[1], (u, v, 1))).
    std::array<glm::dvec3, 2> rows() const;
    glm::dvec2 apply(glm::dvec2 uv) const;
    // Same transform (offset, rotation, scale and set), whatever the sampler.
    bool same_transform(const TextureMapping& o) const;
};

struct PbrInputs {
    glm::vec3 base_color{1.0f};                         // baseColorFactor.rgb
    std::shared_ptr<const Image8> base_texture;         // baseColorTexture (RGB)
    float metallic = 1.0f;                              // metallicFactor
    float roughness = 1.0f;                             // roughnessFactor
    std::shared_ptr<const Image8> metal_rough_texture;  // G: roughness, B: metalness
    // Where a texture above was released after its bake (release_pbr_textures, tangent/pbr.hpp):
    // what decodes it again. A null texture with a source is a released one, not a constant.
    std::shared_ptr<const ImageSource> base_source, metal_rough_source;
    // KHR_materials_specular or pbrSpecularGlossiness: ks itself instead of mix(0.04, base, metal).
    std::optional<glm::vec3> specular;
    TextureMapping base_uv, metal_rough_uv;  // how each texture is read
    bool operator==(const PbrInputs&) const = default;
};

// Its maps are MapImages (tangent/map_image.hpp): read like shared pointers to an Image8, and where
// they have a source (a glTF file's texture, resolve_pbr's bake) released by the renderer once
// uploaded (RendererDesc::release_uploaded_images) and decoded again when read.
struct MaterialDesc {
    std::string name = "material";
    glm::vec3 diffuse{0.8f, 0.8f, 0.8f};   // multiplies the diffuse texture
    MapImage diffuse_texture;              // none: the diffuse colour alone
    glm::vec3 specular{0.0f, 0.0f, 0.0f};  // black: no specular pass at all
    float shininess = 32.0f;               // Blinn-Phong m (lighting.hpp conventions)
    // Tangent-space normal map, OpenGL convention (green up), 128-centred 8-bit (texture_math.hpp).
    MapImage normal_map;
    float normal_scale = 1.0f;  // glTF normalTexture.scale: x and y of the decoded normal scaled
    // Per texel specular colour: RGB multiplies `specular`; with roughness_in_specular_alpha its
    // alpha is the glTF roughness, from which perpixel and the reference take m per pixel
    // (shininess_from_roughness); the fixed-function tiers use `shininess` (resolve_pbr's rule).
    MapImage specular_texture;
    bool roughness_in_specular_alpha = false;
    // Ambient occlusion (red channel): ao = 1 + strength (o - 1) weights the frame's ambient.
    MapImage occlusion_texture;
    float occlusion_strength = 1.0f;
    glm::vec3 emissive{0.0f};   // multiplies emissive_texture (may exceed 1)
    MapImage emissive_texture;  // none: the emissive colour alone
    // The glTF source of diffuse, specular, shininess and the textures above, kept for edits:
    // resolve_pbr() rebuilds them from it.
    std::optional<PbrInputs> pbr;
    // The inputs resolve_pbr last resolved (set by it): an edit that changed `pbr` without
    // resolving it again differs, and Renderer::update_material resolves it; one that did is not
    // baked twice.
    std::optional<PbrInputs> resolved_from;
    AlphaMode alpha_mode = AlphaMode::Opaque;
    float alpha = 1.0f;         // baseColorFactor.a: multiplies the diffuse texture's alpha
    float alpha_cutoff = 0.5f;  // MASK
    bool double_sided = false;
    // How the colour maps' bytes encode colour: diffuse_texture, specular_texture's RGB and
    // emissive_texture, and pbr's base_texture (glTF: sRGB). The normal, occlusion and
    // metal/rough maps, alpha and every factor are linear. Every tier and the reference light
    // with the decoded values; resolve_pbr's and the tiers' bakes of an sRGB material are sRGB
    // too. Linear (the paper's materials): the bytes are the values.
    ColorEncoding color_encoding = ColorEncoding::Linear;
    // How each texture is read. resolve_pbr's kd and ks maps take the mapping of the texture they
    // were baked in the space of (resolve_pbr).
    TextureMapping diffuse_uv, normal_uv, specular_uv, occlusion_uv, emissive_uv;
    // Per-material pass toggles (the renderer also has global ones). Off: the pass is not drawn and
    // nothing is computed for it.
    bool diffuse_enabled = true;
    bool specular_enabled = true;

    // The five maps: diffuse, normal, specular, occlusion, emissive.
    std::array<MapImage*, 5> maps() {
        return {&diffuse_texture, &normal_map, &specular_texture, &occlusion_texture,
                &emissive_texture};
    }
    std::array<const MapImage*, 5> maps() const {
        return {&diffuse_texture, &normal_map, &specular_texture, &occlusion_texture,
                &emissive_texture};
    }
};

// What a material uses, for tier choice: specular only with a non-black colour and the toggle on.
MaterialNeeds material_needs(const MaterialDesc& m);

// Replaces unusable parts with visible defaults and says what was replaced, one line each:
// a diffuse texture of the wrong shape becomes a magenta/black checker, a bad normal map becomes
// flat, non-finite colours become magenta, a non-finite or negative shininess becomes 0, a
// non-finite normal scale becomes 1.
std::vector<std::string> sanitize_material(MaterialDesc& m);

// A non-finite transform becomes the identity, a texCoord other than 0 or 1 becomes 0; each with a
// line naming `what` in `warnings`.
void sanitize_mapping(TextureMapping& t, const std::string& what,
                      std::vector<std::string>& warnings);

// 8x8 magenta/black checker: the visible stand-in for a missing colour texture.
std::shared_ptr<const Image8> missing_texture_checker();
// 1x1 flat normal (128, 128, 255).
std::shared_ptr<const Image8> flat_normal_map();

}  // namespace tangent
