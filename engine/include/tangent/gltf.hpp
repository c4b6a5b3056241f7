#pragma once
// glTF 2.0 scenes (.gltf with embedded or external buffers and images, or .glb) through tinygltf,
// images decoded by OpenImageIO. Bad input is one clear error naming the file and the element;
// what can be replaced by a visible default (a missing image) is, with a warning. A material's
// maps are read from their headers and decoded when first read (MapImage, tangent/map_image.hpp):
// an image whose body does not decode then is its map's fallback, which the renderer says when it
// draws it; only the base colour and metal/rough textures kd and ks are baked from decode here.
//
// Mapping to Blinn-Phong (tangent/material.hpp):
//  - diffuse = baseColorFactor.rgb (x (1 - metallic) for metals), texture = baseColorTexture;
//  - specular: KHR_materials_specular -> specularColorFactor x specularFactor; else
//    KHR_materials_pbrSpecularGlossiness -> specularFactor; else mix(0.04, baseColor, metallic);
//  - m from roughness r (or 1 - glossiness): m = 2 / r^4 - 2 (the Blinn-Phong exponent whose lobe
//    matches a GGX alpha = r^2), clamped to [1, 10000];
//  - normalTexture with its scale, linear; the base colour and emissive textures sRGB
//    (MaterialDesc::color_encoding), decoded by every tier and the reference.
// Spec rules: no NORMAL -> flat normals, TANGENT ignored; no TANGENT -> generated (MikkTSpace
// semantics); nodes with a negative determinant draw with reversed winding (the renderer).
#include <tangent/animation.hpp>
#include <tangent/frame_prep.hpp>
#include <tangent/material.hpp>
#include <tangent/result.hpp>
#include <tangent/scene.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tangent {

struct GltfPrimitive {
    std::shared_ptr<const PreparedMesh> mesh;
    int material = -1;  // index into GltfScene::materials; -1: the default material
};

struct GltfNode {
    std::string name;
    int parent = -1;
    glm::dmat4 local{1.0};
    Trs trs;                  // the node's TRS (identity parts where absent): what animations move
    bool has_matrix = false;  // given as a matrix (glTF animates only TRS nodes)
    std::vector<int> primitives;  // indices into GltfScene::primitives
    std::optional<SceneLight> light;
    std::optional<SceneCamera> camera;
};

struct GltfScene {
    std::string path;
    std::vector<GltfPrimitive> primitives;
    std::vector<MaterialDesc> materials;
    std::vector<GltfNode> nodes;
    // Node animations (tangent/animation.hpp); channel targets index `nodes`. Morph-target
    // ("weights") channels are left out with a warning.
    std::vector<Animation> animations;
    std::vector<std::string> warnings;
    // The file's extensionsUsed, and those of them Tangent ignores (each also a warning naming it
    // and what is lost); supported_gltf_extensions() lists what it implements.
    std::vector<std::string> extensions_used;
    std::vector<std::string> extensions_ignored;
    // What the file counted against GltfBudgets::decoded_bytes (images and accessor uses).
    std::uint64_t decoded_bytes = 0;
};

// A file reads only what belongs to it: by default an external buffer or image whose URI leaves
// the asset's folder (a ".." escape, percent-encoded or not, an absolute path, a file: or other
// scheme, a symlink out) is refused with one error naming the element and the URI, and nothing
// outside is read.
//
// What one file's numbers may make Tangent allocate (a mod, a download: a 60-byte PNG header can
// ask for a 1 GiB decode). A file past any budget is refused with one error naming the element
// that passed it and the budget, before the allocation. Beside these, an image side stays at most
// 16384 and an accessor at most 2^28 elements. The defaults suit a game's own levels; a game that
// loads untrusted content can lower them, one that ships huge levels raise them.
// The glTF extensions the importer implements, in the order the README lists them. A file that
// requires any other is refused naming it; one that uses any other loads with a warning naming it
// and what is lost.
const std::vector<std::string>& supported_gltf_extensions();

struct GltfBudgets {
    // Everything read or decoded from the file: each buffer's byteLength, each image's encoded
    // bytes and its width x height x 4 (RGBA8), whether a material uses it or not, and each use
    // of an accessor (by a primitive's attributes and indices, a morph target, an animation
    // channel, a skin) at 4 bytes a component. Besides, no image may decode to more than 4096
    // times its encoded size (or 64 MiB, where that is more).
    std::uint64_t decoded_bytes = std::uint64_t(1) << 30;
    // Keyframes over all animation channels: each channel's sampler's input and output counts.
    std::uint64_t animation_samples = std::uint64_t(1) << 24;
    std::uint64_t nodes = std::uint64_t(1) << 20;
    // Joints over all skins.
    std::uint64_t skin_joints = std::uint64_t(1) << 16;
    // Elements over every primitive's morph targets (each target's attributes' counts).
    std::uint64_t morph_target_elements = std::uint64_t(1) << 24;
};

struct GltfLoadOptions {
    // Folders besides the asset's own that its URIs may also read (a game's shared textures).
    std::vector<std::string> trusted_roots;
    GltfBudgets budgets;
};

Result<GltfScene> load_gltf(const std::string& path, const GltfLoadOptions& options = {});
// The same from bytes in memory (an asset pack, a download): a .glb when they start with "glTF",
// else glTF JSON. `name` names the input in errors; external buffers and images resolve against
// (and are confined to) `base_dir`.
Result<GltfScene> load_gltf_from_memory(std::span<const std::uint8_t> bytes,
                                        const std::string& name, const std::string& base_dir = ".",
                                        const GltfLoadOptions& options = {});

// Writes `in` to `out` with MikkTSpace-style tangents (glTF convention) on every triangle
// primitive that has NORMAL and TEXCOORD_0 and no TANGENT (all of them with `force`). Where
// mirrored UV seams split vertices, every attribute of the primitive is rewritten for the new
// vertex count. `out` ending in .glb writes a binary glTF, anything else a .gltf with embedded
// buffers (external images are copied beside it). Returns one line per primitive saying what was
// done.
Result<std::vector<std::string>> write_gltf_tangents(const std::string& in, const std::string& out,
                                                     bool force);

}  // namespace tangent

// instantiate_gltf and GltfInstance moved to the scene assembly (Tangent::engine), above io and gl;
// included here so existing code keeps compiling.
#include <tangent/scene_assembly.hpp>
