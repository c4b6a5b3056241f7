#include <tangent/lighting.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using glm::dvec3;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
const dvec3 kUp(0, 0, 1);
}  // namespace

TEST(LightingTest, MatchesEquation3) {
    const dvec3 l(0, 1, 1), v(0, -1, 1);  // 45° each side: H = +Z
    const auto r = tangent::blinn_phong(kUp, kUp, l, v, 10.0);
    EXPECT_NEAR(r.diffuse, std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(r.specular, 1.0, 1e-12);
    const dvec3 v2(0, 0, 1);  // H halfway between +Z and L
    const auto r2 = tangent::blinn_phong(kUp, kUp, l, v2, 8.0);
    const double ndh = std::cos(3.14159265358979323846 / 8.0);
    EXPECT_NEAR(r2.specular, std::pow(ndh, 8.0), 1e-12);
}

TEST(LightingTest, LightExactlyAtThePointIsUnlit) {
    const auto r = tangent::blinn_phong(kUp, kUp, dvec3(0.0), dvec3(0, 0, 1), 32.0);
    EXPECT_EQ(r.diffuse, 0.0);
    EXPECT_EQ(r.specular, 0.0);
    EXPECT_EQ(tangent::half_vector(dvec3(0.0), dvec3(1, 0, 0)), dvec3(0.0));
}

TEST(LightingTest, EyeOppositeTheLightHasNoSpecular) {
    const dvec3 l(0.3, 0.2, 1.0);
    EXPECT_EQ(tangent::half_vector(l, -l), dvec3(0.0));
    const auto r = tangent::blinn_phong(kUp, kUp, l, -l * 5.0, 1.0);
    EXPECT_GT(r.diffuse, 0.0);
    EXPECT_EQ(r.specular, 0.0);
}

TEST(LightingTest, SpecularPowerIsFiniteAndInRangeForHardExponents) {
    const double ulp = std::numeric_limits<double>::epsilon();
    const double ndhs[] = {-1.0,      -ulp, 0.0,       0.5,
                           1.0 - ulp, 1.0,  1.0 + ulp, std::numeric_limits<double>::quiet_NaN()};
    const double ms[] = {
        0.0, 1.0, 128.0, 1e4, 1e6, 1e30, kInf, -5.0, std::numeric_limits<double>::quiet_NaN()};
    for (double ndh : ndhs) {
        for (double m : ms) {
            const double s = tangent::specular_power(ndh, m);
            EXPECT_TRUE(std::isfinite(s)) << ndh << " " << m;
            EXPECT_GE(s, 0.0);
            EXPECT_LE(s, 1.0);
            if (!(ndh > 0.0)) {
                EXPECT_EQ(s, 0.0) << "0^m = 0, also for m = 0";
            }
        }
    }
    EXPECT_EQ(tangent::specular_power(0.5, 0.0), 1.0);         // m = 0: 1 wherever N.H > 0
    EXPECT_EQ(tangent::specular_power(1.0 + ulp, 1e30), 1.0);  // 1 + ulp clamps to 1
    EXPECT_EQ(tangent::specular_power(0.5, kInf), 0.0);
    EXPECT_EQ(tangent::specular_power(1.0, kInf), 1.0);
    EXPECT_EQ(tangent::specular_power(0.5, -5.0), 1.0);  // negative m is 0
}

TEST(LightingTest, NoLightLeaksThroughABumpWhenTheSurfaceFacesAway) {
    // The geometric surface faces +Z, the light is below it; a bump tilts N towards the light.
    const dvec3 light_dir(1.0, 0.0, -0.2);
    const dvec3 bumped = glm::normalize(dvec3(0.8, 0.0, 0.6));
    ASSERT_GT(glm::dot(bumped, light_dir), 0.0);
    const auto r = tangent::blinn_phong(bumped, kUp, light_dir, dvec3(1, 0, 1), 16.0);
    EXPECT_EQ(r.diffuse, 0.0);
    EXPECT_EQ(r.specular, 0.0);
}

TEST(LightingTest, SpecularIsGatedByTheShadingNormal) {
    // Geometric normal lit, shading normal turned away from L but still near H.
    const dvec3 l(1, 0, 0.05), v(-0.2, 0, 1);
    const dvec3 n = glm::normalize(dvec3(-0.3, 0, 1));
    ASSERT_LE(glm::dot(n, glm::normalize(l)), 0.0);
    ASSERT_GT(glm::dot(n, tangent::half_vector(l, v)), 0.0);
    const auto r = tangent::blinn_phong(n, kUp, l, v, 4.0);
    EXPECT_EQ(r.diffuse, 0.0);
    EXPECT_EQ(r.specular, 0.0);
}

TEST(LightingTest, DoubleSidedBackFacesUseReversedNormals) {
    const dvec3 eye_below(0, 0, -3), light_below(0.5, 0, -2);
    const dvec3 n = tangent::face_forward(kUp, kUp, eye_below);
    EXPECT_EQ(n, -kUp);
    const auto r = tangent::blinn_phong(n, tangent::face_forward(kUp, kUp, eye_below), light_below,
                                        eye_below, 8.0);
    EXPECT_GT(r.diffuse, 0.9);
    EXPECT_EQ(tangent::face_forward(kUp, kUp, dvec3(0, 0, 1)), kUp);
}

TEST(LightingTest, PerturbedNormalMatchesTheDisplacedSurface) {
    // P(u,v) = (u, v, 0) on a plane, and a sphere patch; the bump b(u,v) = 0.1 sin(3u) cos(2v).
    auto check = [](auto surface, double u, double v) {
        const double h = 1e-6;
        auto b = [](double uu, double vv) { return 0.1 * std::sin(3 * uu) * std::cos(2 * vv); };
        const dvec3 pu = (surface(u + h, v) - surface(u - h, v)) / (2 * h);
        const dvec3 pv = (surface(u, v + h) - surface(u, v - h)) / (2 * h);
        const double bu = (b(u + h, v) - b(u - h, v)) / (2 * h);
        const double bv = (b(u, v + h) - b(u, v - h)) / (2 * h);
        // Exact normal of P + b n, by finite differences, with b small (the paper's assumption:
        // the b n_u term is dropped, so compare at a point where b = 0).
        auto displaced = [&](double uu, double vv) {
            const dvec3 puu = (surface(uu + h, vv) - surface(uu - h, vv)) / (2 * h);
            const dvec3 pvv = (surface(uu, vv + h) - surface(uu, vv - h)) / (2 * h);
            return surface(uu, vv) + b(uu, vv) * glm::normalize(glm::cross(puu, pvv));
        };
        const double k = 1e-4;
        const dvec3 du = (displaced(u + k, v) - displaced(u - k, v)) / (2 * k);
        const dvec3 dv = (displaced(u, v + k) - displaced(u, v - k)) / (2 * k);
        const dvec3 exact = glm::normalize(glm::cross(du, dv));
        const dvec3 ours = glm::normalize(tangent::perturbed_normal(pu, pv, bu, bv));
        EXPECT_GT(glm::dot(exact, ours), std::cos(1e-3)) << "u=" << u << " v=" << v;
        // The subscripts as printed in the paper tilt the normal elsewhere.
        const dvec3 nn = glm::normalize(glm::cross(pu, pv));
        const dvec3 printed =
            glm::normalize(glm::cross(pu, pv) + bu * glm::cross(pu, nn) + bv * glm::cross(nn, pv));
        EXPECT_LT(glm::dot(exact, printed), glm::dot(exact, ours));
    };
    auto plane = [](double u, double v) { return dvec3(u, v, 0.0); };
    auto sphere = [](double u, double v) {
        return dvec3(std::sin(v) * std::cos(u), std::cos(v), -std::sin(v) * std::sin(u));
    };
    // b = 0 where sin(3u) = 0; bu != 0 there.
    check(plane, 0.0, 0.3);
    check(plane, 3.14159265358979323846 / 3.0, 1.1);
    check(sphere, 3.14159265358979323846 / 3.0, 1.0);
}
