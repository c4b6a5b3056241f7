#pragma once
// glTF metal/rough onto the paper's eq. 3 (DESIGN §11): one mapping, shared by every tier and the
// CPU reference. A pixel is
//     emissive + ao ka kd + sum over lights (kd max(N.L, 0) + ks max(N.H, 0)^m) light
// with, per texel: base = baseColorFactor x baseColorTexture; metal = metallicFactor x B and
// rough = roughnessFactor x G of metallicRoughnessTexture; kd = base (1 - metal);
// ks = mix(0.04, base, metal) (or the specular extensions' colour); m = shininess_from_roughness;
// ao = 1 + strength (occlusion - 1); emissive = emissiveFactor x emissiveTexture x strength; ka the
// frame's ambient (FrameDesc::ambient).
#include <tangent/image.hpp>
#include <tangent/material.hpp>

#include <glm/glm.hpp>

namespace tangent {

// The Blinn-Phong exponent whose lobe matches GGX with alpha = r^2: m = 2 / r^4 - 2, clamped to
// [1, 10000] (r^4 <= 2 / 10002 gives 10000; r is clamped to [0, 1], non-finite gives 1).
double shininess_from_roughness(double r);

// Rebuilds m's diffuse, specular, shininess and textures from m.pbr (no-op without it): kd into
// diffuse_texture (diffuse 1), ks into specular_texture's RGB and roughness into its alpha
// (specular 1), per texel (for an sRGB material the base texture decoded, kd and ks encoded), in
// the texture space of the larger of the base and metal/rough textures (the base of equals): the
// maps take its mapping (diffuse_uv, specular_uv) and the other texture is read at the texel
// centres through its own (exact within one tile when the two transforms differ; a texture on
// another texCoord is read as if it shared the lead's: load_gltf warns). Constant inputs give
// constants, no texture. shininess, the one m of the fixed-function tiers, is
// shininess_from_roughness of the mean roughness over the texels. Returns the bytes of kd and ks.
// The kd and ks maps carry a source (MapImage) that bakes them again from the inputs (decoding the
// released ones), so a renderer may release them once uploaded.
// A released texture (a source, no texture: release_pbr_textures) is decoded first and kept in
// m.pbr, so that the next edit bakes without decoding; if it cannot be decoded, the maps baked
// before stay and the inputs count as resolved (the edit is not retried every frame).
// When: Now bakes kd and ks at once (an edit, whose inputs are decoded and stay so); OnFirstRead
// (the glTF loader) sets `shininess` from the inputs' roughness alone and leaves kd and ks to their
// source, of the bake's size, baked as a pair when either is first read (the renderer's upload), so
// that a level's materials do not all hold their bakes between the load and the first frame. The
// maps' pixels are the same either way.
enum class PbrBakeTime { Now, OnFirstRead };
std::size_t resolve_pbr(MaterialDesc& m, PbrBakeTime when = PbrBakeTime::Now);
// Drops the decoded base colour and metal/rough textures of m.pbr (and of m.resolved_from, so the
// material does not read as edited) where each has a source to decode it again: the material then
// holds its baked kd and ks maps and the encoded bytes, not the decoded inputs beside them. Returns
// how many textures were released.
int release_pbr_textures(MaterialDesc& m);

// A surface point's texture coordinates: uv0 (TEXCOORD_0) and uv1 where the mesh has them; and its
// vertex colour (COLOR_0; 1 without), which multiplies kd and the coverage.
struct SurfaceUv {
    glm::dvec2 uv0{0.0}, uv1{0.0};
    bool has0 = false, has1 = false;
    glm::dvec4 color{1.0};
    // The set a mapping names (uv0 where the mesh lacks TEXCOORD_1, as the tiers draw it).
    glm::dvec2 of(const TextureMapping& t) const;
};

// What a material is at one point (each texture through its mapping, level 0; the colour maps
// decoded per MaterialDesc::color_encoding): the reference's view, in linear light.
struct MaterialSample {
    glm::dvec3 kd{0.0}, ks{0.0};
    double m = 0.0;   // the Blinn-Phong exponent
    double ao = 1.0;  // ambient occlusion
    glm::dvec3 emissive{0.0};
};
MaterialSample sample_material(const MaterialDesc& m, const SurfaceUv& at);
// Level 0 of `img` at texture-space coordinates `st` (already transformed), wrapped per axis as GL
// wraps texel indices; bilinear, or the nearest texel. Channels 0..2 (a grey image repeats its
// channel); `alpha` in 0..1. Srgb: each texel's RGB decoded before filtering (as GL filters an
// sRGB texture), alpha linear.
glm::dvec4 sample_at(const Image8& img, glm::dvec2 st, Wrap ws, Wrap wt, bool nearest,
                     ColorEncoding encoding = ColorEncoding::Linear);
// sample_at with REPEAT, bilinear.
glm::dvec4 sample_bilinear(const Image8& img, glm::dvec2 uv);
// `img` read through mapping `t` at mesh coordinates `uv`: transform, wrap, magnification filter.
glm::dvec4 sample_texture(const Image8& img, const TextureMapping& t, glm::dvec2 uv,
                          ColorEncoding encoding = ColorEncoding::Linear);

// The fixed-function tiers' baked map (they cannot sample five textures per pass): the
// ambient-and-emissive pass's, ka kd ao + emissive, clamped to 8 bits (sRGB-encoded for an sRGB
// material, a colour map like its others) (a BLEND material's coverage
// in alpha); null when both terms are black. In the texture space of the largest texture it reads
// (1x1 for constants), the others read through their mappings as resolve_pbr reads them; the tiers
// draw it through ambient_emissive_mapping. ao weights only this term, as in the reference: the
// diffuse passes draw kd itself (folding kd x ao into them darkened direct light too: dot3's
// RMSE on tangent-make-test-assets' crevice was 0.125, now 0.003). `own_emissive`: a released
// emissive map is decoded for the bake alone, not into the map, and the bake is written over that
// decode where it lines up (12.6 MB not held twice at 2048^2): for a caller that would release the
// map after the bake anyway (the renderer with RendererDesc::release_uploaded_images).
std::shared_ptr<const Image8> bake_ambient_emissive(const MaterialDesc& m, glm::vec3 ambient,
                                                    bool own_emissive = false);
// `with_emissive` false: the mapping of the same bake without the emissive (a kd ao bake).
TextureMapping ambient_emissive_mapping(const MaterialDesc& m, bool with_emissive = true);
// Whether the material has an ambient or emissive term under `ambient`.
bool has_ambient_or_emissive(const MaterialDesc& m, glm::vec3 ambient);

// The bake holds the maps of one texture-coordinate set, its lead's: the diffuse map's where there
// is one, else the larger of occlusion and emissive. A map on the other set cannot be baked into
// it (a bake cannot move texels between sets): the fixed-function tiers draw it apart with its own
// set, the occlusion on a texture unit of its own (occlusion_factor_map), the emissive as a pass of
// its own (and with the occlusion apart the emissive too, as ao weights ka kd alone).
// bake_ambient_emissive and ambient_emissive_mapping leave such maps out.
struct AmbientBakeSplit {
    bool occlusion_apart = false;
    bool emissive_apart = false;
};
AmbientBakeSplit ambient_bake_split(const MaterialDesc& m);
// Whether bake_ambient_emissive has a term to bake under `ambient` (the emissive drawn apart is
// not one), and whether the emissive is drawn apart, in a pass of its own.
bool has_ambient_bake(const MaterialDesc& m, glm::vec3 ambient);
bool has_emissive_pass(const MaterialDesc& m);
// The occlusion map as a factor, grey: 1 + strength (R - 1) per texel (null without a map), for
// a tier that multiplies by it on a texture unit.
std::shared_ptr<const Image8> occlusion_factor_map(const MaterialDesc& m);

}  // namespace tangent
