#include <tangent/three_spheres_draw.hpp>

#include <glm/gtc/matrix_transform.hpp>

namespace tangent {

ThreeSphereDraw add_three_spheres(Renderer& r, const ThreeSphereScene& scene,
                                  const ThreeSphereDrawDesc& desc) {
    ThreeSphereDraw d;
    d.mesh = r.add_mesh(make_uv_sphere(1.0f, desc.segments, std::max(2, desc.segments / 2)));
    for (int i = 0; i < 3; ++i) {
        const SceneSphere& s = scene.spheres[i];
        const SceneTextures t =
            make_scene_textures(s, desc.texture_width, std::max(1, desc.texture_width / 2));
        d.materials[i] = r.add_material(scene_material(s, t));
        DrawItem item;
        item.mesh = d.mesh;
        item.material = d.materials[i];
        item.world = glm::scale(glm::translate(glm::dmat4(1.0), s.centre), glm::dvec3(s.radius));
        item.id = std::uint64_t(i + 1);
        d.items.push_back(item);
    }
    LightDesc light;
    light.kind = LightKind::Point;
    light.position = scene.light_position;
    light.color = glm::vec3(scene.light_color);
    d.lights.push_back(light);
    return d;
}

FrameDesc three_sphere_frame(const ThreeSphereScene& scene, const ThreeSphereDraw& draw, int width,
                             int height) {
    FrameDesc f;
    f.width = width;
    f.height = height;
    f.camera.view = scene.view();
    f.camera.projection = scene.projection(double(width) / double(std::max(height, 1)));
    f.lights = draw.lights;
    f.items = draw.items;
    f.clear_color = glm::vec3(scene.background);
    return f;
}

}  // namespace tangent
