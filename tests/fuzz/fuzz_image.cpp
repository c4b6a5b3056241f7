// libFuzzer target: the image loaders (colour, a map from its kept bytes, and height map) on
// arbitrary bytes, as PNG.
#include <tangent/image.hpp>
#include <tangent/map_image.hpp>
#include <tangent/texture_io.hpp>
#include <tangent/texture_math.hpp>

#include <unistd.h>
#include <cstdint>
#include <cstdio>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = "/tmp/tangent-fuzz-image-" + std::to_string(getpid()) + ".png";
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    if (auto img = tangent::load_image8(path); img && img->channels >= 3) {
        (void)tangent::decode_normal_map(*img, 1.0f);
    }
    if (auto m = tangent::load_map_image(path); m && m->release()) {
        (void)m->get();  // the kept bytes decoded again from memory
    }
    if (auto h = tangent::load_height_map(path); h && h->width * h->height <= 1 << 20) {
        (void)tangent::height_to_normals(*h, {});
    }
    std::remove(path.c_str());
    return 0;
}
