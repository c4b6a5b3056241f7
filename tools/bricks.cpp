// tangent-bricks HEIGHT.png DIFFUSE.png [--size WxH] [--seed N]
// A procedural brick wall: a 16-bit height map (bricks in running bond, bevelled edges, chipped
// corners and a rough face, mortar grooves between) and the diffuse texture that matches it. The
// demo's textures come from this and tangent-normalmap (tools/make-demo-textures), so the height
// map goes through the tool users run. Deterministic for a seed; tiles seamlessly (8 x 8 bricks).
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

namespace {

std::uint32_t hash(std::uint32_t x, std::uint32_t y, std::uint32_t seed) {
    std::uint32_t h = x * 374761393u + y * 668265263u + seed * 2246822519u;
    h = (h ^ (h >> 13)) * 1274126177u;
    return h ^ (h >> 16);
}

double unit(std::uint32_t h) {
    return double(h & 0xffffff) / double(0xffffff);
}

// Value noise with period `period` texels (wraps on the texture's size).
double noise(double x, double y, int period, int wrap_x, int wrap_y, std::uint32_t seed) {
    const double fx = x / period, fy = y / period;
    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    const double tx = fx - x0, ty = fy - y0;
    const int cx = std::max(1, wrap_x / period), cy = std::max(1, wrap_y / period);
    auto v = [&](int i, int j) {
        return unit(
            hash(std::uint32_t(((i % cx) + cx) % cx), std::uint32_t(((j % cy) + cy) % cy), seed));
    };
    const double sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
    const double a = v(x0, y0) + (v(x0 + 1, y0) - v(x0, y0)) * sx;
    const double b = v(x0, y0 + 1) + (v(x0 + 1, y0 + 1) - v(x0, y0 + 1)) * sx;
    return a + (b - a) * sy;
}

struct Texel {
    double height;
    double r, g, b;
};

// One texel: which brick, how far from its edge, the bevel, chips and the face.
Texel brick_texel(int x, int y, int w, int h, std::uint32_t seed) {
    const int bw = w / 8, bh = h / 8, mortar = std::max(2, bw / 24);
    const int row = y / bh;
    const int shifted = (x + (row % 2) * bw / 2) % w;
    const int col = shifted / bw;
    const int lx = shifted % bw, ly = y % bh;
    const double edge = std::min({lx, bw - 1 - lx, ly, bh - 1 - ly}) - mortar * 0.5;
    const std::uint32_t id = hash(std::uint32_t(col), std::uint32_t(row), seed);
    // Chips: a few dents near the brick's edges, each a soft disc.
    double chip = 0.0;
    for (int k = 0; k < 3; ++k) {
        const double cx = unit(hash(id, std::uint32_t(k), 1)) * bw;
        const double cy = (unit(hash(id, std::uint32_t(k), 2)) < 0.5 ? 0.0 : 1.0) * bh;
        const double rad = 3.0 + unit(hash(id, std::uint32_t(k), 3)) * bw / 10.0;
        const double d = std::hypot(lx - cx, ly - cy) / rad;
        chip = std::max(chip, d < 1.0 ? (1.0 - d * d) : 0.0);
    }
    const double bevel = std::clamp(edge / (mortar * 1.5), 0.0, 1.0);
    const double face = 0.06 * noise(x, y, 8, w, h, seed) + 0.03 * noise(x, y, 3, w, h, seed + 1);
    const bool in_mortar = edge <= 0.0;
    const double brick_h = std::max(0.0, 0.75 + face - 0.5 * chip) * (bevel * (2.0 - bevel));
    const double height =
        in_mortar ? 0.08 + 0.04 * noise(x, y, 4, w, h, seed + 2) : 0.1 + brick_h * 0.9;
    // Colour: a red-brown per brick, darker in its chips, grey mortar.
    const double tone = 0.75 + 0.35 * unit(id), grain = 0.85 + 0.3 * noise(x, y, 6, w, h, seed + 3);
    Texel t{height, 0, 0, 0};
    if (in_mortar) {
        const double m = 0.62 + 0.1 * noise(x, y, 5, w, h, seed + 4);
        t.r = m, t.g = m * 0.97, t.b = m * 0.92;
    } else {
        const double dark = 1.0 - 0.35 * chip;
        t.r = 0.68 * tone * grain * dark;
        t.g = 0.32 * tone * grain * dark;
        t.b = 0.22 * tone * grain * dark;
    }
    return t;
}

bool write(const std::string& path, int w, int h, int channels, OIIO::TypeDesc type,
           const void* data) {
    auto out = OIIO::ImageOutput::create(path);
    if (!out || !out->open(path, OIIO::ImageSpec(w, h, channels, type)) ||
        !out->write_image(type, data)) {
        std::cerr << "tangent-bricks: cannot write " << path << ": " << OIIO::geterror() << "\n";
        return false;
    }
    return out->close();
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> pos;
    int w = 1024, h = 512;
    std::uint32_t seed = 7;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--size" && i + 1 < argc) {
            const std::string v = argv[++i];
            const auto x = v.find('x');
            w = std::atoi(v.substr(0, x).c_str());
            h = x == std::string::npos ? 0 : std::atoi(v.substr(x + 1).c_str());
        } else if (a == "--seed" && i + 1 < argc) {
            seed = std::uint32_t(std::atoi(argv[++i]));
        } else {
            pos.push_back(a);
        }
    }
    if (pos.size() != 2 || w < 64 || h < 64 || w > 16384 || h > 16384 || w % 16 || h % 8) {
        std::cerr << "usage: tangent-bricks HEIGHT.png DIFFUSE.png [--size WxH (64..16384, W a "
                     "multiple of 16, H of 8)] [--seed N]\n";
        return 2;
    }
    std::vector<std::uint16_t> height(std::size_t(w) * h);
    std::vector<std::uint8_t> diffuse(std::size_t(w) * h * 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const Texel t = brick_texel(x, y, w, h, seed);
            const std::size_t i = std::size_t(y) * w + x;
            height[i] = std::uint16_t(std::lround(std::clamp(t.height, 0.0, 1.0) * 65535.0));
            for (int c = 0; c < 3; ++c) {
                const double v = c == 0 ? t.r : c == 1 ? t.g : t.b;
                diffuse[i * 3 + c] = std::uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
            }
        }
    }
    return write(pos[0], w, h, 1, OIIO::TypeDesc::UINT16, height.data()) &&
                   write(pos[1], w, h, 3, OIIO::TypeDesc::UINT8, diffuse.data())
               ? 0
               : 1;
}
