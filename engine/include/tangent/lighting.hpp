#pragma once
// The one scalar reference of the lighting model (paper eq. 3) and of bump perturbation (eq. 2),
// shared by the tiers' tests and the analytic reference renderer. Double precision throughout.
//
// Conventions, the same in every tier:
//  - L = 0 (light exactly at the point): unlit, diffuse and specular 0.
//  - L + V = 0 (eye exactly opposite the light): H undefined, specular 0.
//  - Light behind the geometric surface (Ng . L <= 0): unlit, whatever the bumped normal says
//    (no light leaking through a bump). Specular is also gated by the shading normal: N . L <= 0
//    gives specular 0.
//  - N . H is clamped to [0, 1] before the power (so 1 + ulp is 1 and -ulp is 0).
//  - m is clamped to [0, kMaxShininess]; NaN or negative m is 0. max(N.H, 0)^m with 0^0 = 0: for
//    m = 0 the specular term is 1 wherever N . H > 0 and 0 elsewhere (as GL's fixed function).
//  - Results are finite and in [0, 1] for any finite or infinite input.
#include <glm/glm.hpp>

namespace tangent {

inline constexpr double kMaxShininess = 1e30;

// Clamps an exponent per the conventions above.
double sanitize_shininess(double m);

// max(N.H, 0)^m under the conventions above (N.H clamped to [0, 1], 0^m = 0 for every m).
double specular_power(double n_dot_h, double shininess);

struct LightingTerms {
    double diffuse = 0.0;   // max(N.L, 0), to be multiplied by diffuse material x light colour
    double specular = 0.0;  // max(N.H, 0)^m, to be multiplied by specular material x light colour
};

// n: shading (perturbed) normal; ng: geometric normal; to_light, to_eye: unnormalized vectors from
// the point. Non-unit n and ng are normalized; zero n falls back to ng.
LightingTerms blinn_phong(glm::dvec3 n, glm::dvec3 ng, glm::dvec3 to_light, glm::dvec3 to_eye,
                          double shininess);

// Half vector normalize(L/|L| + V/|V|), or zero when undefined (L = 0, V = 0 or L + V = 0).
glm::dvec3 half_vector(glm::dvec3 to_light, glm::dvec3 to_eye);

// Paper eq. 2: the normal of P + b n for a parametric surface with partial derivatives pu, pv and
// bump derivatives bu, bv, N = Pu x Pv, n = N / |N|. Expanding (Pu + bu n) x (Pv + bv n) gives
// N' = N + bu (n x Pv) + bv (Pu x n); the paper prints the subscripts the other way round
// (bu (Pu x n) + bv (n x Pv)), which tilts the normal the wrong way. We implement the expansion; a
// test checks it against the exact normal of the displaced surface. Not normalized.
glm::dvec3 perturbed_normal(glm::dvec3 pu, glm::dvec3 pv, double bu, double bv);

// A double-sided material seen from behind shades with the reversed normals.
inline glm::dvec3 face_forward(glm::dvec3 n, glm::dvec3 ng, glm::dvec3 to_eye) {
    return glm::dot(ng, to_eye) < 0.0 ? -n : n;
}

}  // namespace tangent
