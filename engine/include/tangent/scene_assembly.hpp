#pragma once
// Scene assembly, above io and gl (part of Tangent::engine, not of Tangent::io): a loaded glTF's
// meshes and materials go into a Renderer, its nodes into a Scene. io returns CPU data only and
// never includes the renderer; this is the one place the two meet.
#include <tangent/frame.hpp>
#include <tangent/frame_prep.hpp>
#include <tangent/scene.hpp>

#include <vector>

namespace tangent {

class Renderer;
class MaterialLibrary;
struct GltfScene;

struct GltfInstance {
    std::vector<NodeHandle> nodes;  // per GltfScene::nodes
    std::vector<MaterialHandle> materials;
    MaterialHandle default_material;
    std::vector<MeshHandle> meshes;  // per GltfScene::primitives
    bool has_camera = false;
    bool has_light = false;
    Aabb bounds;  // world bounds of every mesh, after scene.update()
};
// Adds the scene's meshes and materials to `renderer` and its nodes to `scene` (updated).
GltfInstance instantiate_gltf(const GltfScene& gltf, Renderer& renderer, Scene& scene);

// Poses the instance as animation `index` of `gltf` has it at `seconds` (clamped to its keys):
// Scene::set_trs on the nodes it animates, nothing else, so only their items (and (node, light)
// pairs) are redone next frame. An index out of range is an error naming it.
Status animate_gltf(const GltfScene& gltf, const GltfInstance& instance, Scene& scene,
                    std::size_t index, double seconds);

// The level change: destroys the instance's nodes, then removes its meshes and materials from the
// renderer (GL objects released at once) and, with `files`, their material-file bindings, leaving
// `instance` empty. Everything else the renderer holds stays: the mask, other materials and their
// forced tiers. Handles already stale (a node the host destroyed itself) are skipped; the first
// other error is returned after the rest are removed.
Status remove_gltf(GltfInstance& instance, Renderer& renderer, Scene& scene,
                   MaterialLibrary* files = nullptr);

}  // namespace tangent
