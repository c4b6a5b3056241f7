#include <tangent/image.hpp>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

namespace tangent {

Status save_image(const Image8& image, const std::string& path) {
    if (image.width < 1 || image.height < 1 || image.channels < 1 ||
        image.pixels.size() != std::size_t(image.width) * image.height * image.channels) {
        return Error{path + ": refusing to write an empty or inconsistent image"};
    }
    OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
    OIIO::ImageBuf buf(spec, const_cast<std::uint8_t*>(image.pixels.data()));
    if (!buf.write(path)) {
        return Error{path + ": cannot write image: " + buf.geterror()};
    }
    return Ok{};
}

Result<Image8> load_image8(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        return Error{path + ": cannot read image: " + OIIO::geterror()};
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1 || spec.nchannels > 4 ||
        spec.width > 16384 || spec.height > 16384) {
        return Error{path + ": unsupported image size " + std::to_string(spec.width) + "x" +
                     std::to_string(spec.height) + " with " + std::to_string(spec.nchannels) +
                     " channels"};
    }
    Image8 img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.nchannels;
    img.pixels.resize(std::size_t(img.width) * img.height * img.channels);
    if (!in->read_image(0, 0, 0, img.channels, OIIO::TypeDesc::UINT8, img.pixels.data())) {
        return Error{path + ": cannot decode image: " + in->geterror()};
    }
    return img;
}

}  // namespace tangent
