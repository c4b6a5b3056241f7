#include <tangent/environment.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

namespace tangent {

namespace {

constexpr float kPi = 3.14159265358979323846f;

float luminance(glm::vec3 c) {
    return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}

// Face coordinates of texel centre x in a face `size` texels wide: (x + 0.5) / size * 2 - 1.
float face_coord(int x, int size) {
    return (float(x) + 0.5f) / float(size) * 2.0f - 1.0f;
}

// Calls fn(face, x, y, direction) for every texel of a cube of `size`, the faces split over the
// machine's threads (each face is written by one thread).
template <class F>
void each_texel_parallel(int size, F&& fn) {
    const unsigned threads = std::clamp(std::thread::hardware_concurrency(), 1u, 6u);
    auto work = [&](unsigned first) {
        for (int f = int(first); f < 6; f += int(threads)) {
            for (int y = 0; y < size; ++y) {
                for (int x = 0; x < size; ++x) {
                    fn(f, x, y, cube_direction(f, face_coord(x, size), face_coord(y, size)));
                }
            }
        }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) {
        pool.emplace_back(work, t);
    }
    work(0);
    for (std::thread& t : pool) {
        t.join();
    }
}

EnvironmentCube blank_cube(int size) {
    EnvironmentCube c;
    c.size = size;
    for (auto& face : c.faces) {
        face.assign(std::size_t(size) * std::size_t(size), glm::vec3(0.0f));
    }
    return c;
}

// Real SH basis, bands 0-2, at unit n.
std::array<float, 9> sh_basis(glm::vec3 n) {
    return {0.282095f,
            0.488603f * n.y,
            0.488603f * n.z,
            0.488603f * n.x,
            1.092548f * n.x * n.y,
            1.092548f * n.y * n.z,
            0.315392f * (3.0f * n.z * n.z - 1.0f),
            1.092548f * n.x * n.z,
            0.546274f * (n.x * n.x - n.y * n.y)};
}

Status check_texels(const ImageRgbF& image, const std::string& name) {
    if (image.width < 1 || image.height < 1 ||
        image.texels.size() != std::size_t(image.width) * std::size_t(image.height)) {
        return Error{name + ": the environment image is empty (" + std::to_string(image.width) +
                     "x" + std::to_string(image.height) + ")"};
    }
    for (std::size_t i = 0; i < image.texels.size(); ++i) {
        const glm::vec3 c = image.texels[i];
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(c[k]) || c[k] < 0.0f) {
                return Error{name + ": texel (" + std::to_string(i % std::size_t(image.width)) +
                             ", " + std::to_string(i / std::size_t(image.width)) + ") is " +
                             (std::isfinite(c[k]) ? "negative" : "NaN or infinite") +
                             "; an environment holds radiance, finite and >= 0"};
            }
        }
    }
    return Ok{};
}

glm::vec3 bilinear(const ImageRgbF& img, float u, float v) {
    const float x = u * float(img.width) - 0.5f, y = v * float(img.height) - 0.5f;
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const float fx = x - float(x0), fy = y - float(y0);
    auto texel = [&](int xi, int yi) {
        xi = ((xi % img.width) + img.width) % img.width;  // wraps in longitude
        yi = std::clamp(yi, 0, img.height - 1);
        return img.texels[std::size_t(yi) * std::size_t(img.width) + std::size_t(xi)];
    };
    return glm::mix(glm::mix(texel(x0, y0), texel(x0 + 1, y0), fx),
                    glm::mix(texel(x0, y0 + 1), texel(x0 + 1, y0 + 1), fx), fy);
}

// A soft light: 1 at its centre, falling off as exp(-(1 - cos angle) / (1 - cos radius)).
float soft_light(glm::vec3 d, glm::vec3 centre, float radius) {
    return std::exp(-(1.0f - glm::dot(d, glm::normalize(centre))) / (1.0f - std::cos(radius)));
}

glm::vec3 studio_radiance(glm::vec3 d) {
    glm::vec3 c;
    if (d.y >= 0.0f) {
        c = glm::mix(glm::vec3(0.85f, 0.87f, 0.9f), glm::vec3(0.55f, 0.62f, 0.75f), std::sqrt(d.y));
    } else {
        c = glm::mix(glm::vec3(0.45f, 0.43f, 0.4f), glm::vec3(0.2f, 0.19f, 0.18f), std::sqrt(-d.y));
    }
    c += glm::vec3(1.0f, 0.97f, 0.92f) * 12.0f * soft_light(d, {-0.5f, 0.7f, 0.6f}, 0.3f);
    c += glm::vec3(0.9f, 0.95f, 1.0f) * 3.0f * soft_light(d, {0.9f, 0.25f, 0.35f}, 0.45f);
    c += glm::vec3(1.0f, 1.0f, 1.0f) * 6.0f * soft_light(d, {0.2f, 0.45f, -0.85f}, 0.3f);
    return c;
}

// Hammersley point i of n: (i / n, radical inverse of i in base 2).
glm::vec2 hammersley(std::uint32_t i, std::uint32_t n) {
    std::uint32_t b = i;
    b = (b << 16u) | (b >> 16u);
    b = ((b & 0x55555555u) << 1u) | ((b & 0xAAAAAAAAu) >> 1u);
    b = ((b & 0x33333333u) << 2u) | ((b & 0xCCCCCCCCu) >> 2u);
    b = ((b & 0x0F0F0F0Fu) << 4u) | ((b & 0xF0F0F0F0u) >> 4u);
    b = ((b & 0x00FF00FFu) << 8u) | ((b & 0xFF00FF00u) >> 8u);
    return {(float(i) + 0.5f) / float(n), float(b) * 2.3283064365386963e-10f};
}

// The chain of `cube` at fractional mip `lod` along `dir` (trilinear).
glm::vec3 sample_chain(const std::vector<EnvironmentCube>& chain, glm::vec3 dir, float lod) {
    lod = std::clamp(lod, 0.0f, float(chain.size() - 1));
    const int l0 = int(lod);
    const int l1 = std::min(l0 + 1, int(chain.size()) - 1);
    return glm::mix(sample_cube(chain[std::size_t(l0)], dir),
                    sample_cube(chain[std::size_t(l1)], dir), lod - float(l0));
}

// Calls fn(radiance, direction, solid angle) for every texel of `cube`, face by face, row by row
// (one thread: the sums over it come out the same every time).
template <class F>
void each_texel(const EnvironmentCube& cube, F&& fn) {
    for (int f = 0; f < 6; ++f) {
        for (int y = 0; y < cube.size; ++y) {
            for (int x = 0; x < cube.size; ++x) {
                fn(cube.at(f, x, y),
                   cube_direction(f, face_coord(x, cube.size), face_coord(y, cube.size)),
                   cube_texel_solid_angle(cube.size, x, y));
            }
        }
    }
}

// The sum over every texel of radiance x max(0, d.axis)^power x its solid angle.
glm::dvec3 integrate_cosine_power(const EnvironmentCube& cube, glm::vec3 axis, float power) {
    glm::dvec3 sum(0.0);
    each_texel(cube, [&](glm::vec3 radiance, glm::vec3 d, float solid_angle) {
        const float c = glm::dot(d, axis);
        if (c > 0.0f) {
            sum += glm::dvec3(radiance) * double(std::pow(c, power) * solid_angle);
        }
    });
    return sum;
}

}  // namespace

glm::vec3 cube_direction(int face, float s, float t) {
    glm::vec3 d;
    switch (face) {
        case 0:
            d = {1.0f, -t, -s};
            break;
        case 1:
            d = {-1.0f, -t, s};
            break;
        case 2:
            d = {s, 1.0f, t};
            break;
        case 3:
            d = {s, -1.0f, -t};
            break;
        case 4:
            d = {s, -t, 1.0f};
            break;
        default:
            d = {-s, -t, -1.0f};
            break;
    }
    return glm::normalize(d);
}

float cube_texel_solid_angle(int size, int x, int y) {
    auto area = [](float a, float b) { return std::atan2(a * b, std::sqrt(a * a + b * b + 1.0f)); };
    const float inv = 2.0f / float(size);
    const float x0 = float(x) * inv - 1.0f, x1 = x0 + inv;
    const float y0 = float(y) * inv - 1.0f, y1 = y0 + inv;
    return area(x0, y0) - area(x0, y1) - area(x1, y0) + area(x1, y1);
}

glm::vec3 sample_cube(const EnvironmentCube& cube, glm::vec3 d) {
    const glm::vec3 a = glm::abs(d);
    if (!(std::max({a.x, a.y, a.z}) > 0.0f) || !std::isfinite(a.x + a.y + a.z) || cube.size < 1) {
        return glm::vec3(0.0f);  // no direction (0, NaN or infinite): nothing is seen
    }
    int face;
    float sc, tc, ma;
    if (a.x >= a.y && a.x >= a.z) {
        face = d.x >= 0 ? 0 : 1, ma = a.x, sc = d.x >= 0 ? -d.z : d.z, tc = -d.y;
    } else if (a.y >= a.z) {
        face = d.y >= 0 ? 2 : 3, ma = a.y, sc = d.x, tc = d.y >= 0 ? d.z : -d.z;
    } else {
        face = d.z >= 0 ? 4 : 5, ma = a.z, sc = d.z >= 0 ? d.x : -d.x, tc = -d.y;
    }
    const int n = cube.size;
    const float x = (sc / ma + 1.0f) * 0.5f * float(n) - 0.5f;
    const float y = (tc / ma + 1.0f) * 0.5f * float(n) - 0.5f;
    const int x0 = std::clamp(int(std::floor(x)), 0, n - 1),
              y0 = std::clamp(int(std::floor(y)), 0, n - 1);
    const int x1 = std::min(x0 + 1, n - 1), y1 = std::min(y0 + 1, n - 1);
    const float fx = std::clamp(x - float(x0), 0.0f, 1.0f),
                fy = std::clamp(y - float(y0), 0.0f, 1.0f);
    return glm::mix(glm::mix(cube.at(face, x0, y0), cube.at(face, x1, y0), fx),
                    glm::mix(cube.at(face, x0, y1), cube.at(face, x1, y1), fx), fy);
}

EnvironmentCube downsample_cube(const EnvironmentCube& cube) {
    if (cube.size <= 1) {
        return cube;
    }
    EnvironmentCube out = blank_cube(cube.size / 2);
    for (int f = 0; f < 6; ++f) {
        for (int y = 0; y < out.size; ++y) {
            for (int x = 0; x < out.size; ++x) {
                out.at(f, x, y) =
                    0.25f * (cube.at(f, 2 * x, 2 * y) + cube.at(f, 2 * x + 1, 2 * y) +
                             cube.at(f, 2 * x, 2 * y + 1) + cube.at(f, 2 * x + 1, 2 * y + 1));
            }
        }
    }
    return out;
}

EnvironmentCube resample_cube(const EnvironmentCube& cube, int size) {
    size = std::max(size, 1);
    if (cube.size == size) {
        return cube;
    }
    if (cube.size >= 2 * size) {
        return resample_cube(downsample_cube(cube), size);
    }
    EnvironmentCube out = blank_cube(size);
    each_texel_parallel(
        size, [&](int f, int x, int y, glm::vec3 d) { out.at(f, x, y) = sample_cube(cube, d); });
    return out;
}

Result<EnvironmentCube> cube_from_equirect(const ImageRgbF& image, int size,
                                           const std::string& name) {
    if (auto st = check_texels(image, name); !st) {
        return Error{st.error()};
    }
    EnvironmentCube out = blank_cube(std::max(size, 1));
    each_texel_parallel(out.size, [&](int f, int x, int y, glm::vec3 d) {
        const float u = 0.5f + std::atan2(d.x, -d.z) / (2.0f * kPi);
        const float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / kPi;
        out.at(f, x, y) = bilinear(image, u, v);
    });
    return out;
}

Result<EnvironmentCube> cube_from_faces(const std::array<ImageRgbF, 6>& faces,
                                        const std::string& name) {
    EnvironmentCube out;
    out.size = faces[0].width;
    for (int f = 0; f < 6; ++f) {
        const ImageRgbF& img = faces[std::size_t(f)];
        if (auto st = check_texels(img, name + " face " + std::to_string(f)); !st) {
            return Error{st.error()};
        }
        if (img.width != img.height || img.width != out.size) {
            return Error{name + ": face " + std::to_string(f) + " is " + std::to_string(img.width) +
                         "x" + std::to_string(img.height) +
                         "; every face must be the same square (" + std::to_string(out.size) + "x" +
                         std::to_string(out.size) + ")"};
        }
        out.faces[std::size_t(f)] = img.texels;
    }
    return out;
}

EnvironmentCube studio_environment(int size) {
    EnvironmentCube out = blank_cube(std::max(size, 1));
    each_texel_parallel(
        out.size, [&](int f, int x, int y, glm::vec3 d) { out.at(f, x, y) = studio_radiance(d); });
    // The level rule: scaled so that the mean radiance over all directions is kStudioMeanRadiance.
    double sum = 0.0;
    each_texel(out, [&](glm::vec3 radiance, glm::vec3, float solid_angle) {
        sum += double(luminance(radiance)) * solid_angle;
    });
    const float scale = float(double(kStudioMeanRadiance) * 4.0 * double(kPi) / sum);
    for (auto& face : out.faces) {
        for (glm::vec3& c : face) {
            c *= scale;
        }
    }
    return out;
}

glm::vec3 ShIrradiance::at(glm::vec3 n) const {
    const auto y = sh_basis(n);
    glm::vec3 e(0.0f);
    for (std::size_t i = 0; i < 9; ++i) {
        e += coefficients[i] * y[i];
    }
    return glm::max(e, glm::vec3(0.0f));
}

ShIrradiance project_irradiance(const EnvironmentCube& cube) {
    std::array<glm::dvec3, 9> l{};
    each_texel(cube, [&](glm::vec3 radiance, glm::vec3 d, float solid_angle) {
        const auto basis = sh_basis(d);
        const glm::dvec3 w = glm::dvec3(radiance) * double(solid_angle);
        for (std::size_t i = 0; i < 9; ++i) {
            l[i] += w * double(basis[i]);
        }
    });
    // The clamped cosine's convolution, per band, over pi: A_l / pi = 1, 2/3, 1/4.
    const double band[9] = {1.0, 2.0 / 3, 2.0 / 3, 2.0 / 3, 0.25, 0.25, 0.25, 0.25, 0.25};
    ShIrradiance sh;
    for (std::size_t i = 0; i < 9; ++i) {
        sh.coefficients[i] = glm::vec3(l[i] * band[i]);
    }
    return sh;
}

float key_light_intensity(const ShIrradiance& irradiance) {
    constexpr int kSteps = 32;
    float brightest = 0.0f;
    for (int f = 0; f < 6; ++f) {
        for (int y = 0; y < kSteps; ++y) {
            for (int x = 0; x < kSteps; ++x) {
                const glm::vec3 d = cube_direction(f, (float(x) + 0.5f) / kSteps * 2.0f - 1.0f,
                                                   (float(y) + 0.5f) / kSteps * 2.0f - 1.0f);
                const glm::vec3 e = irradiance.at(glm::normalize(d));
                brightest = std::max({brightest, e.r, e.g, e.b});
            }
        }
    }
    return std::max(0.0f, kRigHeadroom - brightest);
}

glm::vec3 integrate_irradiance(const EnvironmentCube& cube, glm::vec3 n) {
    return glm::vec3(integrate_cosine_power(cube, n, 1.0f) / double(kPi));
}

float PrefilteredEnvironment::exponent(int level) {
    return kTopExponent / std::pow(4.0f, float(level));
}

float PrefilteredEnvironment::level_for(float m) const {
    const float l = std::log(kTopExponent / std::max(m, 1e-3f)) / std::log(4.0f);
    return std::clamp(l, 0.0f, float(levels.size()) - 1.0f);
}

glm::vec3 PrefilteredEnvironment::sample(glm::vec3 dir, float m) const {
    return sample_chain(levels, dir, level_for(m));
}

PrefilteredEnvironment prefilter_environment(const EnvironmentCube& cube, int levels, int samples) {
    std::vector<EnvironmentCube> chain = {cube};
    while (chain.back().size > 1) {
        chain.push_back(downsample_cube(chain.back()));
    }
    const float texel_solid_angle = 4.0f * kPi / (6.0f * float(cube.size) * float(cube.size));
    PrefilteredEnvironment out;
    for (int k = 0; k < std::max(levels, 1); ++k) {
        const float phong = PrefilteredEnvironment::exponent(k) / 4.0f;
        // Wider lobes on fewer texels take more samples: samples x 4^k (at most 1024), so each
        // level above the smallest size costs about the same.
        const auto n_samples =
            std::uint32_t(std::min(std::max(samples, 1) << std::min(2 * k, 10), 1024));
        EnvironmentCube level =
            blank_cube(std::min(cube.size, std::max(cube.size >> k, kMinLevelSize)));
        // The lobe's sample set is the same around every texel's direction: its tangent-frame
        // coordinates and source mip, worked out once per level (x, y, z, lod).
        std::vector<glm::vec4> lobe(n_samples);
        for (std::uint32_t i = 0; i < n_samples; ++i) {
            const glm::vec2 h = hammersley(i, n_samples);
            const float cos_t = std::pow(h.x, 1.0f / (phong + 1.0f));
            const float sin_t = std::sqrt(std::max(0.0f, 1.0f - cos_t * cos_t));
            const float phi = 2.0f * kPi * h.y;
            const float pdf = (phong + 1.0f) / (2.0f * kPi) * std::pow(cos_t, phong);
            lobe[i] =
                glm::vec4(sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t,
                          0.5f * std::log2(1.0f / (float(n_samples) * pdf * texel_solid_angle)));
        }
        each_texel_parallel(level.size, [&](int f, int x, int y, glm::vec3 r) {
            const glm::vec3 up = std::abs(r.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
            const glm::vec3 t = glm::normalize(glm::cross(up, r)), b = glm::cross(r, t);
            glm::vec3 sum(0.0f);
            for (const glm::vec4& s : lobe) {
                sum += sample_chain(chain, t * s.x + b * s.y + r * s.z, s.w);
            }
            level.at(f, x, y) = sum / float(n_samples);
        });
        out.levels.push_back(std::move(level));
    }
    return out;
}

glm::vec3 integrate_phong_lobe(const EnvironmentCube& cube, glm::vec3 dir, float phong) {
    return glm::vec3(integrate_cosine_power(cube, dir, phong) * double(phong + 1.0f) /
                     (2.0 * double(kPi)));
}

glm::mat3 environment_from_world(float rotation) {
    // Turning the environment by +rotation turns world directions by -rotation into it.
    return glm::mat3(glm::rotate(glm::mat4(1.0f), -rotation, glm::vec3(0.0f, 1.0f, 0.0f)));
}

PreparedEnvironment prepare_environment(const EnvironmentCube& cube, std::string name, int levels) {
    using clock = std::chrono::steady_clock;
    PreparedEnvironment out;
    out.name = std::move(name);
    const auto t0 = clock::now();
    out.irradiance = project_irradiance(cube);
    const auto t1 = clock::now();
    out.reflection = prefilter_environment(cube, levels);
    out.sh_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    out.prefilter_ms = std::chrono::duration<double, std::milli>(clock::now() - t1).count();
    return out;
}

glm::vec3 environment_term(const PreparedEnvironment& env, glm::vec3 n, glm::vec3 v, glm::vec3 kd,
                           glm::vec3 ks, float m) {
    const float c = std::clamp(glm::dot(n, v), 0.0f, 1.0f);
    const glm::vec3 f = ks + (glm::vec3(1.0f) - ks) * std::pow(1.0f - c, 5.0f);
    const glm::vec3 r = 2.0f * glm::dot(n, v) * n - v;
    return kd * env.irradiance.at(n) + f * env.reflection.sample(r, m);
}

}  // namespace tangent
