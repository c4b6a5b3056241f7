// Property tests over millions of random inputs: every output finite, unit where promised.
#include <tangent/light_vectors.hpp>
#include <tangent/lighting.hpp>
#include <tangent/tangent_frames.hpp>
#include <tangent/texture_math.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace {

// Mostly ordinary values, with a share of zeros, huge, tiny, infinite and NaN components.
struct Gen {
    std::mt19937_64 rng{2024};
    std::uniform_real_distribution<double> u{-1.0, 1.0};
    double any() {
        switch (rng() % 16) {
            case 0:
                return 0.0;
            case 1:
                return u(rng) * 1e30;
            case 2:
                return u(rng) * 1e-30;
            case 3:
                return std::numeric_limits<double>::infinity() * (rng() % 2 ? 1 : -1);
            case 4:
                return std::numeric_limits<double>::quiet_NaN();
            default:
                return u(rng) * 10.0;
        }
    }
    glm::dvec3 vec() { return {any(), any(), any()}; }
    glm::dvec3 ordinary() { return {u(rng), u(rng), u(rng)}; }
};

bool finite(glm::dvec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

TEST(PropertyTest, BlinnPhongIsFiniteAndInRangeForAnyInput) {
    Gen g;
    for (int i = 0; i < 2000000; ++i) {
        const auto r = tangent::blinn_phong(g.vec(), g.vec(), g.vec(), g.vec(), g.any() * 1e3);
        ASSERT_TRUE(std::isfinite(r.diffuse) && std::isfinite(r.specular)) << i;
        ASSERT_TRUE(r.diffuse >= 0.0 && r.diffuse <= 1.0 && r.specular >= 0.0 && r.specular <= 1.0)
            << i;
    }
}

TEST(PropertyTest, HalfVectorIsUnitOrZero) {
    Gen g;
    for (int i = 0; i < 1000000; ++i) {
        const glm::dvec3 h = tangent::half_vector(g.vec(), g.vec());
        ASSERT_TRUE(finite(h));
        const double len = glm::length(h);
        ASSERT_TRUE(len == 0.0 || std::abs(len - 1.0) < 1e-12) << len;
    }
}

TEST(PropertyTest, FallbackFramesAreOrthonormal) {
    Gen g;
    for (int i = 0; i < 1000000; ++i) {
        const glm::vec3 n(g.vec());
        const glm::vec3 t = tangent::any_perpendicular(n);
        ASSERT_TRUE(std::isfinite(t.x) && std::isfinite(t.y) && std::isfinite(t.z));
        ASSERT_NEAR(glm::length(t), 1.0f, 1e-5f);
        const glm::dvec3 nd(n);
        if (finite(nd) && glm::length(nd) > 1e-20 && std::isfinite(glm::length(nd))) {
            ASSERT_NEAR(glm::dot(glm::dvec3(t), glm::normalize(nd)), 0.0, 1e-5);
        }
    }
}

TEST(PropertyTest, SanitizedFramesAreOrthonormalWithUnitHandedness) {
    Gen g;
    tangent::Mesh m;
    const std::size_t n = 1000000;
    for (std::size_t i = 0; i < n; ++i) {
        m.positions.emplace_back(0.0f);
        m.normals.emplace_back(glm::vec3(g.vec()));
        m.tangents.emplace_back(glm::vec3(g.vec()), float(g.any()));
    }
    tangent::sanitize_frames(m);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::vec3 nn = m.normals[i], t(m.tangents[i]);
        ASSERT_NEAR(glm::length(nn), 1.0f, 1e-5f) << i;
        ASSERT_NEAR(glm::length(t), 1.0f, 1e-5f) << i;
        ASSERT_NEAR(glm::dot(nn, t), 0.0f, 1e-5f) << i;
        ASSERT_TRUE(m.tangents[i].w == 1.0f || m.tangents[i].w == -1.0f);
    }
}

TEST(PropertyTest, KernelMatchesReferenceOnMillionsOfRandomFrames) {
    Gen g;
    tangent::Mesh m;
    const std::size_t n = 1 << 20;
    for (std::size_t i = 0; i < n; ++i) {
        m.positions.emplace_back(glm::vec3(g.ordinary() * 10.0));
        m.normals.emplace_back(glm::vec3(g.ordinary()));
        m.tangents.emplace_back(glm::vec3(g.ordinary()), i % 2 ? 1.0f : -1.0f);
    }
    tangent::sanitize_frames(m);
    const auto s = tangent::make_lighting_streams(m);
    tangent::LightVectorRequest r;
    r.light = {3, -4, 12};
    r.eye = {-20, 5, 1};
    std::vector<float> l(3 * n), h(3 * n), lr(3 * n), hr(3 * n);
    const tangent::VertexRange all{0, std::uint32_t(n)};
    tangent::compute_light_vectors(s, r, std::span(&all, 1), l.data(), h.data());
    tangent::compute_light_vectors_reference(s, r, std::span(&all, 1), lr.data(), hr.data());
    for (std::size_t i = 0; i < 3 * n; ++i) {
        ASSERT_TRUE(std::isfinite(l[i]) && std::isfinite(h[i]));
        ASSERT_NEAR(l[i], lr[i], 2e-6f * std::max(1.0f, 40.0f)) << i;  // |L| is at most ~40 here
        ASSERT_NEAR(h[i], hr[i], 2e-6f * 2.0f) << i;
    }
}

TEST(PropertyTest, CubeMapSamplesAreUnitForRandomDirections) {
    const auto cube = tangent::make_normalization_cubemap(64);
    Gen g;
    for (int i = 0; i < 1000000; ++i) {
        const glm::vec3 s = tangent::sample_cubemap_nearest(cube, g.vec());
        ASSERT_NEAR(glm::length(s), 1.0f, 0.01f);
    }
}
