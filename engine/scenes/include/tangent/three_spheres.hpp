#pragma once
// The paper's demo scene (its fig. 5) as one description that drives both the GL tiers and the
// analytic reference: three unit spheres side by side - diffuse texture only; + bump; + bump and
// specular - under one white point light.
//
// Surface functions are analytic, so the reference (render_reference) evaluates them exactly per
// pixel: an exact ray-sphere hit, (u, v) in the mesh convention of tangent/mesh.hpp, the analytic
// frame, the analytic bump derivatives through paper eq. 2, eq. 3 in double precision. The GL tiers
// get textures sampled from the same functions (make_scene_textures) and a tessellated sphere, so
// the difference measures every approximation a tier makes.
#include <tangent/image.hpp>
#include <tangent/material.hpp>

#include <glm/glm.hpp>

#include <array>
#include <string>

namespace tangent {

struct SceneSphere {
    std::string name;
    glm::dvec3 centre{0.0};
    double radius = 1.0;
    glm::dvec3 diffuse{0.8};
    bool textured = true;       // albedo(u, v) pattern modulates the diffuse colour
    double bump_amplitude = 0;  // 0: no normal map
    glm::dvec3 specular{0.0};
    double shininess = 32.0;
};

struct ThreeSphereScene {
    std::array<SceneSphere, 3> spheres;
    glm::dvec3 light_position{3.0, 3.0, 6.0};  // world-space point light
    glm::dvec3 light_color{1.0};
    glm::dvec3 eye{0.0, 0.0, 9.0};
    glm::dvec3 target{0.0};
    double fov_y_degrees = 35.0;
    double near_plane = 0.1;
    double far_plane = 100.0;
    glm::dvec3 background{0.08, 0.08, 0.1};

    glm::dmat4 view() const;
    glm::dmat4 projection(double aspect) const;
};

ThreeSphereScene make_three_sphere_scene();

// The albedo pattern in [0.55, 1] and the bump b(u, v) with its derivatives (mesh UVs).
double scene_albedo(double u, double v);
struct BumpSample {
    double b, bu, bv;
};
BumpSample scene_bump(double amplitude, double u, double v);

// Tangent-space perturbed normal of the scene's bump on a sphere at (u, v): eq. 2 expressed in
// (T, B, N) of tangent/mesh.hpp. Unit.
glm::dvec3 scene_tangent_normal(double amplitude, double u, double v);

struct SceneTextures {
    std::shared_ptr<const Image8> albedo;      // RGB8, sampled at texel centres
    std::shared_ptr<const Image8> normal_map;  // RGB8, 128-centred, exact normals per texel
};
// Textures for one sphere's material; `width` x `height` texels (the normal map at the same size).
SceneTextures make_scene_textures(const SceneSphere& s, int width, int height);

// Materials the renderer draws the scene with.
MaterialDesc scene_material(const SceneSphere& s, const SceneTextures& t);

// The analytic reference image, top row first, RGBA8. Background pixels are `background`.
Image8 render_reference(const ThreeSphereScene& scene, int width, int height, bool diffuse = true,
                        bool specular = true);

// Pixel rectangle [x0, x1) x [y0, y1) (top row 0) that sphere i covers in an image of that size.
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
PixelRect sphere_screen_rect(const ThreeSphereScene& scene, int i, int width, int height);

}  // namespace tangent
