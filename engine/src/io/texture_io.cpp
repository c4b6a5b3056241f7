#include <tangent/texture_io.hpp>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>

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
