#include <tangent/image.hpp>
#include <tangent/map_image.hpp>
#include "image_read.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <OpenImageIO/filesystem.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace tangent {

Status save_image(const Image8& image, const std::string& path) {
    if (image.width < 1 || image.height < 1 || image.channels < 1 ||
        image.pixels.size() != std::size_t(image.width) * image.height * image.channels) {
        return Error{path + ": refusing to write an empty or inconsistent image"};
    }
    OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
    // An Image8's alpha is unassociated, as glTF's and PNG's are: written as it is (OIIO would
    // otherwise divide the colour by it, taking the pixels for premultiplied ones).
    spec.attribute("oiio:UnassociatedAlpha", 1);
    OIIO::ImageBuf buf(spec, const_cast<std::uint8_t*>(image.pixels.data()));
    if (!buf.write(path)) {
        return Error{path + ": cannot write image: " + buf.geterror()};
    }
    return Ok{};
}

namespace {

// The whole of an opened image as 8-bit channels; errors name `path`.
// `room_for_alpha`: the buffer's capacity holds four channels (add_opaque_alpha in place).
// `file_bytes`: the encoded size (io::check_decode_size).
Result<Image8> read_opened(OIIO::ImageInput& in, const std::string& path, std::uint64_t file_bytes,
                           bool room_for_alpha = false) {
    const OIIO::ImageSpec& spec = in.spec();
    if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1 || spec.nchannels > 4 ||
        spec.width > 16384 || spec.height > 16384) {
        return Error{path + ": unsupported image size " + std::to_string(spec.width) + "x" +
                     std::to_string(spec.height) + " with " + std::to_string(spec.nchannels) +
                     " channels"};
    }
    if (auto st = io::check_decode_size(file_bytes, spec.width, spec.height, spec.nchannels, path);
        !st) {
        return Error{st.error()};
    }
    Image8 img;
    img.width = spec.width;
    img.height = spec.height;
    img.channels = spec.nchannels;
    const std::size_t texels = std::size_t(img.width) * std::size_t(img.height);
    if (room_for_alpha) {
        img.pixels.reserve(texels * 4);
    }
    img.pixels.resize(texels * std::size_t(img.channels));
    if (!io::read_uint8(in, img.channels, img.pixels.data())) {
        return Error{path + ": cannot decode image: " + in.geterror()};
    }
    return img;
}

// The bytes the file `path` held, opened through a memory proxy; the format from its extension
// (the name handed to OpenImageIO names no file, so nothing is read from disk). Null where the
// format cannot be read from memory.
std::unique_ptr<OIIO::ImageInput> open_bytes(const std::string& path,
                                             OIIO::Filesystem::IOMemReader& reader) {
    OIIO::Filesystem::IOProxy* proxy = &reader;
    OIIO::ImageSpec config;
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    const std::string name = "tangent-memory" + std::filesystem::path(path).extension().string();
    return OIIO::ImageInput::open(name, &config, &reader);
}

// A file's bytes as a map's source (load_map_image).
class FileBytes final : public ImageSource {
  public:
    FileBytes(std::vector<unsigned char> bytes, std::string path)
        : bytes_(std::move(bytes)), path_(std::move(path)) {}
    Result<std::shared_ptr<const Image8>> decode() const override {
        return io::shared_decode(decode_owned(false));
    }
    Result<Image8> decode_owned(bool rgba) const override {
        OIIO::Filesystem::IOMemReader reader(const_cast<unsigned char*>(bytes_.data()),
                                             bytes_.size());
        auto in = open_bytes(path_, reader);
        if (!in) {
            return Error{path_ + ": cannot read image: " + OIIO::geterror()};
        }
        auto img = read_opened(*in, path_, bytes_.size(), rgba);
        if (img && rgba) {
            add_opaque_alpha(*img);
        }
        return img;
    }
    std::size_t encoded_bytes() const override { return bytes_.size(); }

  private:
    std::vector<unsigned char> bytes_;
    std::string path_;
};

}  // namespace

Result<Image8> load_image8(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        return Error{path + ": cannot read image: " + OIIO::geterror()};
    }
    return read_opened(*in, path, io::file_bytes(path));
}

Result<MapImage> load_map_image(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(f)),
                                     std::istreambuf_iterator<char>());
    if (!f.eof() && !f) {
        bytes.clear();  // unreadable: load_image8 says why
    }
    auto source = std::make_shared<const FileBytes>(std::move(bytes), path);
    auto decoded = source->decode();
    if (decoded) {
        return MapImage(std::move(decoded).value(), std::move(source));
    }
    auto img = load_image8(path);  // no file, or a format that cannot be read from memory
    if (!img) {
        return Error{img.error()};
    }
    return MapImage(std::make_shared<const Image8>(std::move(img).value()));
}

namespace {
OIIO::ImageBuf wrap(const Image8& img) {
    OIIO::ImageSpec spec(img.width, img.height, img.channels, OIIO::TypeDesc::UINT8);
    OIIO::ImageBuf buf(spec);
    buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, img.pixels.data());
    return buf;
}
}  // namespace

ImageErrors compare_images(const Image8& test, const Image8& reference, double threshold, int x0,
                           int y0, int x1, int y1) {
    ImageErrors e;
    if (test.width != reference.width || test.height != reference.height) {
        e.rmse = e.max_abs = e.mean_abs = e.share_over = 1.0;
        return e;
    }
    const int channels = std::min({test.channels, reference.channels, 3});
    OIIO::ROI roi = (x1 > x0 && y1 > y0)
                        ? OIIO::ROI(x0, x1, y0, y1, 0, 1, 0, channels)
                        : OIIO::ROI(0, test.width, 0, test.height, 0, 1, 0, channels);
    const OIIO::ImageBuf a = wrap(test), b = wrap(reference);
    const auto r = OIIO::ImageBufAlgo::compare(a, b, float(threshold), float(threshold), roi);
    e.rmse = r.rms_error;
    e.psnr_db = r.PSNR;
    e.max_abs = r.maxerror;
    e.mean_abs = r.meanerror;
    const double pixels = double(roi.width()) * roi.height();
    e.share_over = pixels > 0 ? double(r.nfail) / pixels : 0.0;
    return e;
}

}  // namespace tangent
