#pragma once
// Materials: what a surface looks like, independent of the tier that draws it.
#include <tangent/image.hpp>
#include <tangent/tier.hpp>

#include <glm/glm.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tangent {

// glTF metal/rough, as authored (DESIGN §11). resolve_pbr (tangent/pbr.hpp) maps it per texel onto
// the paper's model below: the tiers and the reference draw the resolved fields.
// glTF alphaMode. MASK: a pixel is drawn where alpha x the diffuse texture's alpha >= the cutoff
// (an alpha test in every tier, a skipped hit in the reference). BLEND is not built yet: drawn as
// OPAQUE (load_gltf warns).
enum class AlphaMode : std::uint8_t { Opaque, Mask };

struct PbrInputs {
    glm::vec3 base_color{1.0f};                         // baseColorFactor.rgb
    std::shared_ptr<const Image8> base_texture;         // baseColorTexture (RGB)
    float metallic = 1.0f;                              // metallicFactor
    float roughness = 1.0f;                             // roughnessFactor
    std::shared_ptr<const Image8> metal_rough_texture;  // G: roughness, B: metalness
    // KHR_materials_specular or pbrSpecularGlossiness: ks itself instead of mix(0.04, base, metal).
    std::optional<glm::vec3> specular;
    bool operator==(const PbrInputs&) const = default;
};

struct MaterialDesc {
    std::string name = "material";
    glm::vec3 diffuse{0.8f, 0.8f, 0.8f};            // multiplies the diffuse texture
    std::shared_ptr<const Image8> diffuse_texture;  // none: the diffuse colour alone
    glm::vec3 specular{0.0f, 0.0f, 0.0f};           // black: no specular pass at all
    float shininess = 32.0f;                        // Blinn-Phong m (lighting.hpp conventions)
    // Tangent-space normal map, OpenGL convention (green up), 128-centred 8-bit (texture_math.hpp).
    std::shared_ptr<const Image8> normal_map;
    float normal_scale = 1.0f;  // glTF normalTexture.scale: x and y of the decoded normal scaled
    // Per texel specular colour: RGB multiplies `specular`; with roughness_in_specular_alpha its
    // alpha is the glTF roughness, from which perpixel and the reference take m per pixel
    // (shininess_from_roughness); the fixed-function tiers use `shininess` (resolve_pbr's rule).
    std::shared_ptr<const Image8> specular_texture;
    bool roughness_in_specular_alpha = false;
    // Ambient occlusion (red channel): ao = 1 + strength (o - 1) weights the frame's ambient.
    std::shared_ptr<const Image8> occlusion_texture;
    float occlusion_strength = 1.0f;
    glm::vec3 emissive{0.0f};                        // multiplies emissive_texture (may exceed 1)
    std::shared_ptr<const Image8> emissive_texture;  // none: the emissive colour alone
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
    // Per-material pass toggles (the renderer also has global ones). Off: the pass is not drawn and
    // nothing is computed for it.
    bool diffuse_enabled = true;
    bool specular_enabled = true;
};

// What a material uses, for tier choice: specular only with a non-black colour and the toggle on.
MaterialNeeds material_needs(const MaterialDesc& m);

// Replaces unusable parts with visible defaults and says what was replaced, one line each:
// a diffuse texture of the wrong shape becomes a magenta/black checker, a bad normal map becomes
// flat, non-finite colours become magenta, a non-finite or negative shininess becomes 0, a
// non-finite normal scale becomes 1.
std::vector<std::string> sanitize_material(MaterialDesc& m);

// 8x8 magenta/black checker: the visible stand-in for a missing colour texture.
std::shared_ptr<const Image8> missing_texture_checker();
// 1x1 flat normal (128, 128, 255).
std::shared_ptr<const Image8> flat_normal_map();

}  // namespace tangent
