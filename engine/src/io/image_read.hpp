#pragma once
// io's one way to read a whole image as 8-bit channels [0, chend) through OpenImageIO.
#include <tangent/image.hpp>
#include <tangent/result.hpp>

#include <OpenImageIO/imageio.h>

#include <memory>

namespace tangent::io {

// An 8-bit file is read in its own format, straight into `out`: asked for UINT8, OpenImageIO 2.4
// reads through a 64 MiB chunk buffer and copies every row out of it (a 2048^2 RGB decode touched
// 12.6 MB of it besides the image). Any other format is converted to UINT8.
inline bool read_uint8(OIIO::ImageInput& in, int chend, void* out) {
    const OIIO::ImageSpec& spec = in.spec();
    const bool native = spec.format == OIIO::TypeDesc::UINT8 && spec.channelformats.empty();
    const OIIO::TypeDesc as =
        native ? OIIO::TypeDesc(OIIO::TypeDesc::UNKNOWN) : OIIO::TypeDesc(OIIO::TypeDesc::UINT8);
    return in.read_image(0, 0, 0, chend, as, out);
}

// An io source's decode() from its decode_owned(): the same pixels, shared.
inline Result<std::shared_ptr<const Image8>> shared_decode(Result<Image8> img) {
    if (!img) {
        return Error{img.error()};
    }
    return std::make_shared<const Image8>(std::move(img).value());
}

}  // namespace tangent::io
