#include <tangent/lighting.hpp>
#include <tangent/texture_math.hpp>
#include <tangent/three_spheres.hpp>

#include "reference_common.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace tangent {
namespace {

constexpr double kPi = std::numbers::pi;

// Sphere surface P(u,v) = r (sinθ cosφ, cosθ, -sinθ sinφ), φ = 2πu, θ = πv (as make_uv_sphere).
struct SurfaceFrame {
    glm::dvec3 pu, pv, n;
};
SurfaceFrame sphere_frame(double u, double v) {
    const double phi = 2.0 * kPi * u, theta = kPi * v;
    const double st = std::sin(theta), ct = std::cos(theta), sp = std::sin(phi), cp = std::cos(phi);
    SurfaceFrame f;
    f.n = {st * cp, ct, -st * sp};
    f.pu = glm::dvec3(-st * sp, 0.0, -st * cp) * (2.0 * kPi);
    f.pv = glm::dvec3(ct * cp, -st, -ct * sp) * kPi;
    return f;
}

// Outward perturbed normal (unnormalized) of the bumped sphere at (u, v). Eq. 2 takes N = Pu x Pv
// as the outward normal; with u east and v south that cross product points inward, so the surface
// is handed to it as P(u, -v): Pv -> -Pv, bv -> -bv.
glm::dvec3 bumped_normal(double amp, double u, double v) {
    const SurfaceFrame f = sphere_frame(u, v);
    const BumpSample b = scene_bump(amp, u, v);
    return perturbed_normal(f.pu, -f.pv, b.bu, -b.bv);
}

}  // namespace

glm::dmat4 ThreeSphereScene::view() const {
    return glm::lookAt(eye, target, glm::dvec3(0, 1, 0));
}

glm::dmat4 ThreeSphereScene::projection(double aspect) const {
    return glm::perspective(glm::radians(fov_y_degrees), aspect, near_plane, far_plane);
}

ThreeSphereScene make_three_sphere_scene() {
    ThreeSphereScene s;
    const glm::dvec3 clay(0.85, 0.6, 0.4);
    s.spheres[0] = {"plain", {-2.5, 0.0, 0.0}, 1.0, clay, true, 0.0, glm::dvec3(0.0), 32.0};
    s.spheres[1] = {"bump", {0.0, 0.0, 0.0}, 1.0, clay, true, 0.03, glm::dvec3(0.0), 32.0};
    s.spheres[2] = {"bump_specular", {2.5, 0.0, 0.0}, 1.0, clay, true, 0.03, glm::dvec3(0.6), 32.0};
    return s;
}

double scene_albedo(double u, double v) {
    // Smooth stripes and spots: textured at a glance, band-limited so sampling it is fair.
    const double a = std::sin(2.0 * kPi * 8.0 * u) * std::sin(2.0 * kPi * 4.0 * v);
    const double b = std::cos(2.0 * kPi * 3.0 * (u + v));
    return 0.775 + 0.15 * a + 0.075 * b;
}

BumpSample scene_bump(double amp, double u, double v) {
    // Bumps in a 24 x 12 grid, faded towards the poles (sin^2 θ) so the slope stays bounded where
    // dP/du vanishes.
    const double theta = kPi * v;
    const double env = std::sin(theta) * std::sin(theta);
    const double denv = 2.0 * std::sin(theta) * std::cos(theta) * kPi;  // d env / dv
    const double fu = 24.0 * kPi, fv = 12.0 * kPi;
    const double su = std::sin(fu * u), cu = std::cos(fu * u), sv = std::sin(fv * v),
                 cv = std::cos(fv * v);
    BumpSample s;
    s.b = amp * env * su * sv;
    s.bu = amp * env * fu * cu * sv;
    s.bv = amp * (denv * su * sv + env * su * fv * cv);
    return s;
}

glm::dvec3 scene_tangent_normal(double amp, double u, double v) {
    if (amp == 0.0) {
        return {0.0, 0.0, 1.0};
    }
    const SurfaceFrame f = sphere_frame(u, v);
    const glm::dvec3 np = bumped_normal(amp, u, v);
    // T = dP/du, B = -dP/dv (image up), N: the mesh convention.
    const double lu = glm::length(f.pu);
    const glm::dvec3 t = lu > 1e-12 ? f.pu / lu : glm::dvec3(0, 0, -1);
    const glm::dvec3 n = f.n;
    const glm::dvec3 b_axis = glm::cross(n, t);
    const glm::dvec3 ts(glm::dot(np, t), glm::dot(np, b_axis), glm::dot(np, n));
    const double len = glm::length(ts);
    return len > 0.0 && std::isfinite(len) ? ts / len : glm::dvec3(0, 0, 1);
}

namespace {

// An RGB8 image whose texel (x, y) is `texel(u, v)` at its centre.
template <class F>
std::shared_ptr<const Image8> sample_rgb8(int width, int height, F texel) {
    auto img = std::make_shared<Image8>();
    img->width = width;
    img->height = height;
    img->channels = 3;
    img->pixels.resize(std::size_t(width) * height * 3);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::array<std::uint8_t, 3> c = texel((x + 0.5) / width, (y + 0.5) / height);
            std::copy(c.begin(), c.end(), img->at(x, y));
        }
    }
    return img;
}

}  // namespace

SceneTextures make_scene_textures(const SceneSphere& s, int width, int height) {
    SceneTextures t;
    if (s.textured) {
        t.albedo = sample_rgb8(width, height, [](double u, double v) {
            const std::uint8_t a = detail::unorm8(scene_albedo(u, v));
            return std::array<std::uint8_t, 3>{a, a, a};
        });
    }
    if (s.bump_amplitude != 0.0) {
        t.normal_map = sample_rgb8(width, height, [&](double u, double v) {
            const glm::dvec3 n = scene_tangent_normal(s.bump_amplitude, u, v);
            return std::array<std::uint8_t, 3>{encode_snorm8(float(n.x), SnormCentre::Centre128),
                                               encode_snorm8(float(n.y), SnormCentre::Centre128),
                                               encode_snorm8(float(n.z), SnormCentre::Centre128)};
        });
    }
    return t;
}

MaterialDesc scene_material(const SceneSphere& s, const SceneTextures& t) {
    MaterialDesc m;
    m.name = s.name;
    m.diffuse = glm::vec3(s.diffuse);
    m.diffuse_texture = t.albedo;
    m.specular = glm::vec3(s.specular);
    m.shininess = float(s.shininess);
    m.normal_map = t.normal_map;
    return m;
}

Image8 render_reference(const ThreeSphereScene& scene, int width, int height, bool diffuse,
                        bool specular) {
    Image8 img;
    img.width = width;
    img.height = height;
    img.channels = 4;
    img.pixels.resize(std::size_t(width) * height * 4);
    const glm::dmat4 inv = glm::inverse(scene.projection(double(width) / height) * scene.view());
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const detail::Ray ray = detail::pixel_ray(inv, x, y, width, height);
            const glm::dvec3 o = ray.origin, d = ray.direction;
            double best = 1e300;
            int hit = -1;
            for (int i = 0; i < 3; ++i) {
                const SceneSphere& s = scene.spheres[i];
                const glm::dvec3 oc = o - s.centre;
                const double b = glm::dot(oc, d);
                const double c = glm::dot(oc, oc) - s.radius * s.radius;
                const double disc = b * b - c;
                if (disc < 0.0) {
                    continue;
                }
                const double tt = -b - std::sqrt(disc);
                if (tt > 0.0 && tt < best) {
                    best = tt;
                    hit = i;
                }
            }
            glm::dvec3 col = scene.background;
            if (hit >= 0) {
                const SceneSphere& s = scene.spheres[hit];
                const glm::dvec3 p = o + d * best;
                const glm::dvec3 n = glm::normalize(p - s.centre);
                // Invert the parametrization: n = (sinθ cosφ, cosθ, -sinθ sinφ).
                const double theta = std::acos(std::clamp(n.y, -1.0, 1.0));
                double phi = std::atan2(-n.z, n.x);
                if (phi < 0.0) {
                    phi += 2.0 * kPi;
                }
                const double u = phi / (2.0 * kPi), v = theta / kPi;
                glm::dvec3 shading = n;
                if (s.bump_amplitude != 0.0) {
                    shading = glm::normalize(bumped_normal(s.bump_amplitude, u, v));
                }
                const LightingTerms lt =
                    blinn_phong(shading, n, scene.light_position - p, scene.eye - p, s.shininess);
                const double albedo = s.textured ? scene_albedo(u, v) : 1.0;
                col = glm::dvec3(0.0);
                if (diffuse) {
                    col += lt.diffuse * albedo * s.diffuse * scene.light_color;
                }
                if (specular) {
                    col += lt.specular * s.specular * scene.light_color;
                }
            }
            detail::store_rgb(img, x, y, col);
        }
    }
    return img;
}

PixelRect sphere_screen_rect(const ThreeSphereScene& scene, int i, int width, int height) {
    const SceneSphere& s = scene.spheres[i];
    const glm::dmat4 vp = scene.projection(double(width) / height) * scene.view();
    PixelRect r{width, height, 0, 0};
    // Project a dense ring of silhouette-bounding points: the sphere's bounding box corners.
    for (int k = 0; k < 8; ++k) {
        const glm::dvec3 corner =
            s.centre + s.radius * 1.05 * glm::dvec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
        const glm::dvec4 c = vp * glm::dvec4(corner, 1.0);
        const double px = (c.x / c.w * 0.5 + 0.5) * width;
        const double py = (0.5 - c.y / c.w * 0.5) * height;
        r.x0 = std::min(r.x0, int(std::floor(px)));
        r.x1 = std::max(r.x1, int(std::ceil(px)));
        r.y0 = std::min(r.y0, int(std::floor(py)));
        r.y1 = std::max(r.y1, int(std::ceil(py)));
    }
    r.x0 = std::clamp(r.x0, 0, width);
    r.x1 = std::clamp(r.x1, 0, width);
    r.y0 = std::clamp(r.y0, 0, height);
    r.y1 = std::clamp(r.y1, 0, height);
    return r;
}

}  // namespace tangent
