#include "gltf_images.hpp"

#include "gltf_bytes.hpp"
#include "image_read.hpp"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>

namespace tangent::io {

namespace {

std::unique_ptr<OIIO::ImageInput> open_encoded(const std::string& mime,
                                               OIIO::Filesystem::IOMemReader& reader,
                                               OIIO::Filesystem::IOMemReader& again) {
    // glTF colours are straight alpha: ask for it, or OpenImageIO premultiplies on read.
    // A config replaces the one OpenImageIO would make to carry the proxy, so it carries it too.
    auto config = [](OIIO::Filesystem::IOProxy* proxy) {
        OIIO::ImageSpec c;
        c.attribute("oiio:UnassociatedAlpha", 1);
        c.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
        return c;
    };
    const std::string hint = mime == "image/jpeg" ? "image.jpg" : "image.png";
    const OIIO::ImageSpec first = config(&reader);
    auto in = OIIO::ImageInput::open(hint, &first, &reader);
    if (!in) {
        // The hint only orders the readers tried; try the other one explicitly.
        const OIIO::ImageSpec second = config(&again);
        in = OIIO::ImageInput::open(hint == "image.png" ? "image.jpg" : "image.png", &second,
                                    &again);
    }
    return in;
}

// Where a bufferView image's bytes must lie: inside one of the buffers tinygltf has read. The
// pre-pass (check_gltf_bytes) already holds every view within its buffer; this is the second line,
// so that no view tinygltf reads differently from the pre-pass hands an image bytes past its
// buffer.
bool within_buffers(const tinygltf::Model& model, const unsigned char* bytes, std::size_t size) {
    const auto at = reinterpret_cast<std::uintptr_t>(bytes);
    for (const tinygltf::Buffer& b : model.buffers) {
        const auto start = reinterpret_cast<std::uintptr_t>(b.data.data());
        if (!b.data.empty() && at >= start && at - start <= b.data.size() &&
            size <= b.data.size() - (at - start)) {
            return true;
        }
    }
    return false;
}

bool refuse(std::string* err, int index, const std::string& why) {
    if (err) {
        *err += "image " + std::to_string(index) + ": " + why;
    }
    return false;
}

}  // namespace

// tinygltf hands every image's file bytes here. We read the header only and keep the encoded bytes
// (a PNG is a fraction of its pixels), so the model never holds decoded copies of images no
// material uses; decode_rgb decodes one when a material needs it, straight into the Image8 the
// scene keeps. `component` is the header's channel count; `image` holds the encoded bytes.
bool keep_encoded_image(tinygltf::Image* image, const int index, std::string* err,
                        std::string* /*warn*/, int /*req_w*/, int /*req_h*/,
                        const unsigned char* bytes, int size, void* user) {
    auto& load = *static_cast<ImageLoad*>(user);
    if (size < 0 ||
        (image->bufferView >= 0 && !within_buffers(*load.model, bytes, std::size_t(size)))) {
        return refuse(err, index, "its bufferView lies outside its buffer");
    }
    OIIO::Filesystem::IOMemReader reader(const_cast<unsigned char*>(bytes), std::size_t(size));
    OIIO::Filesystem::IOMemReader again(const_cast<unsigned char*>(bytes), std::size_t(size));
    auto in = open_encoded(image->mimeType, reader, again);
    if (!in) {
        return refuse(err, index, "cannot decode (" + OIIO::geterror() + ")");
    }
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width < 1 || spec.height < 1 || spec.width > 16384 || spec.height > 16384 ||
        spec.nchannels < 1) {
        return refuse(
            err, index,
            "unsupported size " + std::to_string(spec.width) + "x" + std::to_string(spec.height));
    }
    // Its encoded bytes are copied (kept) and its pixels decoded later: both count.
    const std::uint64_t decoded =
        std::uint64_t(spec.width) * std::uint64_t(spec.height) * 4 + std::uint64_t(size);
    if (add_overflows(load.decoded, decoded, &load.decoded) || load.decoded > load.budget) {
        return refuse(err, index,
                      std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                          " brings the file's decoded bytes to " + bytes_text(load.decoded) +
                          ", over the budget of " + bytes_text(load.budget) +
                          " (GltfBudgets::decoded_bytes)");
    }
    if (auto st =
            io::check_decode_size(std::uint64_t(size), spec.width, spec.height,
                                  std::min(spec.nchannels, 4), "image " + std::to_string(index));
        !st) {
        if (err) {
            *err += st.error();
        }
        return false;
    }
    image->width = spec.width;
    image->height = spec.height;
    image->component = std::min(spec.nchannels, 4);
    image->bits = 8;
    image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
    image->image.assign(bytes, bytes + size);
    return true;
}

Result<Image8> decode_rgb(std::span<const unsigned char> encoded, const std::string& mime,
                          int width, int height, bool red_only, bool rgba) {
    auto* bytes = const_cast<unsigned char*>(encoded.data());
    OIIO::Filesystem::IOMemReader reader(bytes, encoded.size());
    OIIO::Filesystem::IOMemReader again(bytes, encoded.size());
    auto in = open_encoded(mime, reader, again);
    if (!in) {
        return Error{"cannot decode (" + OIIO::geterror() + ")"};
    }
    const OIIO::ImageSpec spec = in->spec();
    if (spec.width != width || spec.height != height) {
        return Error{"changed size while decoding"};
    }
    const int read = red_only ? 1 : spec.nchannels >= 4 ? 4 : std::min(spec.nchannels, 3);
    Image8 out;
    out.width = spec.width;
    out.height = spec.height;
    out.channels = read;
    const std::size_t texels = std::size_t(out.width) * std::size_t(out.height);
    if (rgba) {
        out.pixels.reserve(texels * 4);
    }
    out.pixels.resize(texels * std::size_t(read));
    if (!io::read_uint8(*in, read, out.pixels.data())) {
        return Error{in->geterror()};
    }
    if (read < 3 && !red_only) {
        out = rgb_channels(out);  // one or two channels: the first is grey
    }
    if (rgba && !red_only) {
        add_opaque_alpha(out);
    }
    return out;
}

}  // namespace tangent::io
