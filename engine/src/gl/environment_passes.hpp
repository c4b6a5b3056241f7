#pragma once
// The environment term of the fixed-function tiers (dot3 and gouraud; DESIGN §14), drawn after an
// item's own passes and added to them, the era's way:
//  - diffuse, kd ao E(n): the irradiance per vertex (environment_at_vertices: the SH at the
//    vertex normal, not bumped) as the primary colour, times kd (the diffuse map; with an
//    occlusion map, a kd x ao bake);
//  - reflection, F(ks, n.v) R(r, m): the prefiltered cube map through GL_REFLECTION_MAP texgen on
//    the ARB_texture_cube_map the paper needs, at the material's level (GL_TEXTURE_MIN_LOD =
//    GL_TEXTURE_MAX_LOD, GL 1.2 or SGIS_texture_lod; without them the level GL picks, said once),
//    times Schlick's F per vertex with the material's mean ks (a specular map's mean, as gouraud's
//    highlights; the map's texels do not vary it). Without cube maps: the ambient specular term
//    F E(r) per vertex instead, said once. A material whose ks is under kMinReflectionKs, or whose
//    specular pass is off, gets no reflection pass.
// Occlusion weights the diffuse part only (there is no per-vertex ao to weight the reflection).
// The per-vertex colours are kept per item and made again only where its pose, the eye, the
// environment (or its intensity and rotation) or the material's factors changed
// (FrameStats::environment_vertices counts the vertices made).
#include "tier_module.hpp"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace tangent {

class EnvironmentPasses {
  public:
    // The item's environment passes (0 where the frame has no environment or the item's passes
    // are off), drawn at depth EQUAL over its own, adding; the number drawn. `back`: a
    // double-sided item's back faces (the caller culls the front ones), lit with the normals
    // negated, as perpixel flips them.
    int draw(TierContext& ctx, const TierItem& t, bool back = false);
    // The colours of items that drew this mesh (a removed mesh).
    void forget_mesh(std::uint64_t mesh_id) {
        std::erase_if(items_, [&](const auto& e) { return e.second.key.mesh_key == mesh_id; });
    }
    // Items not drawn for `keep_frames` frames lose their colours.
    void end_frame(std::uint64_t frame, int keep_frames);
    void release() { items_.clear(); }
    std::size_t held_bytes() const;

  private:
    struct Key {
        std::uint64_t mesh_key = 0;
        glm::dmat4 model{1.0};
        glm::dvec3 eye{0.0};
        GLuint texture = 0;
        std::array<glm::vec3, 9> sh{};
        glm::mat3 from_world{1.0f};
        glm::vec3 kd{0.0f}, ks{0.0f};
        float alpha = 1.0f;
        bool ambient_specular = false;
        bool back = false;
        bool scaled = false;  // GL_RGB_SCALE applies (TextureEnvCombine)
        bool operator==(const Key&) const = default;
    };
    struct Colours {
        Key key;
        std::uint64_t last_frame = 0;
        std::vector<glm::vec4> diffuse;  // kd E (x COLOR_0), coverage in alpha
        std::vector<glm::vec4> reflect;  // F(ks) x the intensity, or F E(r); coverage in alpha
    };
    const Colours& colours(TierContext& ctx, const TierItem& t, const Key& key);
    int diffuse_pass(TierContext& ctx, const TierItem& t, const Colours& c);
    int reflection_pass(TierContext& ctx, const TierItem& t, const Colours& c, bool cube);

    std::unordered_map<std::uint64_t, Colours> items_;
};

}  // namespace tangent
