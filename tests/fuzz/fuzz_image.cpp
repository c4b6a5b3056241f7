// libFuzzer target: the image loaders (colour and height map) on arbitrary bytes, as PNG.
#include <tangent/image.hpp>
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
    if (auto h = tangent::load_height_map(path); h && h->width * h->height <= 1 << 20) {
        (void)tangent::height_to_normals(*h, {});
    }
    std::remove(path.c_str());
    return 0;
}
