#pragma once
// What the demo draws, always as scene-graph nodes: the paper's three spheres (built into the Scene
// the way a glTF is instantiated) or a glTF scene. One path for both; the scene graph culls and
// plans what each frame calls for.
#include "demo_options.hpp"

#include <tangent/crowd.hpp>
#include <tangent/gltf.hpp>
#include <tangent/panel.hpp>
#include <tangent/renderer.hpp>
#include <tangent/scene.hpp>

#include <optional>
#include <vector>

namespace demo {

class Content {
  public:
    // The built-in scene when `gltf` is null. Warnings (a glTF without lights) go to stderr.
    // `environment`: --environment's (invalid: none, or the default rig's studio for a glTF).
    void load(tangent::Renderer& renderer, const Options& opt, const tangent::GltfScene* gltf,
              tangent::EnvironmentHandle environment);

    // The camera the scene starts with (an orbit camera takes over once the user drags or zooms).
    tangent::CameraDesc initial_camera(int width, int height);
    double orbit_distance() const { return orbit_distance_; }

    // The lights as the panel shows them, and its edits (colour, intensity, world position).
    tangent::Scene& scene() { return graph_; }
    const tangent::Scene& scene() const { return graph_; }
    // Moves the orbiting light (the built-in one, or the one added to a glTF without lights).
    void orbit_light(double angle);
    // What the scene animates for frame `frame` (a crowd's turning nodes).
    void animate(std::uint64_t frame);
    // The glTF's first animation posed at `seconds` (looped); its length, 0 without one.
    void pose(double seconds);
    double animation_length() const;
    const tangent::GltfScene* gltf() const { return gltf_; }  // null for the built-in scenes

    // The frame for a view; `camera` overrides the scene's (the orbit camera).
    const tangent::FrameDesc& frame(int width, int height,
                                    const std::optional<tangent::CameraDesc>& camera);
    const tangent::SceneStats& stats() const { return graph_.stats(); }

  private:
    void load_crowd(tangent::Renderer& renderer, const tangent::CrowdDesc& crowd);
    tangent::Scene graph_;
    std::optional<tangent::CrowdNodes> crowd_;
    const tangent::GltfScene* gltf_ = nullptr;  // owned by the caller, alive for the run
    tangent::GltfInstance instance_;
    tangent::NodeHandle orbiting_;  // the light that orbits; none for a glTF with its own lights
    glm::dvec3 orbit_centre_{0.0};
    double orbit_radius_ = 0.0, orbit_height_ = 0.0, orbit_phase_ = 0.0;
    double orbit_distance_ = 1.0;
    std::optional<tangent::CameraDesc> scene_camera_;  // the override a camera-less glTF gets
};

}  // namespace demo
