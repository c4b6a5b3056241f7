#pragma once
// CPU images. All file I/O goes through OpenImageIO (engine/src/io); these types carry no OIIO
// headers.
#include <tangent/result.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace tangent {

// 8-bit image, rows top to bottom, channels interleaved.
struct Image8 {
    int width = 0;
    int height = 0;
    int channels = 4;
    std::vector<std::uint8_t> pixels;

    std::uint8_t* at(int x, int y) {
        return pixels.data() + (std::size_t(y) * width + x) * channels;
    }
    const std::uint8_t* at(int x, int y) const {
        return pixels.data() + (std::size_t(y) * width + x) * channels;
    }
};

// Writes PNG (or any format OpenImageIO knows from the extension). Errors name the path.
Status save_image(const Image8& image, const std::string& path);
// Reads any format OpenImageIO knows, converted to 8 bits per channel.
Result<Image8> load_image8(const std::string& path);

}  // namespace tangent
