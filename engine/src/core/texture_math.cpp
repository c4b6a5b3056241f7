#include <tangent/texture_math.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <utility>

namespace tangent {
namespace {

int wrap_or_clamp(int i, int n, EdgeMode edge) {
    if (edge == EdgeMode::Clamp) {
        return std::clamp(i, 0, n - 1);
    }
    const int m = i % n;
    return m < 0 ? m + n : m;
}

glm::vec3 unit_or_flat(glm::dvec3 v) {
    const double len = glm::length(v);
    if (!(len > 1e-12) || !std::isfinite(len)) {
        return {0.0f, 0.0f, 1.0f};
    }
    return glm::vec3(v / len);
}

}  // namespace

NormalField height_to_normals(const HeightField& h, const NormalMapDesc& d) {
    NormalField out;
    out.width = h.width;
    out.height = h.height;
    if (h.width < 1 || h.height < 1 || h.values.size() != std::size_t(h.width) * h.height) {
        out.width = out.height = 0;
        return out;
    }
    out.normals.resize(h.values.size());
    auto H = [&](int x, int y) -> double {
        return h.at(wrap_or_clamp(x, h.width, d.edge), wrap_or_clamp(y, h.height, d.edge));
    };
    for (int y = 0; y < h.height; ++y) {
        for (int x = 0; x < h.width; ++x) {
            double dx = 0.0, drow = 0.0;  // d height / d x (right), d height / d row (down)
            if (d.kernel == HeightKernel::Central) {
                dx = (H(x + 1, y) - H(x - 1, y)) * 0.5;
                drow = (H(x, y + 1) - H(x, y - 1)) * 0.5;
            } else {
                dx = ((H(x + 1, y - 1) + 2.0 * H(x + 1, y) + H(x + 1, y + 1)) -
                      (H(x - 1, y - 1) + 2.0 * H(x - 1, y) + H(x - 1, y + 1))) /
                     8.0;
                drow = ((H(x - 1, y + 1) + 2.0 * H(x, y + 1) + H(x + 1, y + 1)) -
                        (H(x - 1, y - 1) + 2.0 * H(x, y - 1) + H(x + 1, y - 1))) /
                       8.0;
            }
            const double dup = -drow;  // image up is decreasing row
            const double s = d.strength;
            double ny = -s * dup;
            if (d.green == GreenAxis::Down) {
                ny = -ny;
            }
            out.normals[std::size_t(y) * h.width + x] = unit_or_flat({-s * dx, ny, 1.0});
        }
    }
    return out;
}

std::uint8_t encode_snorm8(float v, SnormCentre centre) {
    if (!std::isfinite(v)) {
        v = 0.0f;
    }
    v = std::clamp(v, -1.0f, 1.0f);
    if (centre == SnormCentre::Centre128) {
        return std::uint8_t(128 + int(std::lround(127.0f * v)));
    }
    return std::uint8_t(std::clamp(int(std::lround(127.5f * v + 127.5f)), 0, 255));
}

float decode_snorm8(std::uint8_t c, SnormCentre centre) {
    if (centre == SnormCentre::Centre128) {
        return std::max(-1.0f, (float(c) - 128.0f) / 127.0f);
    }
    return (float(c) - 127.5f) / 127.5f;
}

Image8 encode_normal_map(const NormalField& f, SnormCentre centre) {
    Image8 img;
    img.width = f.width;
    img.height = f.height;
    img.channels = 3;
    img.pixels.resize(std::size_t(f.width) * f.height * 3);
    for (std::size_t i = 0; i < f.normals.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            img.pixels[3 * i + c] = encode_snorm8(f.normals[i][c], centre);
        }
    }
    return img;
}

NormalField decode_normal_map(const Image8& img, float scale, SnormCentre centre) {
    NormalField f;
    if (img.channels < 3) {
        return f;
    }
    f.width = img.width;
    f.height = img.height;
    f.normals.resize(std::size_t(img.width) * img.height);
    const double s = std::isfinite(scale) ? scale : 1.0;
    for (std::size_t i = 0; i < f.normals.size(); ++i) {
        const std::uint8_t* p = img.pixels.data() + i * img.channels;
        const glm::dvec3 v(decode_snorm8(p[0], centre) * s, decode_snorm8(p[1], centre) * s,
                           decode_snorm8(p[2], centre));
        f.normals[i] = unit_or_flat(v);
    }
    return f;
}

namespace {

// The 2x2 box filter of one normal texel of the next level, renormalized unless keep_length: the
// four texels in the order (x, y), (x + 1, y), (x, y + 1), (x + 1, y + 1).
glm::vec3 half_texel(glm::vec3 a0, glm::vec3 a1, glm::vec3 b0, glm::vec3 b1, bool keep_length) {
    glm::dvec3 sum(0.0);
    for (const glm::vec3 t : {a0, a1, b0, b1}) {
        sum += glm::dvec3(t);
    }
    const glm::dvec3 avg = sum * 0.25;
    const double len = glm::length(avg);
    glm::vec3 n = unit_or_flat(avg);
    if (keep_length && len > 1e-12) {
        n *= float(std::min(len, 1.0));
    }
    return n;
}

// One 2x2 box-filtered normal level from a source of w x h unit normals read through `at(x, y)`
// (the last row/column repeats on odd sizes), renormalized unless keep_length.
template <class At>
NormalField half_normals(int w, int h, const At& at, bool keep_length) {
    NormalField dst;
    dst.width = std::max(1, w / 2);
    dst.height = std::max(1, h / 2);
    dst.normals.resize(std::size_t(dst.width) * dst.height);
    for (int y = 0; y < dst.height; ++y) {
        const int y0 = std::min(2 * y, h - 1), y1 = std::min(2 * y + 1, h - 1);
        for (int x = 0; x < dst.width; ++x) {
            const int x0 = std::min(2 * x, w - 1), x1 = std::min(2 * x + 1, w - 1);
            dst.normals[std::size_t(y) * dst.width + x] =
                half_texel(at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1), keep_length);
        }
    }
    return dst;
}

glm::vec3 decode_texel(const std::uint8_t* p, double s, SnormCentre centre) {
    return unit_or_flat(glm::dvec3(decode_snorm8(p[0], centre) * s, decode_snorm8(p[1], centre) * s,
                                   decode_snorm8(p[2], centre)));
}

}  // namespace

NormalField normal_mip_next(const NormalField& src, bool keep_length) {
    return half_normals(
        src.width, src.height, [&](int x, int y) { return src.at(x, y); }, keep_length);
}

NormalField normal_mip_next(const Image8& level0) {
    if (level0.channels < 3 || level0.width < 1 || level0.height < 1) {
        return {};
    }
    return half_normals(
        level0.width, level0.height,
        [&](int x, int y) { return decode_texel(level0.at(x, y), 1.0, SnormCentre::Centre128); },
        false);
}

Image8 renormalize_normal_map(const Image8& img) {
    Image8 out;
    if (img.channels < 3) {
        return out;
    }
    out.width = img.width;
    out.height = img.height;
    out.channels = 3;
    out.pixels.resize(std::size_t(img.width) * img.height * 3);
    for (std::size_t i = 0; i < std::size_t(img.width) * img.height; ++i) {
        const glm::vec3 n =
            decode_texel(img.pixels.data() + i * img.channels, 1.0, SnormCentre::Centre128);
        for (int c = 0; c < 3; ++c) {
            out.pixels[3 * i + std::size_t(c)] = encode_snorm8(n[c], SnormCentre::Centre128);
        }
    }
    return out;
}

namespace {

// stream_normal_mip_chain's levels: each takes its normals a row at a time, encodes them into its
// band (handed on when full or at the level's last row) and halves each pair of rows into the next
// level's row.
class NormalChainStream {
  public:
    NormalChainStream(int w, int h, int band_rows,
                      const std::function<void(const NormalBand&)>& out)
        : band_rows_(band_rows), out_(out) {
        for (;;) {
            levels_.push_back(Level{w, h, 0, {}, {}});
            if (w == 1 && h == 1) {
                break;
            }
            w = std::max(1, w / 2), h = std::max(1, h / 2);
        }
    }

    // Row y of level k's normals; rows come in order.
    void push(std::size_t k, int y, std::vector<glm::vec3> row) {
        Level& l = levels_[k];
        if (l.band.empty()) {
            l.band.resize(std::size_t(std::min(band_rows_, l.height)) * std::size_t(l.width) * 3);
        }
        std::uint8_t* dst = l.band.data() + std::size_t(y - l.band_y) * std::size_t(l.width) * 3;
        for (const glm::vec3& n : row) {
            for (int c = 0; c < 3; ++c) {
                *dst++ = encode_snorm8(n[c], SnormCentre::Centre128);
            }
        }
        if (y + 1 - l.band_y == band_rows_ || y + 1 == l.height) {
            out_(NormalBand{int(k), l.width, l.height, l.band_y, y + 1 - l.band_y, l.band.data()});
            l.band_y = y + 1;
        }
        if (k + 1 == levels_.size()) {
            return;
        }
        // half_normals' rows: 2y and 2y + 1 (the one row twice for a height of 1; an odd height's
        // last row is read by none).
        if (l.height > 1 && y % 2 == 0) {
            l.above = std::move(row);
            return;
        }
        const std::vector<glm::vec3>& a = l.height > 1 ? l.above : row;
        push(k + 1, l.height > 1 ? y / 2 : 0, half_row(a, row, levels_[k + 1].width));
    }

  private:
    struct Level {
        int width = 0, height = 0;
        int band_y = 0;  // the first row of the band being filled
        std::vector<std::uint8_t> band;
        std::vector<glm::vec3> above;  // an even row, waiting for the odd one
    };

    static std::vector<glm::vec3> half_row(const std::vector<glm::vec3>& a,
                                           const std::vector<glm::vec3>& b, int width) {
        const int w = int(a.size());
        std::vector<glm::vec3> out(static_cast<std::size_t>(width));
        for (int x = 0; x < width; ++x) {
            const std::size_t x0 = std::size_t(std::min(2 * x, w - 1));
            const std::size_t x1 = std::size_t(std::min(2 * x + 1, w - 1));
            out[std::size_t(x)] = half_texel(a[x0], a[x1], b[x0], b[x1], false);
        }
        return out;
    }

    int band_rows_;
    const std::function<void(const NormalBand&)>& out_;
    std::vector<Level> levels_;
};

}  // namespace

void stream_normal_mip_chain(const Image8& level0, int band_rows,
                             const std::function<void(const NormalBand&)>& band) {
    if (level0.channels < 3 || level0.width < 1 || level0.height < 1) {
        return;
    }
    NormalChainStream stream(level0.width, level0.height, std::max(1, band_rows), band);
    for (int y = 0; y < level0.height; ++y) {
        std::vector<glm::vec3> row(static_cast<std::size_t>(level0.width));
        for (int x = 0; x < level0.width; ++x) {
            row[std::size_t(x)] = decode_texel(level0.at(x, y), 1.0, SnormCentre::Centre128);
        }
        stream.push(0, y, std::move(row));
    }
}

std::vector<NormalField> normal_mip_chain(const NormalField& level0, bool keep_length) {
    std::vector<NormalField> chain{level0};
    while (chain.back().width > 1 || chain.back().height > 1) {
        chain.push_back(normal_mip_next(chain.back(), keep_length));
    }
    return chain;
}

CubeCoord cube_coord(glm::dvec3 d) {
    const double ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    CubeCoord c;
    double sc = 0.0, tc = 0.0, ma = 1.0;
    if (ax >= ay && ax >= az) {
        ma = ax;
        c.face = d.x >= 0.0 ? 0 : 1;
        sc = d.x >= 0.0 ? -d.z : d.z;
        tc = -d.y;
    } else if (ay >= az) {
        ma = ay;
        c.face = d.y >= 0.0 ? 2 : 3;
        sc = d.x;
        tc = d.y >= 0.0 ? d.z : -d.z;
    } else {
        ma = az;
        c.face = d.z >= 0.0 ? 4 : 5;
        sc = d.z >= 0.0 ? d.x : -d.x;
        tc = -d.y;
    }
    if (!(ma > 0.0) || !std::isfinite(ma)) {
        return {0, 0.5, 0.5};
    }
    c.s = std::clamp((sc / ma + 1.0) * 0.5, 0.0, 1.0);
    c.t = std::clamp((tc / ma + 1.0) * 0.5, 0.0, 1.0);
    return c;
}

glm::dvec3 cube_texel_direction(int face, int i, int j, int size) {
    const double sc = 2.0 * (i + 0.5) / size - 1.0;
    const double tc = 2.0 * (j + 0.5) / size - 1.0;
    switch (face) {
        case 0:
            return {1.0, -tc, -sc};
        case 1:
            return {-1.0, -tc, sc};
        case 2:
            return {sc, 1.0, tc};
        case 3:
            return {sc, -1.0, -tc};
        case 4:
            return {sc, -tc, 1.0};
        default:
            return {-sc, -tc, -1.0};
    }
}

CubeMap make_normalization_cubemap(int size, SnormCentre centre) {
    CubeMap cube;
    cube.size = std::max(1, size);
    for (int f = 0; f < 6; ++f) {
        Image8& img = cube.faces[f];
        img.width = img.height = cube.size;
        img.channels = 3;
        img.pixels.resize(std::size_t(cube.size) * cube.size * 3);
        for (int j = 0; j < cube.size; ++j) {
            for (int i = 0; i < cube.size; ++i) {
                const glm::dvec3 n = glm::normalize(cube_texel_direction(f, i, j, cube.size));
                std::uint8_t* p = img.at(i, j);
                for (int c = 0; c < 3; ++c) {
                    p[c] = encode_snorm8(float(n[c]), centre);
                }
            }
        }
    }
    return cube;
}

glm::vec3 sample_cubemap_nearest(const CubeMap& cube, glm::dvec3 direction, SnormCentre centre) {
    const CubeCoord c = cube_coord(direction);
    const int i = std::clamp(int(c.s * cube.size), 0, cube.size - 1);
    const int j = std::clamp(int(c.t * cube.size), 0, cube.size - 1);
    const std::uint8_t* p = cube.faces[c.face].at(i, j);
    return {decode_snorm8(p[0], centre), decode_snorm8(p[1], centre), decode_snorm8(p[2], centre)};
}

float dot3_combine(const std::uint8_t a[3], const std::uint8_t b[3]) {
    // Exact in integers: 4 sum((a - 127.5)(b - 127.5)) / 255^2 = sum((2a - 255)(2b - 255)) / 255^2.
    int sum = 0;
    for (int c = 0; c < 3; ++c) {
        sum += (2 * int(a[c]) - 255) * (2 * int(b[c]) - 255);
    }
    if (sum <= 0) {
        return 0.0f;
    }
    return std::min(1.0f, float(sum) / (255.0f * 255.0f));
}

namespace {

// color_mip_next where both sides are even: every texel the mean of a 2x2 block, rounded as the
// general loop rounds ((sum + 2) / 4), without its per-texel spans and division.
void halve_even(const Image8& src, Image8& out) {
    const std::size_t c = std::size_t(src.channels), row = std::size_t(src.width) * c;
    for (int y = 0; y < out.height; ++y) {
        const std::uint8_t* a = src.pixels.data() + std::size_t(2 * y) * row;
        const std::uint8_t* b = a + row;
        std::uint8_t* o = out.pixels.data() + std::size_t(y) * std::size_t(out.width) * c;
        for (int x = 0; x < out.width; ++x, a += 2 * c, b += 2 * c, o += c) {
            for (std::size_t k = 0; k < c; ++k) {
                o[k] = std::uint8_t((a[k] + a[c + k] + b[k] + b[c + k] + 2) >> 2);
            }
        }
    }
}

}  // namespace

// One box-filtered level: output texel (x, y) averages the source texels that fall in it, 2x2 for
// even sizes, 3 wide (or tall) for the last texel of an odd size, so no source texel is dropped.
Image8 color_mip_next(const Image8& src) {
    Image8 out;
    out.width = std::max(1, src.width / 2);
    out.height = std::max(1, src.height / 2);
    out.channels = src.channels;
    out.pixels.resize(std::size_t(out.width) * out.height * out.channels);
    if (src.width % 2 == 0 && src.height % 2 == 0 && src.channels > 0 &&
        src.pixels.size() ==
            std::size_t(src.width) * std::size_t(src.height) * std::size_t(src.channels)) {
        halve_even(src, out);
        return out;
    }
    auto span = [](int o, int out_size, int src_size) {
        const int x0 = std::min(2 * o, src_size - 1);
        const int x1 = o == out_size - 1 ? src_size : std::min(2 * o + 2, src_size);
        return std::pair<int, int>{x0, std::max(x1, x0 + 1)};
    };
    for (int y = 0; y < out.height; ++y) {
        const auto [y0, y1] = span(y, out.height, src.height);
        for (int x = 0; x < out.width; ++x) {
            const auto [x0, x1] = span(x, out.width, src.width);
            const int n = (x1 - x0) * (y1 - y0);
            for (int c = 0; c < src.channels; ++c) {
                int sum = 0;
                for (int sy = y0; sy < y1; ++sy) {
                    for (int sx = x0; sx < x1; ++sx) {
                        sum += src.at(sx, sy)[c];
                    }
                }
                out.at(x, y)[c] = std::uint8_t((sum + n / 2) / n);
            }
        }
    }
    return out;
}

Image8 rgb_channels(const Image8& img) {
    Image8 out;
    out.width = img.width;
    out.height = img.height;
    out.channels = 3;
    out.pixels.resize(std::size_t(img.width) * std::size_t(img.height) * 3);
    const std::size_t c = std::size_t(std::max(1, img.channels));
    for (std::size_t i = 0; i < std::size_t(img.width) * std::size_t(img.height); ++i) {
        for (std::size_t k = 0; k < 3; ++k) {
            out.pixels[3 * i + k] = img.pixels[i * c + (c >= 3 ? k : 0)];
        }
    }
    return out;
}

void add_opaque_alpha(Image8& img) {
    if (img.channels != 3) {
        return;
    }
    const std::size_t n = std::size_t(img.width) * std::size_t(img.height);
    img.pixels.resize(n * 4);
    for (std::size_t i = n; i-- > 0;) {  // texel i's 4 bytes start at or after its 3 (4i >= 3i)
        const std::uint8_t r = img.pixels[3 * i], g = img.pixels[3 * i + 1],
                           b = img.pixels[3 * i + 2];
        img.pixels[4 * i] = r, img.pixels[4 * i + 1] = g, img.pixels[4 * i + 2] = b;
        img.pixels[4 * i + 3] = 255;
    }
    img.channels = 4;
}

std::vector<Image8> color_mip_chain(const Image8& level0) {
    std::vector<Image8> chain{level0};
    if (level0.width < 1 || level0.height < 1 || level0.channels < 1) {
        return chain;
    }
    while (chain.back().width > 1 || chain.back().height > 1) {
        chain.push_back(color_mip_next(chain.back()));
    }
    return chain;
}

}  // namespace tangent
