#pragma once
// The tools' procedural textures: a size x size image filled from f(u, v, c) with u, v at the
// texel centres in [0, 1) and c the texel's channels in [0, 1] (rounded to 8 bits, clamped).
#include <tangent/image.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

namespace tools {

inline tangent::Image8 paint(int size, int channels,
                             const std::function<void(double, double, double*)>& f) {
    tangent::Image8 img;
    img.width = img.height = size;
    img.channels = channels;
    img.pixels.resize(std::size_t(size) * std::size_t(size) * std::size_t(channels));
    double c[4] = {0, 0, 0, 1};
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            f((x + 0.5) / size, (y + 0.5) / size, c);
            for (int k = 0; k < channels; ++k) {
                img.at(x, y)[k] = std::uint8_t(std::lround(std::clamp(c[k], 0.0, 1.0) * 255.0));
            }
        }
    }
    return img;
}

}  // namespace tools
