#pragma once
// io's one way to read a whole image as 8-bit channels [0, chend) through OpenImageIO.
#include <tangent/image.hpp>
#include <tangent/result.hpp>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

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

// What a file of `file_bytes` may decode to: kDecodeRatio times its size, and never less than
// kDecodeFloor. No format compresses real pixels past that (deflate's own limit is 1032:1), while
// a header claiming a huge image over a few bytes does: a 21-byte WebP the image fuzzer made said
// 8193x11037 (a 361 MB decode, 36 s under ASan). Refused, naming `what`, before the allocation.
inline constexpr std::uint64_t kDecodeRatio = 4096;
inline constexpr std::uint64_t kDecodeFloor = std::uint64_t(64) << 20;
inline Status check_decode_size(std::uint64_t file_bytes, int width, int height,
                                int bytes_per_texel, const std::string& what) {
    const std::uint64_t decoded =
        std::uint64_t(width) * std::uint64_t(height) * std::uint64_t(bytes_per_texel);
    const std::uint64_t allowed = std::max(kDecodeFloor, file_bytes * kDecodeRatio);
    if (decoded > allowed) {
        return Error{what + ": " + std::to_string(width) + "x" + std::to_string(height) + " at " +
                     std::to_string(bytes_per_texel) + " bytes a texel would decode to " +
                     std::to_string(decoded) + " bytes from a file of " +
                     std::to_string(file_bytes) +
                     "; refused (more than 4096 times the file and than 64 MiB)"};
    }
    return Ok{};
}

// The size of the file at `path` for check_decode_size; 0 where it cannot be read (then only the
// 64 MiB floor holds, and the open that follows says what is wrong).
inline std::uint64_t file_bytes(const std::string& path) {
    std::error_code ec;
    const std::uintmax_t n = std::filesystem::file_size(path, ec);
    return ec ? 0 : std::uint64_t(n);
}

// An io source's decode() from its decode_owned(): the same pixels, shared.
inline Result<std::shared_ptr<const Image8>> shared_decode(Result<Image8> img) {
    if (!img) {
        return Error{img.error()};
    }
    return std::make_shared<const Image8>(std::move(img).value());
}

}  // namespace tangent::io
