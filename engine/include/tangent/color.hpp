#pragma once
// Colour encodings (DESIGN §14): glTF's base colour, emissive and specular colour maps hold
// sRGB-encoded bytes, its other maps and every factor linear values; lighting happens in linear
// light and a frame may be encoded to sRGB for display (FrameDesc::output).
#include <array>
#include <cstdint>

namespace tangent {

enum class ColorEncoding : std::uint8_t { Linear, Srgb };

// The sRGB transfer functions of IEC 61966-2-1, per channel on 0..1 (outside it: clamped).
double srgb_to_linear(double encoded);
double linear_to_srgb(double linear);
// srgb_to_linear of each byte value / 255.
const std::array<float, 256>& srgb_decode_table();
// A linear value on 0..1 to its sRGB byte, rounded (non-finite: 0). Exact: the byte whose decoded
// value is nearest, by search in srgb_decode_table's midpoints.
std::uint8_t srgb_byte(double linear);
// A byte of `encoding` as a linear value.
inline double linear_of(std::uint8_t byte, ColorEncoding encoding) {
    return encoding == ColorEncoding::Srgb ? double(srgb_decode_table()[byte]) : byte / 255.0;
}

}  // namespace tangent
