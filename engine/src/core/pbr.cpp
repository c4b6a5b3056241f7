#include <tangent/lighting.hpp>
#include <tangent/pbr.hpp>

#include <algorithm>
#include <cmath>

namespace tangent {

namespace {

std::uint8_t unorm8(double v) {
    return std::uint8_t(std::lround(std::clamp(std::isfinite(v) ? v : 0.0, 0.0, 1.0) * 255.0));
}

const Image8* larger(const Image8* a, const Image8* b) {
    if (!a || !b) {
        return a ? a : b;
    }
    return double(b->width) * b->height > double(a->width) * a->height ? b : a;
}

// Texel (x, y) of a w x h bake, read from `img`: directly when it has that size, else bilinearly at
// the texel's centre.
glm::dvec4 texel_of(const Image8& img, int x, int y, int w, int h) {
    if (img.width == w && img.height == h) {
        const std::uint8_t* p = img.at(x, y);
        const int c = img.channels;
        return glm::dvec4(p[0], p[std::min(1, c - 1)], p[std::min(2, c - 1)], c == 4 ? p[3] : 255) /
               255.0;
    }
    return sample_bilinear(img, {(x + 0.5) / w, (y + 0.5) / h});
}

Image8 blank(int w, int h, int channels) {
    Image8 img;
    img.width = w;
    img.height = h;
    img.channels = channels;
    img.pixels.resize(std::size_t(w) * std::size_t(h) * std::size_t(channels));
    return img;
}

void store(Image8& img, int x, int y, glm::dvec3 v) {
    std::uint8_t* p = img.at(x, y);
    p[0] = unorm8(v.x), p[1] = unorm8(v.y), p[2] = unorm8(v.z);
}

double ao_of(const MaterialDesc& m, double occlusion) {
    return 1.0 + double(m.occlusion_strength) * (occlusion - 1.0);
}

// 0..1 to a byte, rounded (v finite).
std::uint8_t byte_of(float v) {
    return std::uint8_t(int(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f));
}

// One texel of the kd / ks bake from base colour (0..1) and metal, rough.
void kd_ks_texel(const PbrInputs& p, const float* base, float metal, float rough, std::uint8_t* kd,
                 std::uint8_t* ks) {
    for (int c = 0; c < 3; ++c) {
        kd[c] = byte_of(base[c] * (1.0f - metal));
        ks[c] = byte_of(p.specular ? (*p.specular)[c] : 0.04f + (base[c] - 0.04f) * metal);
    }
    ks[3] = byte_of(rough);
}

// The common case of bake_kd_ks: both textures at the bake's size, walked by pointer with the
// factors folded into tables.
double bake_direct(const PbrInputs& p, const Image8& bt, const Image8& mt, Image8& kd_map,
                   Image8& ks_map, const float (&base_lut)[3][256], const float (&metal_lut)[256],
                   const float (&rough_lut)[256]) {
    const std::size_t n = std::size_t(kd_map.width) * std::size_t(kd_map.height);
    const int bc = bt.channels, mc = mt.channels, kc = kd_map.channels;
    const int b1 = std::min(1, bc - 1), b2 = std::min(2, bc - 1);
    const int m_metal = std::min(2, mc - 1), m_rough = std::min(1, mc - 1);
    const std::uint8_t* bp = bt.pixels.data();
    const std::uint8_t* mp = mt.pixels.data();
    std::uint8_t* kp = kd_map.pixels.data();
    std::uint8_t* sp = ks_map.pixels.data();
    std::uint64_t rough_bytes = 0;
    for (std::size_t i = 0; i < n; ++i, bp += bc, mp += mc, kp += kc, sp += 4) {
        const float base[3] = {base_lut[0][bp[0]], base_lut[1][bp[b1]], base_lut[2][bp[b2]]};
        kd_ks_texel(p, base, metal_lut[mp[m_metal]], rough_lut[mp[m_rough]], kp, sp);
        rough_bytes += sp[3];
    }
    return double(rough_bytes) / 255.0;
}

// kd into kd_map, ks and roughness into ks_map, w x h; returns the sum of the roughness. Where a
// texture has the bake's size its bytes are read through tables (both: bake_direct); otherwise it
// is sampled bilinearly at the texel centres.
double bake_kd_ks(const PbrInputs& p, int w, int h, Image8& kd_map, Image8& ks_map) {
    float base_lut[3][256], metal_lut[256], rough_lut[256];
    for (int v = 0; v < 256; ++v) {
        for (int c = 0; c < 3; ++c) {
            base_lut[c][v] = float(v) / 255.0f * p.base_color[c];
        }
        metal_lut[v] = std::clamp(float(v) / 255.0f * p.metallic, 0.0f, 1.0f);
        rough_lut[v] = std::clamp(float(v) / 255.0f * p.roughness, 0.0f, 1.0f);
    }
    const Image8* bt = p.base_texture.get();
    const Image8* mt = p.metal_rough_texture.get();
    const bool base_direct = bt && bt->width == w && bt->height == h;
    const bool mr_direct = mt && mt->width == w && mt->height == h;
    if (base_direct && mr_direct) {
        return bake_direct(p, *bt, *mt, kd_map, ks_map, base_lut, metal_lut, rough_lut);
    }
    double rough_sum = 0.0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            float base[3] = {p.base_color.r, p.base_color.g, p.base_color.b};
            if (base_direct) {
                const std::uint8_t* t = bt->at(x, y);
                const int c = bt->channels;
                base[0] = base_lut[0][t[0]];
                base[1] = base_lut[1][t[std::min(1, c - 1)]];
                base[2] = base_lut[2][t[std::min(2, c - 1)]];
            } else if (bt) {
                const glm::dvec4 t = texel_of(*bt, x, y, w, h);
                for (int c = 0; c < 3; ++c) {
                    base[c] *= float(t[c]);
                }
            }
            float metal = std::clamp(p.metallic, 0.0f, 1.0f);
            float rough = std::clamp(p.roughness, 0.0f, 1.0f);
            if (mr_direct) {
                const std::uint8_t* t = mt->at(x, y);
                const int c = mt->channels;
                metal = metal_lut[t[std::min(2, c - 1)]];
                rough = rough_lut[t[std::min(1, c - 1)]];
            } else if (mt) {
                const glm::dvec4 t = texel_of(*mt, x, y, w, h);
                metal = std::clamp(float(t.b) * p.metallic, 0.0f, 1.0f);
                rough = std::clamp(float(t.g) * p.roughness, 0.0f, 1.0f);
            }
            kd_ks_texel(p, base, metal, rough, kd_map.at(x, y), ks_map.at(x, y));
            rough_sum += rough;
        }
    }
    return rough_sum;
}

}  // namespace

double shininess_from_roughness(double r) {
    r = std::isfinite(r) ? std::clamp(r, 0.0, 1.0) : 1.0;
    const double r4 = r * r * r * r;
    return r4 <= 2.0 / 10002.0 ? 10000.0 : std::clamp(2.0 / r4 - 2.0, 1.0, 10000.0);
}

glm::dvec4 sample_bilinear(const Image8& img, glm::dvec2 uv) {
    const double x = uv.x * img.width - 0.5, y = uv.y * img.height - 0.5;
    const double fx = std::floor(x), fy = std::floor(y);
    const double ax = x - fx, ay = y - fy;
    auto texel = [&](long i, long j) {
        i = ((i % img.width) + img.width) % img.width;
        j = ((j % img.height) + img.height) % img.height;
        const std::uint8_t* p = img.at(int(i), int(j));
        const int c = img.channels;
        return glm::dvec4(p[0], p[std::min(1, c - 1)], p[std::min(2, c - 1)], c == 4 ? p[3] : 255) /
               255.0;
    };
    const long i = long(fx), j = long(fy);
    return glm::mix(glm::mix(texel(i, j), texel(i + 1, j), ax),
                    glm::mix(texel(i, j + 1), texel(i + 1, j + 1), ax), ay);
}

std::size_t resolve_pbr(MaterialDesc& m) {
    if (!m.pbr) {
        return 0;
    }
    m.resolved_from = m.pbr;
    const PbrInputs& p = *m.pbr;
    const glm::dvec3 base_color(p.base_color);
    auto kd_ks = [&](glm::dvec3 base, double metal, glm::dvec3& kd, glm::dvec3& ks) {
        kd = base * (1.0 - metal);
        ks = p.specular ? glm::dvec3(*p.specular) : glm::mix(glm::dvec3(0.04), base, metal);
    };
    const Image8* size = larger(p.base_texture.get(), p.metal_rough_texture.get());
    if (!size) {
        glm::dvec3 kd, ks;
        kd_ks(base_color, std::clamp(double(p.metallic), 0.0, 1.0), kd, ks);
        m.diffuse = glm::vec3(kd), m.specular = glm::vec3(ks);
        m.diffuse_texture = m.specular_texture = nullptr;
        m.roughness_in_specular_alpha = false;
        m.shininess = float(shininess_from_roughness(p.roughness));
        return 0;
    }
    const int w = size->width, h = size->height;
    // MASK keeps the base texture's alpha (its coverage) in kd's alpha.
    const bool alpha =
        m.alpha_mode == AlphaMode::Mask && p.base_texture && p.base_texture->channels == 4;
    Image8 kd_map = blank(w, h, alpha ? 4 : 3), ks_map = blank(w, h, 4);
    const double rough_sum = bake_kd_ks(p, w, h, kd_map, ks_map);
    if (alpha) {
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                kd_map.at(x, y)[3] = unorm8(texel_of(*p.base_texture, x, y, w, h).a);
            }
        }
    }
    m.diffuse = m.specular = glm::vec3(1.0f);
    m.diffuse_texture = std::make_shared<const Image8>(std::move(kd_map));
    m.specular_texture = std::make_shared<const Image8>(std::move(ks_map));
    m.roughness_in_specular_alpha = p.metal_rough_texture != nullptr;
    m.shininess = float(shininess_from_roughness(rough_sum / (double(w) * h)));
    return m.diffuse_texture->pixels.size() + m.specular_texture->pixels.size();
}

MaterialSample sample_material(const MaterialDesc& m, glm::dvec2 uv, bool has_uv) {
    MaterialSample s;
    s.kd = glm::dvec3(m.diffuse);
    s.ks = glm::dvec3(m.specular);
    s.m = sanitize_shininess(m.shininess);
    s.emissive = glm::dvec3(m.emissive);
    if (!has_uv) {
        return s;
    }
    if (m.diffuse_texture) {
        s.kd *= glm::dvec3(sample_bilinear(*m.diffuse_texture, uv));
    }
    if (m.specular_texture) {
        const glm::dvec4 t = sample_bilinear(*m.specular_texture, uv);
        s.ks *= glm::dvec3(t);
        if (m.roughness_in_specular_alpha) {
            s.m = shininess_from_roughness(t.a);
        }
    }
    if (m.occlusion_texture) {
        s.ao = ao_of(m, sample_bilinear(*m.occlusion_texture, uv).r);
    }
    if (m.emissive_texture) {
        s.emissive *= glm::dvec3(sample_bilinear(*m.emissive_texture, uv));
    }
    return s;
}

std::shared_ptr<const Image8> bake_diffuse_ao(const MaterialDesc& m) {
    if (!m.occlusion_texture) {
        return nullptr;
    }
    const Image8* size = larger(m.diffuse_texture.get(), m.occlusion_texture.get());
    const int w = size->width, h = size->height;
    const bool alpha = m.diffuse_texture && m.diffuse_texture->channels == 4;  // MASK coverage
    Image8 out = blank(w, h, alpha ? 4 : 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const glm::dvec4 kd =
                m.diffuse_texture ? texel_of(*m.diffuse_texture, x, y, w, h) : glm::dvec4(1.0);
            store(out, x, y,
                  glm::dvec3(kd) * ao_of(m, texel_of(*m.occlusion_texture, x, y, w, h).r));
            if (alpha) {
                out.at(x, y)[3] = unorm8(kd.a);
            }
        }
    }
    return std::make_shared<const Image8>(std::move(out));
}

bool has_ambient_or_emissive(const MaterialDesc& m, glm::vec3 ambient) {
    const bool ambient_on = glm::any(glm::greaterThan(ambient, glm::vec3(0.0f))) &&
                            glm::any(glm::greaterThan(m.diffuse, glm::vec3(0.0f)));
    return ambient_on || glm::any(glm::greaterThan(m.emissive, glm::vec3(0.0f)));
}

std::shared_ptr<const Image8> bake_ambient_emissive(const MaterialDesc& m, glm::vec3 ambient) {
    if (!has_ambient_or_emissive(m, ambient)) {
        return nullptr;
    }
    const Image8* size = larger(larger(m.diffuse_texture.get(), m.occlusion_texture.get()),
                                m.emissive_texture.get());
    const int w = size ? size->width : 1, h = size ? size->height : 1;
    Image8 out = blank(w, h, 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            glm::dvec3 kd(m.diffuse), e(m.emissive);
            double ao = 1.0;
            if (m.diffuse_texture) {
                kd *= glm::dvec3(texel_of(*m.diffuse_texture, x, y, w, h));
            }
            if (m.occlusion_texture) {
                ao = ao_of(m, texel_of(*m.occlusion_texture, x, y, w, h).r);
            }
            if (m.emissive_texture) {
                e *= glm::dvec3(texel_of(*m.emissive_texture, x, y, w, h));
            }
            store(out, x, y, glm::dvec3(ambient) * kd * ao + e);
        }
    }
    return std::make_shared<const Image8>(std::move(out));
}

}  // namespace tangent
