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
    // What GltfInstanceOptions::default_lighting added (invalid where it added nothing): a root
    // node with the key light, kept fixed to the view (Scene::attach_to_view), and the studio
    // environment, which the scene names while the instance lives.
    NodeHandle default_light;
    EnvironmentHandle default_environment;
};

struct GltfInstanceOptions {
    // The default rig, as product viewers light a model: where the file brings no lights, one key
    // light, white and directional, fixed to the view at the upper left (from in front, above and
    // to the left; key_light_intensity of the studio's irradiance, also where the scene lights with
    // an environment of its own); and, where the scene names no
    // environment yet, the built-in studio environment (tangent/environment.hpp), prepared on a
    // worker thread. remove_gltf removes both.
    bool default_lighting = false;
    // With default_lighting: the studio environment too (false: the key light alone, for a host
    // that lights with its own environment or none).
    bool default_environment = true;
    int environment_size = 64;  // the studio's faces, texels wide
    // The scene's frames encoded to sRGB for display (Scene::set_output), as glTF means its
    // colours and every glTF viewer shows them; false leaves the scene's output as it is.
    bool srgb_output = true;
};

// Where the default rig's key light sits in view space (+X right, +Y up, the camera looking along
// -Z): the rotation whose +Z, the direction towards a directional light, points up, left and
// towards the viewer.
glm::dmat4 default_key_light_in_view();

// Adds the scene's meshes and materials to `renderer` and its nodes to `scene` (updated).
GltfInstance instantiate_gltf(const GltfScene& gltf, Renderer& renderer, Scene& scene,
                              const GltfInstanceOptions& options = {});

// Poses the instance as animation `index` of `gltf` has it at `seconds` (clamped to its keys):
// Scene::set_trs on the nodes it animates, nothing else, so only their items (and (node, light)
// pairs) are redone next frame. An index out of range is an error naming it.
Status animate_gltf(const GltfScene& gltf, const GltfInstance& instance, Scene& scene,
                    std::size_t index, double seconds);

// The level change: destroys the instance's nodes (the default rig's key light too), then removes
// the default rig's environment (the scene names none after it, where it named that one), then its
// meshes and materials from the renderer (GL objects released at once) and, with `files`, their
// material-file bindings, leaving `instance` empty. Everything else the renderer holds stays: the
// mask, other materials and their forced tiers. Handles already stale (a node the host destroyed
// itself) are skipped; the first other error is returned after the rest are removed.
Status remove_gltf(GltfInstance& instance, Renderer& renderer, Scene& scene,
                   MaterialLibrary* files = nullptr);

}  // namespace tangent
