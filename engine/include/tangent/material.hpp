#pragma once
// Materials: what a surface looks like, independent of the tier that draws it.
#include <tangent/image.hpp>
#include <tangent/tier.hpp>

#include <glm/glm.hpp>

#include <memory>
#include <string>
#include <vector>

namespace tangent {

struct MaterialDesc {
    std::string name = "material";
    glm::vec3 diffuse{0.8f, 0.8f, 0.8f};            // multiplies the diffuse texture
    std::shared_ptr<const Image8> diffuse_texture;  // none: the diffuse colour alone
    glm::vec3 specular{0.0f, 0.0f, 0.0f};           // black: no specular pass at all
    float shininess = 32.0f;                        // Blinn-Phong m (lighting.hpp conventions)
    // Tangent-space normal map, OpenGL convention (green up), 128-centred 8-bit (texture_math.hpp).
    std::shared_ptr<const Image8> normal_map;
    float normal_scale = 1.0f;  // glTF normalTexture.scale: x and y of the decoded normal scaled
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
