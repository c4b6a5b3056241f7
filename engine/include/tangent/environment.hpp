#pragma once
// Environment lighting, the CPU half (Tangent::core; DESIGN §14): what surrounds a scene as a cube
// map of linear RGB radiance, and the two things a frame reads from it, made once per
// environment:
//  - diffuse irradiance as 9 spherical-harmonic coefficients (Ramamoorthi & Hanrahan 2001,
//    "An Efficient Representation for Irradiance Environment Maps"): E(n)/pi, the radiance a white
//    Lambertian surface of normal n reflects;
//  - a glossy reflection chain prefiltered for Blinn-Phong exponents (Kautz & McCool 2000): level
//    k averages the radiance in a normalised Phong lobe of exponent n_k = m_k / 4 around the
//    reflection vector, m_k = kTopExponent / 4^k (the Blinn-Phong lobe of exponent m about the
//    half vector is close to a Phong lobe of m / 4 about the reflection vector), each level half
//    the size of the one above. Filtered importance sampling (Krivanek & Colbert 2008): a fixed
//    Hammersley set of lobe directions, each read from the mip of the source whose texels match
//    the sample's solid angle; deterministic.
// Sources: the built-in `studio` (procedural), or an equirectangular image (io:
// tangent/texture_io.hpp's load_environment), or six faces.
#include <tangent/result.hpp>

#include <glm/glm.hpp>

#include <array>
#include <string>
#include <vector>

namespace tangent {

// Six square faces in GL's order (+X, -X, +Y, -Y, +Z, -Z), each size x size texels of linear RGB
// radiance, row 0 first, as GL's cube-map face coordinates (s, t) address them: texel (x, y) of
// face f looks along cube_direction(f, s, t) with s = (x + 0.5) / size * 2 - 1, t likewise for y.
struct EnvironmentCube {
    int size = 0;
    std::array<std::vector<glm::vec3>, 6> faces;

    glm::vec3& at(int face, int x, int y) {
        return faces[std::size_t(face)][std::size_t(y) * std::size_t(size) + std::size_t(x)];
    }
    const glm::vec3& at(int face, int x, int y) const {
        return faces[std::size_t(face)][std::size_t(y) * std::size_t(size) + std::size_t(x)];
    }
};

// The unit direction through face coordinates (s, t) in [-1, 1] of `face` (GL's table 3.19).
glm::vec3 cube_direction(int face, float s, float t);
// The solid angle of texel (x, y) of a face `size` texels wide (they sum to 4 pi over the cube).
float cube_texel_solid_angle(int size, int x, int y);
// Radiance along `dir` (any length but 0): bilinear within the face it points at (clamped at the
// face's edges, as GL without seamless filtering).
glm::vec3 sample_cube(const EnvironmentCube& cube, glm::vec3 dir);
// Each face's 2x2 box average: a cube of half the size (at least 1).
EnvironmentCube downsample_cube(const EnvironmentCube& cube);
// The cube at `size`^2 faces: halved by box averages while it stays at least twice `size`, then
// sampled (bilinear) at the new texels' directions; the same cube where the size is its own.
EnvironmentCube resample_cube(const EnvironmentCube& cube, int size);

// An image in linear RGB, rows top to bottom (an equirectangular environment: longitude along x,
// latitude along y with +Y at the top; cube_from_equirect says which way is which).
struct ImageRgbF {
    int width = 0;
    int height = 0;
    std::vector<glm::vec3> texels;
};

// The cube map of an equirectangular image, each face `size` texels wide: direction d reads the
// image at u = 0.5 + atan2(d.x, -d.z) / 2 pi, v = acos(d.y) / pi (bilinear, wrapping in u).
// Refused, naming `name`: an empty image, or a texel that is NaN, infinite or negative.
Result<EnvironmentCube> cube_from_equirect(const ImageRgbF& image, int size,
                                           const std::string& name);
// Six faces (GL order, each size x size): the same checks, and every face the same square size.
Result<EnvironmentCube> cube_from_faces(const std::array<ImageRgbF, 6>& faces,
                                        const std::string& name);

// The built-in `studio`: a soft sky over a grey floor with three broad soft lights (a key high in
// front and to the left, a fill to the right, a rim behind), procedural and deterministic. Its
// level follows one documented rule, never tuned per asset: the mean radiance over all directions
// is kStudioMeanRadiance.
inline constexpr float kStudioMeanRadiance = 0.125f;
EnvironmentCube studio_environment(int size = 64);

// Diffuse irradiance as 9 SH coefficients per channel (bands 0-2, already convolved with the
// clamped cosine: Ramamoorthi & Hanrahan's A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4, divided by pi).
struct ShIrradiance {
    std::array<glm::vec3, 9> coefficients{};
    // E(n) / pi for unit n: what a white Lambertian surface facing n reflects.
    glm::vec3 at(glm::vec3 n) const;
};
ShIrradiance project_irradiance(const EnvironmentCube& cube);
// The default rig's key light (instantiate_gltf): a white directional light as bright as it can be
// while no white Lambertian surface under it and `irradiance` passes kRigHeadroom in any channel
// (what is left above it is for a dielectric's 4% specular, so that white does not clip):
// kRigHeadroom - max over n of E(n) / pi (over 6 x 32^2 directions), at least 0.
inline constexpr float kRigHeadroom = 0.55f;
float key_light_intensity(const ShIrradiance& irradiance);
// The same E(n) / pi by summing every texel (the reference the SH is measured against).
glm::vec3 integrate_irradiance(const EnvironmentCube& cube, glm::vec3 n);

inline constexpr float kTopExponent = 4096.0f;  // Blinn-Phong m of level 0
// No level is smaller than this (a 2x2 face cannot hold even the widest lobe's average: level 5 of
// a 64^2 studio was 8% off its lobe integral at 2^2, 3% at 8^2), nor larger than level 0.
inline constexpr int kMinLevelSize = 8;

struct PrefilteredEnvironment {
    // Level k: max(size >> k, kMinLevelSize) wide, Blinn-Phong exponent exponent(k).
    std::vector<EnvironmentCube> levels;
    static float exponent(int level);  // kTopExponent / 4^level
    // The (fractional) level whose exponent is m: log4(kTopExponent / m), clamped to the chain.
    float level_for(float m) const;
    // The reflection of exponent m along `dir`: the two levels around level_for(m), blended.
    glm::vec3 sample(glm::vec3 dir, float m) const;
};
// `levels` levels (at least 1), level 0 as wide as `cube`, from `samples` x 4^k lobe directions a
// texel of level k (at most 1024).
PrefilteredEnvironment prefilter_environment(const EnvironmentCube& cube, int levels,
                                             int samples = 16);
// An environment ready to light with (Renderer::add_environment makes one on a worker thread; the
// CPU reference reads the same): its irradiance and its reflection chain, and what they cost.
struct PreparedEnvironment {
    std::string name;
    ShIrradiance irradiance;
    PrefilteredEnvironment reflection;
    double sh_ms = 0.0;
    double prefilter_ms = 0.0;
};
inline constexpr int kEnvironmentLevels = 6;
// World directions into the frame of an environment turned `rotation` radians about +Y
// (FrameDesc::environment_rotation): the renderer's and the reference's one convention.
glm::mat3 environment_from_world(float rotation);
PreparedEnvironment prepare_environment(const EnvironmentCube& cube, std::string name,
                                        int levels = kEnvironmentLevels);

// What a surface reflects of a prepared environment (the material model of DESIGN §14, per
// light-independent term): kd E(n) + F(ks, n.v) R(r, m), all in the environment's frame, n and v
// unit, r the reflection of v about n; F is Schlick's with ks at normal incidence. Times the
// frame's intensity and the occlusion by the caller.
glm::vec3 environment_term(const PreparedEnvironment& env, glm::vec3 n, glm::vec3 v, glm::vec3 kd,
                           glm::vec3 ks, float m);

// The same lobe average at one direction, summed over every texel of `cube` (the reference).
glm::vec3 integrate_phong_lobe(const EnvironmentCube& cube, glm::vec3 dir, float phong_exponent);

}  // namespace tangent
