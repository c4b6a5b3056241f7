#pragma once
// The scene graph: nodes with local transforms in a hierarchy, world transforms cached and
// recomputed only for dirty subtrees, mesh instances, lights and a camera. Every frame it derives
// what the scene calls for (DESIGN §4): the visible mesh nodes (frustum against world bounds), the
// lights that reach each of them (range against bounds) - and nothing else. Pure CPU; the renderer
// draws the FrameDesc it builds, a FramePreparer computes only the light vectors that frame needs.
#include <tangent/frame.hpp>
#include <tangent/frame_prep.hpp>
#include <tangent/result.hpp>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tangent {

// Index + generation: a destroyed node's handle is detected, never aliased to its successor.
struct NodeHandle {
    std::uint32_t index = UINT32_MAX;
    std::uint32_t generation = 0;
    bool operator==(const NodeHandle&) const = default;
};

struct Trs {
    glm::dvec3 translation{0.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};  // w, x, y, z
    glm::dvec3 scale{1.0};
    glm::dmat4 matrix() const;
};

// A light on a node: point lights sit at the node's origin; directional lights shine along the
// node's -Z (glTF KHR_lights_punctual), so the direction towards them is its +Z.
struct SceneLight {
    LightKind kind = LightKind::Point;
    glm::vec3 color{1.0f, 1.0f, 1.0f};
    float intensity = 1.0f;
    double range = 0.0;            // point lights: reaches nothing beyond it; 0 = unlimited
    std::optional<SpotCone> spot;  // a point light shining along the node's -Z, in a cone
};

// The camera looks along its node's -Z with +Y up (glTF).
struct SceneCamera {
    double fov_y = 0.6;  // radians
    double znear = 0.1;
    double zfar = 1000.0;
    // glTF orthographic: half the view's height is ymag, its width ymag x the viewport's aspect
    // (glTF's xmag is the authored aspect's; the viewport decides). Specular still takes the eye
    // at the camera's position (a local viewer), in the tiers and the reference alike.
    bool orthographic = false;
    double ymag = 1.0;
};

struct SceneStats {
    std::size_t nodes = 0;
    std::size_t worlds_updated = 0;  // world matrices recomputed by the last update()
    std::size_t nodes_visible = 0;   // mesh nodes in the last frame()
    std::size_t nodes_culled = 0;
    std::size_t lights = 0;
    std::size_t lights_used = 0;    // lights that reach at least one visible node
    std::size_t pairs_planned = 0;  // (node, light) pairs in the frame
    double cpu_ms = 0.0;            // update() + frame()
};

class Scene {
  public:
    NodeHandle create_node(NodeHandle parent = {}, std::string name = {});
    // Destroys the node and its subtree.
    Status destroy_node(NodeHandle node);
    bool alive(NodeHandle node) const;
    std::size_t node_count() const { return live_; }

    Status set_trs(NodeHandle node, const Trs& trs);
    Status set_matrix(NodeHandle node, const glm::dmat4& local);
    Result<glm::dmat4> local(NodeHandle node) const;
    // As of the last update().
    Result<glm::dmat4> world(NodeHandle node) const;
    Result<std::string> name(NodeHandle node) const;
    std::vector<NodeHandle> children(NodeHandle node) const;
    std::vector<NodeHandle> roots() const;

    Status set_mesh(NodeHandle node, std::shared_ptr<const PreparedMesh> mesh, MeshHandle gpu_mesh,
                    MaterialHandle material);
    // Removes the node's mesh (the renderer's mesh and material stay: Renderer::remove_* frees
    // them). An error when the handle is stale or the node has no mesh.
    Status clear_mesh(NodeHandle node);
    Status set_light(NodeHandle node, const SceneLight& light);
    // Removes the node's light; an error when the handle is stale or the node has none.
    Status clear_light(NodeHandle node);
    // The node's light; nullopt without one (or for a stale handle).
    std::optional<SceneLight> light(NodeHandle node) const;
    // Live nodes with a light, in index order; kept as lights are set and cleared (no scan).
    std::vector<NodeHandle> light_nodes() const;
    // Moves the node so its world origin lands on `position` (its parent's world as of the last
    // update()): how a host places a light or an object in world space under any parent.
    Status set_world_position(NodeHandle node, const glm::dvec3& position);
    Status set_camera(NodeHandle node, const SceneCamera& camera);  // becomes the active camera
    // Keeps `node` fixed to the view: each frame() first gives it the world inverse(view) x
    // `in_view` (view space: +X right, +Y up, looking along -Z), whatever camera the frame uses,
    // so that a light on it keeps its place on screen as the camera moves (a product viewer's key
    // light: the default rig of instantiate_gltf). nullopt detaches it (it stays where it was);
    // destroying the node detaches it too.
    Status attach_to_view(NodeHandle node, std::optional<glm::dmat4> in_view);
    // A host camera (e.g. an orbit camera) used instead of the scene's; nullopt = the scene's.
    void set_camera_override(std::optional<CameraDesc> camera) { camera_override_ = camera; }
    // The environment every frame() names (FrameDesc::environment, with its intensity and its
    // rotation about +Y); a default handle: none.
    void set_environment(EnvironmentHandle environment, float intensity = 1.0f,
                         float rotation = 0.0f) {
        environment_ = environment;
        environment_intensity_ = intensity;
        environment_rotation_ = rotation;
    }
    EnvironmentHandle environment() const { return environment_; }
    // How every frame() is encoded (FrameDesc::output): Linear by default (the paper's scene);
    // instantiate_gltf makes it Srgb, as glTF means its colours.
    void set_output(ColorEncoding output) { output_ = output; }
    ColorEncoding output() const { return output_; }
    // The global pass toggles and the ambient every frame() carries (FrameDesc::diffuse,
    // specular, ambient); apply_panel_edits writes the panel's into them, so a host that draws
    // scene.frame() gets the panel's Passes and ambient controls without copying them.
    void set_passes(bool diffuse, bool specular) { diffuse_ = diffuse, specular_ = specular; }
    bool diffuse_pass() const { return diffuse_; }
    bool specular_pass() const { return specular_; }
    void set_ambient(glm::vec3 ambient) { ambient_ = ambient; }
    glm::vec3 ambient() const { return ambient_; }
    float environment_intensity() const { return environment_intensity_; }
    float environment_rotation() const { return environment_rotation_; }

    // Recomputes world transforms of dirty subtrees only.
    void update();
    // The frame for a `width` x `height` view: visible mesh nodes, the lights that reach each, the
    // camera. Spans point into the scene; valid until the next frame() or edit. With the same view
    // and only mesh nodes moved (staying in view, reaching the same lights) the last frame is
    // kept and only their items' worlds change (FrameDesc::changed_items): no work per still
    // node. Anything else (a light, camera or size change, a node added or removed, a node coming
    // into view) builds the frame anew.
    const FrameDesc& frame(int width, int height);
    const SceneStats& stats() const { return stats_; }

  private:
    struct Node {
        std::uint32_t generation = 1;
        bool alive = false;
        std::string name;
        std::uint32_t parent = UINT32_MAX;
        std::vector<std::uint32_t> children;
        glm::dmat4 local{1.0};
        glm::dmat4 world{1.0};
        Aabb world_bounds;  // of the mesh under `world`, kept with it
        bool dirty = true;
        bool queued = false;  // in dirty_
        std::shared_ptr<const PreparedMesh> mesh;
        MeshHandle gpu_mesh;
        MaterialHandle material;
        std::optional<SceneLight> light;
        std::optional<SceneCamera> camera;
    };
    Node* get(NodeHandle h);
    const Node* get(NodeHandle h) const;
    void mark_dirty(std::uint32_t i);
    void update_subtree(std::uint32_t i, const glm::dmat4& parent_world);
    CameraDesc view_camera(int width, int height) const;
    bool update_items();
    void build_frame(const CameraDesc& cam, int width, int height);
    void lights_reaching(const Aabb& bounds, std::vector<std::uint32_t>& out) const;
    void follow_view(const CameraDesc& cam);
    LightDesc light_desc(std::uint32_t node) const;

    std::vector<Node> nodes_;
    std::vector<std::uint32_t> free_;
    std::vector<std::uint32_t> light_list_;  // sorted indices of the nodes with a light
    std::vector<std::uint32_t> dirty_;
    std::size_t live_ = 0;
    std::uint32_t camera_node_ = UINT32_MAX;
    std::optional<CameraDesc> camera_override_;
    struct ViewAttached {
        NodeHandle node;
        glm::dmat4 in_view{1.0};
        std::optional<glm::dmat4> placed;  // the world it was last given
        glm::dmat4 got{1.0};               // and the world update() made of it
    };
    std::vector<ViewAttached> view_attached_;  // attach_to_view
    EnvironmentHandle environment_;
    float environment_intensity_ = 1.0f;
    float environment_rotation_ = 0.0f;
    ColorEncoding output_ = ColorEncoding::Linear;
    bool diffuse_ = true, specular_ = true;
    glm::vec3 ambient_{0.0f};
    double update_ms_ = 0.0;

    // Frame storage.
    std::vector<LightDesc> lights_;
    std::vector<DrawItem> items_;
    // Lights that shine at all (lights_: those of them that reach a visible node), their ranges,
    // and each one's index in lights_ (UINT32_MAX: left out).
    std::vector<LightDesc> candidates_;
    std::vector<double> candidate_ranges_;
    std::vector<std::uint32_t> remap_;
    std::vector<std::uint32_t> item_lights_;
    std::vector<std::uint32_t> item_of_;  // node index -> index in items_ (UINT32_MAX: none)
    std::vector<std::uint32_t> moved_;    // mesh and light nodes whose world update() changed
    std::vector<std::uint32_t> changed_;  // items whose world changed since the last frame
    bool structure_changed_ = true;
    FrameDesc frame_;
    SceneStats stats_;
};

// A camera framing `bounds`, far enough to see all of it, from a three-quarter view above its
// largest face (as product viewers open a model): from +Z turned 31 degrees towards +X and 21
// above; never edge-on: bounds flat along Y or X (their thinnest side under a quarter of their
// widest, a floor or a wall facing X) are seen from 45 degrees and more above (a floor) or from the
// +X side turned towards +Z (a wall).
CameraDesc frame_bounds(const Aabb& bounds, double aspect);

// World-space bounds of `local` bounds under `world`.
Aabb transform_bounds(const Aabb& local, const glm::dmat4& world);

}  // namespace tangent
