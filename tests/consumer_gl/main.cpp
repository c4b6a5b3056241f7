// The renderer alone, as a game with its own asset pipeline uses it: a headless context, a mesh, a
// material, one frame, read back. Checks the lit sphere covers the middle of the image.
#include <tangent/mesh.hpp>
#include <tangent/platform.hpp>
#include <tangent/renderer.hpp>

#include <cstdio>

int main() {
    auto ctx = tangent::HeadlessContext::create({96, 96, false});
    if (!ctx) {
        std::fprintf(stderr, "renderer consumer: %s\n", ctx.error().c_str());
        return 1;
    }
    auto renderer = tangent::Renderer::create(tangent::probe_capabilities());
    if (!renderer) {
        std::fprintf(stderr, "renderer consumer: %s\n", renderer.error().c_str());
        return 1;
    }
    tangent::Renderer& r = **renderer;
    tangent::MaterialDesc m;
    m.name = "plain";
    m.diffuse = {0.9f, 0.5f, 0.2f};
    const tangent::MeshHandle mesh = r.add_mesh(tangent::make_uv_sphere(1.0f, 24, 12));
    const tangent::MaterialHandle mat = r.add_material(m);
    tangent::DrawItem item;
    item.mesh = mesh;
    item.material = mat;
    tangent::LightDesc light;
    light.position = {0.0, 0.0, 5.0};
    tangent::FrameDesc f;
    f.width = f.height = 96;
    f.camera.view = glm::dmat4(1.0);
    f.camera.view[3] = glm::dvec4(0.0, 0.0, -3.0, 1.0);
    // A 90-degree perspective (near 0.1, far 10), written out so the consumer needs only GLM's
    // core.
    f.camera.projection = glm::dmat4(0.0);
    f.camera.projection[0][0] = f.camera.projection[1][1] = 1.0;
    f.camera.projection[2][2] = -10.1 / 9.9;
    f.camera.projection[2][3] = -1.0;
    f.camera.projection[3][2] = -2.0 / 9.9;
    f.lights = {&light, 1};
    f.items = {&item, 1};
    r.render(f);
    const tangent::Image8 img = (*ctx)->read_pixels();
    const std::uint8_t* centre = img.at(48, 48);
    const std::uint8_t* corner = img.at(0, 0);
    std::printf("renderer consumer: tier %s, centre %d %d %d, corner %d %d %d\n",
                tangent::tier_name(r.material_tier(mat)->tier).data(), centre[0], centre[1],
                centre[2], corner[0], corner[1], corner[2]);
    return centre[0] > 150 && centre[0] > centre[2] + 60 && corner[0] < 40 ? 0 : 1;
}
