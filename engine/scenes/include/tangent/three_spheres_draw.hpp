#pragma once
// Puts the three-sphere scene (tangent/three_spheres.hpp) into a Renderer: one sphere mesh, three
// materials with textures sampled from the scene's analytic functions, the light and the camera.
#include <tangent/renderer.hpp>
#include <tangent/scene.hpp>
#include <tangent/three_spheres.hpp>

#include <array>
#include <vector>

namespace tangent {

struct ThreeSphereDrawDesc {
    int segments = 64;        // sphere tessellation around the equator (rings = segments / 2)
    int texture_width = 512;  // diffuse texture and normal map (height = width / 2)
};

struct ThreeSphereDraw {
    MeshHandle mesh;
    std::array<MaterialHandle, 3> materials;
    std::vector<DrawItem> items;
    std::vector<LightDesc> lights;
};

ThreeSphereDraw add_three_spheres(Renderer& renderer, const ThreeSphereScene& scene,
                                  const ThreeSphereDrawDesc& desc = {});
// The same with a sphere mesh prepared by the caller (shared with a Scene).
ThreeSphereDraw add_three_spheres(Renderer& renderer, const ThreeSphereScene& scene,
                                  std::shared_ptr<const PreparedMesh> mesh,
                                  const ThreeSphereDrawDesc& desc = {});

// The scene as scene-graph nodes, the way a glTF is instantiated (tangent/scene_assembly.hpp): the
// renderer's mesh and materials as above, three sphere nodes, a light node ("orbiting light") and a
// camera node whose frames equal three_sphere_frame's.
struct ThreeSphereNodes {
    MeshHandle mesh;
    std::array<MaterialHandle, 3> materials;
    std::array<NodeHandle, 3> spheres;
    NodeHandle light;
    NodeHandle camera;
};
ThreeSphereNodes add_three_spheres(Renderer& renderer, Scene& scene,
                                   const ThreeSphereScene& spheres,
                                   const ThreeSphereDrawDesc& desc = {});

// A frame of the scene at `width` x `height`; its spans point into `draw`, which must outlive it.
FrameDesc three_sphere_frame(const ThreeSphereScene& scene, const ThreeSphereDraw& draw, int width,
                             int height);

}  // namespace tangent
