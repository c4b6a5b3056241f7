// Renders one frame of the three-sphere scene headlessly through the installed package and checks
// the bumped spheres are lit.
#include <tangent/platform.hpp>
#include <tangent/three_spheres_draw.hpp>

#include <cstdio>

int main() {
    auto ctx = tangent::HeadlessContext::create({160, 90, false});
    if (!ctx) {
        std::fprintf(stderr, "consumer: %s\n", ctx.error().c_str());
        return 1;
    }
    auto renderer = tangent::Renderer::create(tangent::probe_capabilities());
    if (!renderer) {
        std::fprintf(stderr, "consumer: %s\n", renderer.error().c_str());
        return 1;
    }
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    const tangent::ThreeSphereDraw draw = tangent::add_three_spheres(**renderer, scene, {32, 128});
    (*renderer)->render(tangent::three_sphere_frame(scene, draw, 160, 90));
    const tangent::Image8 img = (*ctx)->read_pixels();
    const std::uint8_t* bg = img.at(0, 0);
    int lit = 0;
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            lit += img.at(x, y)[0] > bg[0] + 30 ? 1 : 0;
        }
    }
    std::printf("consumer: %d lit pixels of %d\n", lit, img.width * img.height);
    return lit > img.width * img.height / 20 ? 0 : 1;
}
