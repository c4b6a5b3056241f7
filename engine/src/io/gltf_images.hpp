#pragma once
// glTF images as the importer holds them: their encoded bytes, read from the header only while the
// file loads (keep_encoded_image, tinygltf's image callback, which also checks the bytes and the
// decoded-bytes budget), and decoded when a material map is first read (EncodedImage).
#include <tangent/image.hpp>
#include <tangent/map_image.hpp>
#include <tangent/result.hpp>
#include "image_read.hpp"

#include <tiny_gltf.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace tangent::io {

// keep_encoded_image's user data: the model tinygltf is filling (its buffers are read before its
// images, and a bufferView image's bytes must lie in one of them) and the decoded-bytes budget.
struct ImageLoad {
    const tinygltf::Model* model = nullptr;
    std::uint64_t decoded = 0;  // counted so far: the accessor uses, then each image's w x h x 4
    std::uint64_t budget = 0;   // GltfBudgets::decoded_bytes
};

// tinygltf's image callback; `user` is an ImageLoad.
bool keep_encoded_image(tinygltf::Image* image, int index, std::string* err, std::string* warn,
                        int req_w, int req_h, const unsigned char* bytes, int size, void* user);

// Decodes an image kept by keep_encoded_image into RGB, or RGBA when it has alpha (straight alpha:
// only MASK materials read it); grey is repeated (a grey image's alpha is dropped). `red_only`:
// its first channel alone (occlusion, glTF's R). `width` and `height` are the header's, which the
// pixels must match. `rgba`: RGB comes with an opaque alpha, added in the decode's own buffer
// (ImageSource::decode_owned).
Result<Image8> decode_rgb(std::span<const unsigned char> encoded, const std::string& mime,
                          int width, int height, bool red_only = false, bool rgba = false);

// A glTF image's encoded bytes, decoded again on demand: the source of a material map
// (MapImage), and of PbrInputs' textures, so that what the renderer has uploaded, and what kd and
// ks were baked from, need not stay decoded. `red_only`: decoded as occlusion is (decode_rgb), the
// bytes shared with the colour source of the same image.
class EncodedImage final : public ImageSource {
  public:
    // `name` names the image in a decode's error (decode_rgb's reason after it).
    EncodedImage(const tinygltf::Image& img, std::string name)
        : bytes_(std::make_shared<const std::vector<unsigned char>>(img.image)),
          mime_(img.mimeType),
          name_(std::move(name)),
          width_(img.width),
          height_(img.height) {}
    EncodedImage(const EncodedImage& colour, bool red_only) : EncodedImage(colour) {
        red_only_ = red_only;
    }
    Result<std::shared_ptr<const Image8>> decode() const override {
        return io::shared_decode(decode_owned(false));
    }
    Result<Image8> decode_owned(bool rgba) const override {
        auto rgb = decode_rgb(*bytes_, mime_, width_, height_, red_only_, rgba);
        if (!rgb) {
            return Error{name_ + ": " + rgb.error()};
        }
        return rgb;
    }
    std::size_t encoded_bytes() const override { return bytes_->size(); }
    const void* held_id() const override { return bytes_.get(); }  // both variants: one image

  private:
    std::shared_ptr<const std::vector<unsigned char>> bytes_;
    std::string mime_, name_;
    int width_, height_;
    bool red_only_ = false;
};

}  // namespace tangent::io
