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

// Mip chain of a colour image down to 1x1, each level the 2x2 box average of the one above
// (rounded; an odd last row or column is averaged into its neighbour's texel); element 0 is a copy.
// Pure CPU (core), so the renderer needs no image library; ColorMipChainTest holds it to
// OpenImageIO's box resize.
std::vector<Image8> color_mip_chain(const Image8& level0);
// The image as 3 channels: the first three of a colour image, a grey one's channel repeated (a
// grey-alpha image's alpha dropped). Pure CPU (core), for io's decoder and the renderer alike.
Image8 rgb_channels(const Image8& image);
// Gives an RGB image an opaque alpha (255) in its own buffer, from the last texel back: no second
// copy where the buffer's capacity already holds four channels. Other channel counts are left.
void add_opaque_alpha(Image8& image);
// One level of that chain: color_mip_next(l) is color_mip_chain(l)[1] (for uploads that stream).
Image8 color_mip_next(const Image8& level);

// Error of `test` against `reference` inside [x0, x1) x [y0, y1) (whole image when the rectangle is
// empty), through OpenImageIO's ImageBufAlgo::compare, in units of full scale (0..1).
struct ImageErrors {
    double rmse = 0.0;
    double psnr_db = 0.0;
    double max_abs = 0.0;
    double mean_abs = 0.0;
    double share_over = 0.0;  // share of pixels with a channel off by more than `threshold`
};
ImageErrors compare_images(const Image8& test, const Image8& reference, double threshold = 0.1,
                           int x0 = 0, int y0 = 0, int x1 = 0, int y1 = 0);

}  // namespace tangent
