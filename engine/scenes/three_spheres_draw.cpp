#include <tangent/three_spheres_draw.hpp>

#include <glm/gtc/matrix_transform.hpp>

namespace tangent {

namespace {

std::shared_ptr<const PreparedMesh> sphere_mesh(const ThreeSphereDrawDesc& desc) {
    return prepare_mesh(make_uv_sphere(1.0f, desc.segments, std::max(2, desc.segments / 2)),
                        "sphere");
}

}  // namespace

ThreeSphereDraw add_three_spheres(Renderer& r, const ThreeSphereScene& scene,
                                  const ThreeSphereDrawDesc& desc) {
    return add_three_spheres(r, scene, sphere_mesh(desc), desc);
}

ThreeSphereDraw add_three_spheres(Renderer& r, const ThreeSphereScene& scene,
                                  std::shared_ptr<const PreparedMesh> mesh,
                                  const ThreeSphereDrawDesc& desc) {
    ThreeSphereDraw d;
    d.mesh = r.add_mesh(std::move(mesh));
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

ThreeSphereNodes add_three_spheres(Renderer& r, Scene& scene, const ThreeSphereScene& spheres,
                                   const ThreeSphereDrawDesc& desc) {
    const std::shared_ptr<const PreparedMesh> mesh = sphere_mesh(desc);
    const ThreeSphereDraw d = add_three_spheres(r, spheres, mesh, desc);
    ThreeSphereNodes n;
    n.mesh = d.mesh;
    n.materials = d.materials;
    for (std::size_t i = 0; i < 3; ++i) {
        n.spheres[i] = scene.create_node({}, spheres.spheres[i].name);
        (void)scene.set_matrix(n.spheres[i], d.items[i].world);
        (void)scene.set_mesh(n.spheres[i], mesh, d.mesh, d.materials[i]);
    }
    n.light = scene.create_node({}, "orbiting light");
    (void)scene.set_matrix(n.light, glm::translate(glm::dmat4(1.0), spheres.light_position));
    SceneLight light;
    light.color = glm::vec3(spheres.light_color);
    (void)scene.set_light(n.light, light);
    n.camera = scene.create_node({}, "camera");
    (void)scene.set_matrix(n.camera, glm::inverse(spheres.view()));
    SceneCamera camera;
    camera.fov_y = glm::radians(spheres.fov_y_degrees);
    camera.znear = spheres.near_plane;
    camera.zfar = spheres.far_plane;
    (void)scene.set_camera(n.camera, camera);
    scene.update();
    return n;
}

}  // namespace tangent
