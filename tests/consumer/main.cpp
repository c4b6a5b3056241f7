// Renders one frame headlessly through the installed package and checks it is not blank.
#include <tangent/platform.hpp>
#include <tangent/preview.hpp>

#include <cstdio>

int main() {
    auto ctx = tangent::HeadlessContext::create({160, 90, false});
    if (!ctx) {
        std::fprintf(stderr, "consumer: %s\n", ctx.error().c_str());
        return 1;
    }
    tangent::PreviewDesc desc;
    desc.width = 160;
    desc.height = 90;
    tangent::draw_three_spheres_preview(desc);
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
