#include <tangent/color.hpp>
#include <tangent/texture_io.hpp>

#include "image_read.hpp"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace tangent {

Result<HeightField> load_height_map(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        return Error{path + ": cannot read image: " + OIIO::geterror()};
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width < 1 || spec.height < 1 || spec.width > 16384 || spec.height > 16384 ||
        spec.nchannels < 1) {
        return Error{path + ": unsupported height-map size " + std::to_string(spec.width) + "x" +
                     std::to_string(spec.height)};
    }
    if (auto st = io::check_decode_size(io::file_bytes(path), spec.width, spec.height, 4, path);
        !st) {
        return Error{st.error()};
    }
    HeightField h;
    h.width = spec.width;
    h.height = spec.height;
    h.values.resize(std::size_t(h.width) * h.height);
    if (!in->read_image(0, 0, 0, 1, OIIO::TypeDesc::FLOAT, h.values.data())) {
        return Error{path + ": cannot decode image: " + in->geterror()};
    }
    if (!std::all_of(h.values.begin(), h.values.end(), [](float v) { return std::isfinite(v); })) {
        return Error{path + ": height map contains NaN or infinite values"};
    }
    return h;
}

Result<EnvironmentCube> load_environment(const std::string& path, int size) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        return Error{path + ": cannot read the environment image: " + OIIO::geterror()};
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width < 1 || spec.height < 1 || spec.width > 16384 || spec.height > 8192 ||
        spec.width != 2 * spec.height) {
        return Error{path + ": the environment image is " + std::to_string(spec.width) + "x" +
                     std::to_string(spec.height) +
                     "; an equirectangular one is twice as wide as tall (at most 16384x8192)"};
    }
    if (auto st = io::check_decode_size(io::file_bytes(path), spec.width, spec.height, 12, path);
        !st) {
        return Error{st.error()};  // 12: three float channels a texel
    }
    const int channels = std::min(spec.nchannels, 3);
    std::vector<float> texels(std::size_t(spec.width) * std::size_t(spec.height) *
                              std::size_t(channels));
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, texels.data())) {
        return Error{path + ": cannot decode the environment image: " + in->geterror()};
    }
    // 8- and 16-bit images hold sRGB-encoded colour; float formats (.hdr, .exr) linear radiance.
    const bool encoded = spec.format.basetype != OIIO::TypeDesc::FLOAT &&
                         spec.format.basetype != OIIO::TypeDesc::HALF;
    auto linear = [&](float c) { return !encoded ? c : float(srgb_to_linear(c)); };
    ImageRgbF img{spec.width, spec.height, {}};
    img.texels.resize(std::size_t(spec.width) * std::size_t(spec.height));
    for (std::size_t i = 0; i < img.texels.size(); ++i) {
        const float* t = &texels[i * std::size_t(channels)];
        img.texels[i] = channels >= 3 ? glm::vec3(linear(t[0]), linear(t[1]), linear(t[2]))
                                      : glm::vec3(linear(t[0]));
    }
    return cube_from_equirect(img, size, path);
}

Status save_cubemap_strip(const CubeMap& cube, const std::string& path) {
    Image8 strip;
    strip.width = cube.size * 6;
    strip.height = cube.size;
    strip.channels = 3;
    strip.pixels.resize(std::size_t(strip.width) * strip.height * 3);
    for (int f = 0; f < 6; ++f) {
        for (int y = 0; y < cube.size; ++y) {
            std::copy_n(cube.faces[f].at(0, y), std::size_t(cube.size) * 3,
                        strip.at(f * cube.size, y));
        }
    }
    return save_image(strip, path);
}

}  // namespace tangent
