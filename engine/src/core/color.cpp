#include <tangent/color.hpp>

#include <algorithm>
#include <cmath>

namespace tangent {

double srgb_to_linear(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double linear_to_srgb(double c) {
    c = std::clamp(c, 0.0, 1.0);
    return c <= 0.0031308 ? c * 12.92 : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

const std::array<float, 256>& srgb_decode_table() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int v = 0; v < 256; ++v) {
            t[std::size_t(v)] = float(srgb_to_linear(v / 255.0));
        }
        return t;
    }();
    return table;
}

namespace {

// The linear values halfway between the decodes of neighbouring bytes: byte b is the one for
// [mid[b - 1], mid[b]).
const std::array<double, 255>& midpoints() {
    static const std::array<double, 255> mid = [] {
        std::array<double, 255> m{};
        for (int b = 0; b < 255; ++b) {
            m[std::size_t(b)] = 0.5 * (srgb_to_linear(b / 255.0) + srgb_to_linear((b + 1) / 255.0));
        }
        return m;
    }();
    return mid;
}

}  // namespace

std::uint8_t srgb_byte(double linear) {
    if (!std::isfinite(linear)) {
        return 0;
    }
    const auto& mid = midpoints();
    return std::uint8_t(std::upper_bound(mid.begin(), mid.end(), linear) - mid.begin());
}

}  // namespace tangent
