#include <tangent/color.hpp>
#include <tangent/lighting.hpp>
#include <tangent/pbr.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace tangent {

namespace {

std::uint8_t unorm8(double v) {
    return std::uint8_t(std::lround(std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 1.0) * 255.0));
}

// A texture and how it is read; `srgb`: a colour map of an sRGB material, its RGB decoded when
// read.
struct Source {
    const Image8* img = nullptr;
    const TextureMapping* map = nullptr;
    bool srgb = false;
    explicit operator bool() const { return img != nullptr; }
};

bool is_srgb(const MaterialDesc& m) {
    return m.color_encoding == ColorEncoding::Srgb;
}

// A texel's RGB decoded from sRGB (alpha stays linear).
glm::dvec4 decoded(glm::dvec4 t) {
    return {srgb_to_linear(t.r), srgb_to_linear(t.g), srgb_to_linear(t.b), t.a};
}

// A linear 0..1 value as a byte of `srgb` or linear encoding, rounded; the sRGB one through a table
// of 16384 steps (a fifth of a byte at the steepest, near black), for the bakes' inner loops.
std::uint8_t encoded_byte(float v, bool srgb) {
    static const std::array<std::uint8_t, 16384> table = [] {
        std::array<std::uint8_t, 16384> t{};
        for (std::size_t i = 0; i < t.size(); ++i) {
            t[i] = srgb_byte(double(i) / double(t.size() - 1));
        }
        return t;
    }();
    const float c = std::clamp(v, 0.0f, 1.0f);
    return srgb ? table[std::size_t(c * float(table.size() - 1) + 0.5f)]
                : std::uint8_t(int(c * 255.0f + 0.5f));
}

// The lead of a bake: of the candidates `area` gives a texel count (>= 0; absent ones < 0), the
// largest, the first of equals; `end` when none is there.
template <class It, class Area>
It first_largest(It begin, It end, Area area) {
    It best = end;
    double best_area = 0.0;
    for (It it = begin; it != end; ++it) {
        const double a = area(*it);
        if (a >= 0.0 && (best == end || a > best_area)) {
            best = it, best_area = a;
        }
    }
    return best;
}

// The largest of the sources (the first of equals): the bake is made in its texture space.
Source lead_of(std::initializer_list<Source> sources) {
    const auto it = first_largest(sources.begin(), sources.end(), [](const Source& s) {
        return s ? double(s.img->width) * s.img->height : -1.0;
    });
    return it == sources.end() ? Source{} : *it;
}

// A bake: w x h texels in the texture space of `lead` (its transformed coordinates); another
// texture is read at its own mapping of the mesh coordinates that lead there (the lead's transform
// inverted), so textures with different transforms bake right within one tile of the lead. A
// texture on another texCoord is read as if it shared the lead's (load_gltf warns).
struct BakeSpace {
    int w = 1, h = 1;
    TextureMapping lead;
    // The lead's transform inverted: mesh uv = inv (st - offset).
    glm::dmat2 inv{1.0};
    bool invertible = true;
    explicit BakeSpace(Source s) {
        if (!s) {
            return;
        }
        w = s.img->width, h = s.img->height, lead = *s.map;
        const auto [r0, r1] = lead.rows();
        const glm::dmat2 a(r0.x, r1.x, r0.y, r1.y);  // columns
        const double det = glm::determinant(a);
        invertible = std::abs(det) > 1e-12;
        inv = invertible ? glm::inverse(a) : glm::dmat2(1.0);
    }
    // Texel (x, y)'s centre in `map`'s texture space.
    glm::dvec2 at(int x, int y, const TextureMapping& map) const {
        const glm::dvec2 st((x + 0.5) / w, (y + 0.5) / h);
        if (map.same_transform(lead) || !invertible) {
            return st;
        }
        return map.apply(inv * (st - glm::dvec2(lead.offset)));
    }
    // Whether `s` is read texel for texel.
    bool direct(const Source& s) const {
        return s && s.img->width == w && s.img->height == h &&
               (s.map->same_transform(lead) || !invertible);
    }
};

glm::dvec4 texel8(const Image8& img, int x, int y) {
    const std::uint8_t* p = img.at(x, y);
    const int c = img.channels;
    return glm::dvec4(p[0], p[std::min(1, c - 1)], p[std::min(2, c - 1)], c == 4 ? p[3] : 255) /
           255.0;
}

// Texel (x, y) of the bake, read from `s`: directly when it lines up, else at its coordinates
// through its wrap and filter (filtered in linear light where s.srgb, as GL filters an sRGB
// texture); decoded where s.srgb.
glm::dvec4 texel_of(const Source& s, int x, int y, const BakeSpace& b) {
    if (b.direct(s)) {
        const glm::dvec4 t = texel8(*s.img, x, y);
        return s.srgb ? decoded(t) : t;
    }
    const TextureMapping& t = *s.map;
    return sample_at(*s.img, b.at(x, y, t), t.wrap_s, t.wrap_t, t.nearest_mag,
                     s.srgb ? ColorEncoding::Srgb : ColorEncoding::Linear);
}

Image8 blank(int w, int h, int channels) {
    Image8 img;
    img.width = w;
    img.height = h;
    img.channels = channels;
    img.pixels.resize(std::size_t(w) * std::size_t(h) * std::size_t(channels));
    return img;
}

void store(Image8& img, int x, int y, glm::dvec3 v, bool srgb = false) {
    std::uint8_t* p = img.at(x, y);
    if (srgb) {
        p[0] = srgb_byte(v.x), p[1] = srgb_byte(v.y), p[2] = srgb_byte(v.z);
        return;
    }
    p[0] = unorm8(v.x), p[1] = unorm8(v.y), p[2] = unorm8(v.z);
}

double ao_of(const MaterialDesc& m, double occlusion) {
    return 1.0 + double(m.occlusion_strength) * (occlusion - 1.0);
}

// 0..1 to a byte, rounded (v finite).
std::uint8_t byte_of(float v) {
    return std::uint8_t(int(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f));
}

// One texel of the kd / ks bake from base colour (0..1, linear) and metal, rough; kd and ks
// stored sRGB-encoded where `srgb` (the roughness linear).
void kd_ks_texel(const PbrInputs& p, const float* base, float metal, float rough, std::uint8_t* kd,
                 std::uint8_t* ks, bool srgb) {
    for (int c = 0; c < 3; ++c) {
        kd[c] = encoded_byte(base[c] * (1.0f - metal), srgb);
        ks[c] =
            encoded_byte(p.specular ? (*p.specular)[c] : 0.04f + (base[c] - 0.04f) * metal, srgb);
    }
    ks[3] = byte_of(rough);
}

struct Luts {
    float base[3][256], metal[256], rough[256];
    bool srgb = false;  // the base texture's bytes (and the bake's kd and ks) are sRGB
};

// The factors folded into each byte value of the inputs' textures (the base colour's decoded).
Luts luts_of(const PbrInputs& p, bool srgb) {
    Luts lut;
    lut.srgb = srgb;
    for (int v = 0; v < 256; ++v) {
        const float base = srgb ? srgb_decode_table()[std::size_t(v)] : float(v) / 255.0f;
        for (int c = 0; c < 3; ++c) {
            lut.base[c][v] = base * p.base_color[c];
        }
        lut.metal[v] = std::clamp(float(v) / 255.0f * p.metallic, 0.0f, 1.0f);
        lut.rough[v] = std::clamp(float(v) / 255.0f * p.roughness, 0.0f, 1.0f);
    }
    return lut;
}

// Texels [first, last) of bake_direct; returns the sum of their roughness bytes.
std::uint64_t bake_direct_range(const PbrInputs& p, const Image8& bt, const Image8& mt,
                                Image8& kd_map, Image8& ks_map, const Luts& lut, std::size_t first,
                                std::size_t last) {
    const int bc = bt.channels, mc = mt.channels, kc = kd_map.channels;
    const int b1 = std::min(1, bc - 1), b2 = std::min(2, bc - 1);
    const int m_metal = std::min(2, mc - 1), m_rough = std::min(1, mc - 1);
    const std::uint8_t* bp = bt.pixels.data() + first * std::size_t(bc);
    const std::uint8_t* mp = mt.pixels.data() + first * std::size_t(mc);
    std::uint8_t* kp = kd_map.pixels.data() + first * std::size_t(kc);
    std::uint8_t* sp = ks_map.pixels.data() + first * 4;
    std::uint64_t rough_bytes = 0;
    for (std::size_t i = first; i < last; ++i, bp += bc, mp += mc, kp += kc, sp += 4) {
        const float base[3] = {lut.base[0][bp[0]], lut.base[1][bp[b1]], lut.base[2][bp[b2]]};
        kd_ks_texel(p, base, lut.metal[mp[m_metal]], lut.rough[mp[m_rough]], kp, sp, lut.srgb);
        rough_bytes += sp[3];
    }
    return rough_bytes;
}

// The common case of bake_kd_ks: both textures at the bake's size, walked by pointer with the
// factors folded into tables, split over the cores for big bakes (a 2048^2 pair's loop: ~20 ms on
// two cores here; each texel is written by one thread, the sums added in order).
double bake_direct(const PbrInputs& p, const Image8& bt, const Image8& mt, Image8& kd_map,
                   Image8& ks_map, const Luts& lut) {
    const std::size_t n = std::size_t(kd_map.width) * std::size_t(kd_map.height);
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t parts = n >= (std::size_t(1) << 18) ? std::min<std::size_t>(cores, 8) : 1;
    std::vector<std::uint64_t> sums(parts, 0);
    std::vector<std::thread> threads;
    for (std::size_t k = 1; k < parts; ++k) {
        threads.emplace_back([&, k] {
            sums[k] = bake_direct_range(p, bt, mt, kd_map, ks_map, lut, n * k / parts,
                                        n * (k + 1) / parts);
        });
    }
    sums[0] = bake_direct_range(p, bt, mt, kd_map, ks_map, lut, 0, n / parts);
    for (std::thread& t : threads) {
        t.join();
    }
    std::uint64_t rough_bytes = 0;
    for (const std::uint64_t s : sums) {
        rough_bytes += s;
    }
    return double(rough_bytes) / 255.0;
}

// kd into kd_map, ks and roughness into ks_map, in the bake space `b`; returns the sum of the
// roughness. Where a texture lines up with the bake its bytes are read through tables (both:
// bake_direct); otherwise it is sampled at the texel centres (texel_of).
double bake_kd_ks(const PbrInputs& p, const BakeSpace& b, Image8& kd_map, Image8& ks_map,
                  bool srgb) {
    const Luts lut = luts_of(p, srgb);
    const Source bs{p.base_texture.get(), &p.base_uv, srgb};
    const Source ms{p.metal_rough_texture.get(), &p.metal_rough_uv};
    const bool base_direct = b.direct(bs), mr_direct = b.direct(ms);
    if (base_direct && mr_direct) {
        return bake_direct(p, *bs.img, *ms.img, kd_map, ks_map, lut);
    }
    double rough_sum = 0.0;
    for (int y = 0; y < b.h; ++y) {
        for (int x = 0; x < b.w; ++x) {
            float base[3] = {p.base_color.r, p.base_color.g, p.base_color.b};
            if (base_direct) {
                const std::uint8_t* t = bs.img->at(x, y);
                const int c = bs.img->channels;
                base[0] = lut.base[0][t[0]];
                base[1] = lut.base[1][t[std::min(1, c - 1)]];
                base[2] = lut.base[2][t[std::min(2, c - 1)]];
            } else if (bs) {
                const glm::dvec4 t = texel_of(bs, x, y, b);
                for (int c = 0; c < 3; ++c) {
                    base[c] *= float(t[c]);
                }
            }
            float metal = std::clamp(p.metallic, 0.0f, 1.0f);
            float rough = std::clamp(p.roughness, 0.0f, 1.0f);
            if (mr_direct) {
                const std::uint8_t* t = ms.img->at(x, y);
                const int c = ms.img->channels;
                metal = lut.metal[t[std::min(2, c - 1)]];
                rough = lut.rough[t[std::min(1, c - 1)]];
            } else if (ms) {
                const glm::dvec4 t = texel_of(ms, x, y, b);
                metal = std::clamp(float(t.b) * p.metallic, 0.0f, 1.0f);
                rough = std::clamp(float(t.g) * p.roughness, 0.0f, 1.0f);
            }
            kd_ks_texel(p, base, metal, rough, kd_map.at(x, y), ks_map.at(x, y), srgb);
            rough_sum += rough;
        }
    }
    return rough_sum;
}

Source diffuse_source(const MaterialDesc& m) {
    return {m.diffuse_texture.get(), &m.diffuse_uv, is_srgb(m)};
}
Source occlusion_source(const MaterialDesc& m) {
    return {m.occlusion_texture.get(), &m.occlusion_uv};
}
Source emissive_source(const MaterialDesc& m) {
    return {m.emissive_texture.get(), &m.emissive_uv, is_srgb(m)};
}

// Wrapped texel index along one axis of n texels (GL's rules for each mode).
long wrap_index(long i, long n, Wrap w) {
    switch (w) {
        case Wrap::ClampToEdge:
            return std::clamp(i, 0L, n - 1);
        case Wrap::MirroredRepeat: {
            const long k = ((i % (2 * n)) + 2 * n) % (2 * n);
            return k < n ? k : 2 * n - 1 - k;
        }
        default:
            return ((i % n) + n) % n;
    }
}

}  // namespace

double shininess_from_roughness(double r) {
    r = std::isfinite(r) ? std::clamp(r, 0.0, 1.0) : 1.0;
    const double r4 = r * r * r * r;
    return r4 <= 2.0 / 10002.0 ? 10000.0 : std::clamp(2.0 / r4 - 2.0, 1.0, 10000.0);
}

glm::dvec4 sample_at(const Image8& img, glm::dvec2 st, Wrap ws, Wrap wt, bool nearest,
                     ColorEncoding encoding) {
    auto texel = [&](long i, long j) {
        const glm::dvec4 t =
            texel8(img, int(wrap_index(i, img.width, ws)), int(wrap_index(j, img.height, wt)));
        return encoding == ColorEncoding::Srgb ? decoded(t) : t;
    };
    if (nearest) {
        return texel(long(std::floor(st.x * img.width)), long(std::floor(st.y * img.height)));
    }
    const double x = st.x * img.width - 0.5, y = st.y * img.height - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const double ax = x - fx, ay = y - fy;
    const long i = long(fx), j = long(fy);
    return glm::mix(glm::mix(texel(i, j), texel(i + 1, j), ax),
                    glm::mix(texel(i, j + 1), texel(i + 1, j + 1), ax), ay);
}

glm::dvec4 sample_bilinear(const Image8& img, glm::dvec2 uv) {
    return sample_at(img, uv, Wrap::Repeat, Wrap::Repeat, false);
}

glm::dvec4 sample_texture(const Image8& img, const TextureMapping& t, glm::dvec2 uv,
                          ColorEncoding encoding) {
    return sample_at(img, t.apply(uv), t.wrap_s, t.wrap_t, t.nearest_mag, encoding);
}

namespace {

// The ambient term is there (a non-black ambient on a non-black kd); the emissive one is.
bool lit_by_ambient(const MaterialDesc& m, glm::vec3 ambient) {
    return glm::any(glm::greaterThan(ambient, glm::vec3(0.0f))) &&
           glm::any(glm::greaterThan(m.diffuse, glm::vec3(0.0f)));
}
bool glows(const MaterialDesc& m) {
    return glm::any(glm::greaterThan(m.emissive, glm::vec3(0.0f)));
}

// A map's texel count as known without decoding (the tiers ask every frame, and a released map
// must not be decoded for it); a map never decoded is read for its size. -1 without a map.
double known_area(const MapImage& map) {
    if (!map) {
        return -1.0;
    }
    return map.width() > 0 ? double(map.width()) * map.height() : double(map->width) * map->height;
}

}  // namespace

AmbientBakeSplit ambient_bake_split(const MaterialDesc& m) {
    const bool ao = bool(m.occlusion_texture), e = bool(m.emissive_texture);
    int set = 0;
    if (m.diffuse_texture) {
        set = m.diffuse_uv.texcoord;
    } else if (ao && e) {
        set = known_area(m.emissive_texture) > known_area(m.occlusion_texture)
                  ? m.emissive_uv.texcoord
                  : m.occlusion_uv.texcoord;
    } else if (ao || e) {
        set = ao ? m.occlusion_uv.texcoord : m.emissive_uv.texcoord;
    }
    const bool ao_apart = ao && m.occlusion_uv.texcoord != set;
    // ao weights ka kd alone: with it apart, the emissive goes apart too (a constant one as well),
    // out of its reach.
    return {ao_apart, (e && m.emissive_uv.texcoord != set) || (ao_apart && (e || glows(m)))};
}

TextureMapping ambient_emissive_mapping(const MaterialDesc& m, bool with_emissive) {
    // lead_of's rule on the sizes the maps know without decoding, over the maps the bake holds.
    const AmbientBakeSplit apart = ambient_bake_split(m);
    using Map = std::pair<const MapImage*, const TextureMapping*>;
    const Map maps[] = {
        {&m.diffuse_texture, &m.diffuse_uv},
        {apart.occlusion_apart ? nullptr : &m.occlusion_texture, &m.occlusion_uv},
        {apart.emissive_apart || !with_emissive ? nullptr : &m.emissive_texture, &m.emissive_uv}};
    const Map* lead = first_largest(std::begin(maps), std::end(maps), [](const Map& e) {
        return e.first ? known_area(*e.first) : -1.0;
    });
    return lead == std::end(maps) ? TextureMapping{} : *lead->second;
}

bool has_ambient_bake(const MaterialDesc& m, glm::vec3 ambient) {
    return lit_by_ambient(m, ambient) || (glows(m) && !ambient_bake_split(m).emissive_apart);
}

bool has_emissive_pass(const MaterialDesc& m) {
    return glows(m) && ambient_bake_split(m).emissive_apart;
}

std::shared_ptr<const Image8> occlusion_factor_map(const MaterialDesc& m) {
    const std::shared_ptr<const Image8> occ = m.occlusion_texture.pixels();
    if (!occ) {
        return nullptr;
    }
    Image8 out;
    out.width = occ->width;
    out.height = occ->height;
    out.channels = 1;
    out.pixels.resize(std::size_t(out.width) * std::size_t(out.height));
    for (int y = 0; y < out.height; ++y) {
        for (int x = 0; x < out.width; ++x) {
            out.pixels[std::size_t(y) * std::size_t(out.width) + std::size_t(x)] =
                unorm8(ao_of(m, occ->at(x, y)[0] / 255.0));
        }
    }
    return std::make_shared<const Image8>(std::move(out));
}

namespace {

// The inputs' textures, each with the source that decodes it again.
std::array<std::pair<std::shared_ptr<const Image8>*, const std::shared_ptr<const ImageSource>*>, 2>
textures_and_sources(PbrInputs& p) {
    return {{{&p.base_texture, &p.base_source}, {&p.metal_rough_texture, &p.metal_rough_source}}};
}

// Decodes the released textures of `p` back into it; false when one cannot be decoded.
bool decode_released(PbrInputs& p) {
    for (auto [img, src] : textures_and_sources(p)) {
        if (*img || !*src) {
            continue;
        }
        if (img == &p.metal_rough_texture && p.base_source == p.metal_rough_source) {
            *img = p.base_texture;  // one image, decoded once
            continue;
        }
        auto decoded = (*src)->decode();
        if (!decoded) {
            return false;
        }
        *img = std::move(decoded).value();
    }
    return true;
}

}  // namespace

int release_pbr_textures(MaterialDesc& m) {
    int released = 0;
    for (std::optional<PbrInputs>* p : {&m.pbr, &m.resolved_from}) {
        if (!*p) {
            continue;
        }
        for (auto [img, src] : textures_and_sources(**p)) {
            if (*src && *img) {
                *img = nullptr;
                released += p == &m.pbr;
            }
        }
    }
    return released;
}

namespace {

// kd and ks per texel of decoded inputs with at least one texture (resolve_pbr's rule).
struct Baked {
    Image8 kd, ks;
    TextureMapping lead;
    double mean_roughness = 0.0;
};

// MASK and BLEND keep the base texture's alpha (its coverage) in kd's alpha.
bool kd_has_alpha(const PbrInputs& p, AlphaMode mode) {
    return mode != AlphaMode::Opaque && p.base_texture && p.base_texture->channels == 4;
}

// `kd_over` and `ks_over`: the base and metal/rough textures themselves where they are this bake's
// own (decoded for it alone), for kd and ks to be written over them where that can be done texel by
// texel: the texture read texel for texel, with the map's channels (kd's alpha, where it has one,
// then stays as it is), and not one image for both. A 2048^2 pair is 25 MB the bake need not hold
// twice.
Baked bake_pbr(const PbrInputs& p, AlphaMode mode, bool srgb, Source lead,
               Image8* kd_over = nullptr, Image8* ks_over = nullptr) {
    const BakeSpace b(lead);
    const int w = b.w, h = b.h;
    const bool alpha = kd_has_alpha(p, mode);
    const Source bs{p.base_texture.get(), &p.base_uv};
    const Source ms{p.metal_rough_texture.get(), &p.metal_rough_uv};
    const bool two_images = p.metal_rough_texture != p.base_texture;
    auto over = [&](Image8* own, const Source& s, int channels) {
        return own && own == s.img && b.direct(s) && own->channels == channels && two_images;
    };
    const bool kd_in_place = over(kd_over, bs, alpha ? 4 : 3), ks_in_place = over(ks_over, ms, 4);
    Baked out{kd_in_place ? Image8{} : blank(w, h, alpha ? 4 : 3),
              ks_in_place ? Image8{} : blank(w, h, 4), b.lead, 0.0};
    Image8& kd = kd_in_place ? *kd_over : out.kd;
    Image8& ks = ks_in_place ? *ks_over : out.ks;
    const double rough_sum = bake_kd_ks(p, b, kd, ks, srgb);
    if (alpha && !kd_in_place) {
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                kd.at(x, y)[3] = unorm8(texel_of(bs, x, y, b).a);
            }
        }
    }
    if (kd_in_place) {
        out.kd = std::move(*kd_over);
    }
    if (ks_in_place) {
        out.ks = std::move(*ks_over);
    }
    out.mean_roughness = rough_sum / (double(w) * h);
    return out;
}

Source lead_of(const PbrInputs& p) {
    return lead_of(
        {{p.base_texture.get(), &p.base_uv}, {p.metal_rough_texture.get(), &p.metal_rough_uv}});
}

// A decode from `src` that is the caller's own, to bake over, where nothing holds the pixels now
// (`held`) and the source decodes; nothing otherwise (the caller's usual read, with its fallback
// and its error, follows a failure).
std::optional<Image8> own_decode(bool held, const ImageSource* src, bool rgba) {
    if (held || !src) {
        return std::nullopt;
    }
    auto decoded = src->decode_owned(rgba);
    if (!decoded) {
        return std::nullopt;
    }
    return std::move(decoded).value();
}

// The released base colour and metal/rough textures of `p` decoded into it as images of the
// caller's own, for kd and ks to be baked over (bake_pbr; metal/rough with an alpha, ks's
// roughness); null for one the inputs hold (it is theirs), that does not decode (decode_released
// tries again and fails), or that is the base's image too (decode_released shares the base's).
std::array<std::shared_ptr<Image8>, 2> decode_own_inputs(PbrInputs& p) {
    std::array<std::shared_ptr<Image8>, 2> own;
    const bool one_image = p.base_source == p.metal_rough_source;
    for (std::size_t k = 0; k < 2; ++k) {
        auto [img, src] = textures_and_sources(p)[k];
        if (k == 1 && one_image) {
            continue;
        }
        if (std::optional<Image8> decoded = own_decode(*img != nullptr, src->get(), k == 1)) {
            own[k] = std::make_shared<Image8>(std::move(*decoded));
            *img = own[k];
        }
    }
    return own;
}

// kd and ks baked as a pair from the inputs, their decoded textures dropped where they have a
// source (the maps' source must not hold what release_pbr_textures lets go of): the first read of
// either bakes both, and the other waits for its own read or its map's release, so a renderer that
// uploads kd and then ks bakes once.
class PbrBake {
  public:
    PbrBake(const PbrInputs& inputs, AlphaMode mode, bool srgb)
        : inputs_(inputs), mode_(mode), srgb_(srgb) {
        for (auto [img, src] : textures_and_sources(inputs_)) {
            if (*src) {
                *img = nullptr;
            }
        }
    }
    Result<std::shared_ptr<const Image8>> take(bool ks) const {
        std::lock_guard lock(mutex_);
        if (std::shared_ptr<const Image8> ready = std::move(ready_[ks])) {
            return ready;
        }
        PbrInputs p = inputs_;
        const auto [base, metal_rough] = decode_own_inputs(p);
        const Source lead = decode_released(p) ? lead_of(p) : Source{};
        if (!lead) {
            return Error{"the glTF textures it was baked from did not decode"};
        }
        Baked b = bake_pbr(p, mode_, srgb_, lead, base.get(), metal_rough.get());
        auto kd = std::make_shared<const Image8>(std::move(b.kd));
        auto ks_map = std::make_shared<const Image8>(std::move(b.ks));
        ready_[!ks] = ks ? kd : ks_map;
        return ks ? ks_map : kd;
    }
    void drop(bool ks) const {
        std::lock_guard lock(mutex_);
        ready_[ks].reset();
    }

  private:
    PbrInputs inputs_;
    AlphaMode mode_;
    bool srgb_;
    mutable std::mutex mutex_;
    mutable std::shared_ptr<const Image8> ready_[2];  // [0] kd, [1] ks: baked, not read yet
};

// The kd or ks map's source: its half of the pair.
class BakedMap final : public ImageSource {
  public:
    BakedMap(std::shared_ptr<const PbrBake> bake, bool ks) : bake_(std::move(bake)), ks_(ks) {}
    Result<std::shared_ptr<const Image8>> decode() const override { return bake_->take(ks_); }
    std::size_t encoded_bytes() const override { return 0; }  // the inputs' sources hold them
    void released() const override { bake_->drop(ks_); }

  private:
    std::shared_ptr<const PbrBake> bake_;
    bool ks_;
};

// Sum of the roughness over the bake's texels, as bake_kd_ks sums it, without baking: the
// fixed-function tiers' one exponent, known before the maps are made.
double roughness_sum(const PbrInputs& p, const BakeSpace& b) {
    const Luts luts = luts_of(p, false);  // the roughness alone, linear
    const float* lut = luts.rough;
    const Source bs{p.base_texture.get(), &p.base_uv};
    const Source ms{p.metal_rough_texture.get(), &p.metal_rough_uv};
    const bool mr_direct = b.direct(ms);
    const int m_rough = ms ? std::min(1, ms.img->channels - 1) : 0;
    if (b.direct(bs) && mr_direct) {  // bake_direct's sum: the stored bytes
        std::uint64_t bytes = 0;
        for (std::size_t i = 0, n = std::size_t(b.w) * std::size_t(b.h); i < n; ++i) {
            bytes += byte_of(lut[ms.img->pixels[i * std::size_t(ms.img->channels) + m_rough]]);
        }
        return double(bytes) / 255.0;
    }
    double sum = 0.0;
    for (int y = 0; y < b.h; ++y) {
        for (int x = 0; x < b.w; ++x) {
            float rough = std::clamp(p.roughness, 0.0f, 1.0f);
            if (mr_direct) {
                rough = lut[ms.img->at(x, y)[m_rough]];
            } else if (ms) {
                rough = std::clamp(float(texel_of(ms, x, y, b).g) * p.roughness, 0.0f, 1.0f);
            }
            sum += rough;
        }
    }
    return sum;
}

// Where resolve_pbr puts the bake: kd and ks given (eager), or from the pair's source alone, of the
// bake's size.
void set_baked_maps(MaterialDesc& m, const PbrInputs& p, const BakeSpace& b, Baked* baked) {
    auto bake = std::make_shared<const PbrBake>(p, m.alpha_mode, is_srgb(m));
    auto kd_src = std::make_shared<const BakedMap>(bake, false);
    auto ks_src = std::make_shared<const BakedMap>(bake, true);
    m.diffuse_uv = m.specular_uv = b.lead;
    m.diffuse = m.specular = glm::vec3(1.0f);
    if (baked) {
        m.diffuse_texture =
            MapImage(std::make_shared<const Image8>(std::move(baked->kd)), std::move(kd_src));
        m.specular_texture =
            MapImage(std::make_shared<const Image8>(std::move(baked->ks)), std::move(ks_src));
    } else {
        m.diffuse_texture = MapImage::from_source(std::move(kd_src), b.w, b.h,
                                                  kd_has_alpha(p, m.alpha_mode) ? 4 : 3);
        m.specular_texture = MapImage::from_source(std::move(ks_src), b.w, b.h, 4);
    }
    m.roughness_in_specular_alpha = p.metal_rough_texture != nullptr;
}

}  // namespace

std::size_t resolve_pbr(MaterialDesc& m, PbrBakeTime when) {
    if (!m.pbr) {
        return 0;
    }
    const bool decoded = decode_released(*m.pbr);
    m.resolved_from = m.pbr;
    if (!decoded) {
        return 0;  // the maps baked before stay
    }
    const PbrInputs& p = *m.pbr;
    const Source lead = lead_of(p);
    if (!lead) {
        const double metal = std::clamp(double(p.metallic), 0.0, 1.0);
        const glm::dvec3 base(p.base_color);
        const glm::dvec3 ks =
            p.specular ? glm::dvec3(*p.specular) : glm::mix(glm::dvec3(0.04), base, metal);
        m.diffuse = glm::vec3(base * (1.0 - metal)), m.specular = glm::vec3(ks);
        m.diffuse_texture = m.specular_texture = nullptr;
        m.roughness_in_specular_alpha = false;
        m.shininess = float(shininess_from_roughness(p.roughness));
        return 0;
    }
    const BakeSpace space(lead);
    if (when == PbrBakeTime::OnFirstRead) {
        m.shininess =
            float(shininess_from_roughness(roughness_sum(p, space) / (double(space.w) * space.h)));
        set_baked_maps(m, p, space, nullptr);
    } else {
        Baked b = bake_pbr(p, m.alpha_mode, is_srgb(m), lead);
        m.shininess = float(shininess_from_roughness(b.mean_roughness));
        set_baked_maps(m, p, space, &b);
    }
    return std::size_t(m.diffuse_texture.width()) * std::size_t(m.diffuse_texture.height()) *
           std::size_t(m.diffuse_texture.channels() + m.specular_texture.channels());
}

glm::dvec2 SurfaceUv::of(const TextureMapping& t) const {
    return t.texcoord == 1 && has1 ? uv1 : uv0;
}

MaterialSample sample_material(const MaterialDesc& m, const SurfaceUv& at) {
    MaterialSample s;
    s.kd = glm::dvec3(m.diffuse);
    s.ks = glm::dvec3(m.specular);
    s.m = sanitize_shininess(m.shininess);
    s.emissive = glm::dvec3(m.emissive);
    s.kd *= glm::dvec3(at.color);  // COLOR_0 (ks left as it is: exact for dielectrics)
    if (!at.has0) {
        return s;
    }
    // The colour maps in the material's encoding, the occlusion linear.
    const ColorEncoding colour = m.color_encoding;
    auto read = [&](const Image8& img, const TextureMapping& t, ColorEncoding e) {
        return sample_texture(img, t, at.of(t), e);
    };
    if (m.diffuse_texture) {
        s.kd *= glm::dvec3(read(*m.diffuse_texture, m.diffuse_uv, colour));
    }
    if (m.specular_texture) {
        const glm::dvec4 t = read(*m.specular_texture, m.specular_uv, colour);
        s.ks *= glm::dvec3(t);
        if (m.roughness_in_specular_alpha) {
            s.m = shininess_from_roughness(t.a);
        }
    }
    if (m.occlusion_texture) {
        s.ao = ao_of(m, read(*m.occlusion_texture, m.occlusion_uv, ColorEncoding::Linear).r);
    }
    if (m.emissive_texture) {
        s.emissive *= glm::dvec3(read(*m.emissive_texture, m.emissive_uv, colour));
    }
    return s;
}

bool has_ambient_or_emissive(const MaterialDesc& m, glm::vec3 ambient) {
    return lit_by_ambient(m, ambient) || glows(m);
}

std::shared_ptr<const Image8> bake_ambient_emissive(const MaterialDesc& m, glm::vec3 ambient,
                                                    bool own_emissive) {
    if (!has_ambient_bake(m, ambient)) {
        return nullptr;
    }
    const AmbientBakeSplit apart = ambient_bake_split(m);
    const Source kd_src = diffuse_source(m),
                 ao_src = apart.occlusion_apart ? Source{} : occlusion_source(m);
    // BLEND: the coverage rides along in alpha (the pass's blend weight).
    const bool alpha = m.alpha_mode == AlphaMode::Blend && kd_src && kd_src.img->channels == 4;
    // own_emissive: where it lines up the ambient map is written over the emissive's own decode,
    // texel by texel, each read before its write.
    std::optional<Image8> e_own = own_emissive && !apart.emissive_apart
                                      ? own_decode(m.emissive_texture.resident() != nullptr,
                                                   m.emissive_texture.source(), alpha)
                                      : std::nullopt;
    const Source e_src = e_own                  ? Source{&*e_own, &m.emissive_uv, is_srgb(m)}
                         : apart.emissive_apart ? Source{}
                                                : emissive_source(m);
    const BakeSpace b(lead_of({kd_src, ao_src, e_src}));
    const bool over = e_own && b.direct(e_src) && e_own->channels == (alpha ? 4 : 3);
    Image8 out = over ? Image8{} : blank(b.w, b.h, alpha ? 4 : 3);
    Image8& dst = over ? *e_own : out;
    for (int y = 0; y < b.h; ++y) {
        for (int x = 0; x < b.w; ++x) {
            glm::dvec3 kd(m.diffuse), e(apart.emissive_apart ? glm::vec3(0.0f) : m.emissive);
            double ao = 1.0;
            if (kd_src) {
                const glm::dvec4 t = texel_of(kd_src, x, y, b);
                kd *= glm::dvec3(t);
                if (alpha) {
                    dst.at(x, y)[3] = unorm8(t.a);  // the emissive's own alpha is never read
                }
            }
            if (ao_src) {
                ao = ao_of(m, texel_of(ao_src, x, y, b).r);
            }
            if (e_src) {
                e *= glm::dvec3(texel_of(e_src, x, y, b));
            }
            store(dst, x, y, glm::dvec3(ambient) * kd * ao + e, is_srgb(m));
        }
    }
    return std::make_shared<const Image8>(std::move(dst));
}

}  // namespace tangent
