#include <tangent/light_vectors.hpp>
#include <tangent/mesh.hpp>
#include <tangent/worker_pool.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using tangent::LightKind;
using tangent::LightVectorRequest;
using tangent::VertexRange;

namespace {

tangent::LightingStreams sphere_streams(std::size_t segments = 64) {
    return tangent::make_lighting_streams(
        tangent::make_uv_sphere(1.5f, int(segments), int(segments / 2)));
}

double rel_err(const float* a, const float* b) {
    const double scale =
        std::max({1.0, std::abs(double(b[0])), std::abs(double(b[1])), std::abs(double(b[2]))});
    return std::max({std::abs(a[0] - b[0]), std::abs(a[1] - b[1]), std::abs(a[2] - b[2])}) / scale;
}

}  // namespace

TEST(LightVectorsTest, MatchesTheDoublePrecisionReference) {
    const auto s = sphere_streams();
    const VertexRange all{0, std::uint32_t(s.count)};
    for (LightKind kind : {LightKind::Point, LightKind::Directional}) {
        LightVectorRequest r;
        r.kind = kind;
        r.light = kind == LightKind::Point ? glm::vec3(2.0f, 3.0f, 4.0f)
                                           : glm::normalize(glm::vec3(0.3f, 1.0f, 0.2f));
        r.eye = {0.0f, 0.5f, 6.0f};
        std::vector<float> l(3 * s.count), h(3 * s.count), lr(3 * s.count), hr(3 * s.count);
        tangent::compute_light_vectors(s, r, std::span(&all, 1), l.data(), h.data());
        tangent::compute_light_vectors_reference(s, r, std::span(&all, 1), lr.data(), hr.data());
        double worst = 0.0;
        for (std::size_t i = 0; i < s.count; ++i) {
            worst =
                std::max({worst, rel_err(&l[3 * i], &lr[3 * i]), rel_err(&h[3 * i], &hr[3 * i])});
        }
        EXPECT_LT(worst, 2e-6);
    }
}

TEST(LightVectorsTest, OnlyRequestedRangesAndVectorsAreWritten) {
    const auto s = sphere_streams(16);
    const float sentinel = -12345.0f;
    std::vector<float> l(3 * s.count, sentinel), h(3 * s.count, sentinel);
    const VertexRange ranges[] = {{3, 7}, {20, 21}};
    LightVectorRequest r;
    r.light = {1, 2, 3};
    r.want_half = false;
    tangent::compute_light_vectors(s, r, ranges, l.data(), h.data());
    for (std::size_t i = 0; i < s.count; ++i) {
        const bool inside = (i >= 3 && i < 7) || i == 20;
        EXPECT_EQ(l[3 * i] != sentinel, inside) << i;
        EXPECT_EQ(h[3 * i], sentinel) << "no H without specular";
    }
}

TEST(LightVectorsTest, ReferencedRangesAreSortedMaximalRuns) {
    const std::uint32_t idx[] = {5, 6, 7, 1, 2, 7, 9, 100};
    const auto ranges = tangent::referenced_ranges(idx, 10);
    const std::vector<VertexRange> want = {{1, 3}, {5, 8}, {9, 10}};
    EXPECT_EQ(ranges, want);
    EXPECT_TRUE(tangent::referenced_ranges({}, 10).empty());
}

TEST(LightVectorsTest, LightAtAVertexAndEyeOppositeStayFinite) {
    tangent::Mesh m = tangent::make_plane(2.0f, 1);
    const auto s = tangent::make_lighting_streams(m);
    const VertexRange all{0, std::uint32_t(s.count)};
    LightVectorRequest r;
    r.light = m.positions[0];                        // exactly at vertex 0: L = 0
    r.eye = 2.0f * m.positions[1] - m.positions[0];  // at vertex 1, V = -L: L + V = 0
    std::vector<float> l(3 * s.count), h(3 * s.count);
    tangent::compute_light_vectors(s, r, std::span(&all, 1), l.data(), h.data());
    for (float x : l) {
        EXPECT_TRUE(std::isfinite(x));
    }
    for (float x : h) {
        EXPECT_TRUE(std::isfinite(x));
    }
    EXPECT_EQ(l[0], 0.0f);
    EXPECT_EQ(h[0], 0.0f);  // no L, no H
    EXPECT_NEAR(std::hypot(h[3], h[4], h[5]), 0.0f, 1e-6f);
}

TEST(LightVectorsTest, UnnormalizedLInterpolatesExactlyAcrossABigQuadUnderACloseLight) {
    tangent::Mesh m = tangent::make_plane(100.0f, 1);  // one 100 x 100 quad
    const auto s = tangent::make_lighting_streams(m);
    const VertexRange all{0, 4};
    LightVectorRequest r;
    r.light = {3.0f, -2.0f, 0.5f};  // half a unit above the middle
    r.want_half = false;
    std::vector<float> l(12);
    tangent::compute_light_vectors(s, r, std::span(&all, 1), l.data(), nullptr);
    // Interpolate over triangle (0, 2, 1) at a point near the light, as the rasterizer does.
    const std::uint32_t a = m.indices[0], b = m.indices[1], c = m.indices[2];
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    double worst_unnormalized = 0.0, worst_normalized = 0.0;
    for (int k = 0; k < 1000; ++k) {
        float wa = u(rng), wb = u(rng);
        if (wa + wb > 1.0f) {
            wa = 1.0f - wa, wb = 1.0f - wb;
        }
        const float wc = 1.0f - wa - wb;
        const glm::vec3 p = wa * m.positions[a] + wb * m.positions[b] + wc * m.positions[c];
        const glm::vec3 exact = glm::normalize(r.light - p);  // tangent space = object space here
        auto vec = [&](std::uint32_t i) { return glm::vec3(l[3 * i], l[3 * i + 1], l[3 * i + 2]); };
        const glm::vec3 interp = wa * vec(a) + wb * vec(b) + wc * vec(c);
        const glm::vec3 interp_n =
            wa * glm::normalize(vec(a)) + wb * glm::normalize(vec(b)) + wc * glm::normalize(vec(c));
        worst_unnormalized =
            std::max(worst_unnormalized,
                     double(std::acos(std::min(1.0f, glm::dot(glm::normalize(interp), exact)))));
        worst_normalized =
            std::max(worst_normalized,
                     double(std::acos(std::min(1.0f, glm::dot(glm::normalize(interp_n), exact)))));
    }
    EXPECT_LT(worst_unnormalized, 1e-3);  // radians
    EXPECT_GT(worst_normalized, 0.1);     // what interpolating unit vectors costs (0.18 rad here)
}

TEST(LightVectorsTest, ParallelSplitGivesIdenticalResults) {
    const auto s = sphere_streams(800);  // 321k vertices: above the split threshold
    const VertexRange ranges[] = {{0, 1000}, {1500, std::uint32_t(s.count)}};
    LightVectorRequest r;
    r.light = {1, 2, 3};
    r.eye = {0, 0, 5};
    std::vector<float> l1(3 * s.count, 0), h1(3 * s.count, 0), l2(3 * s.count, 0),
        h2(3 * s.count, 0);
    tangent::compute_light_vectors(s, r, ranges, l1.data(), h1.data());
    tangent::WorkerPool pool(3);
    tangent::compute_light_vectors_parallel(pool, s, r, ranges, l2.data(), h2.data());
    // L has no square root: bit for bit. H may differ in its last bits where a split moves a vertex
    // between the vector body and the scalar remainder (RSQRTPS + Newton vs sqrtss).
    EXPECT_EQ(l1, l2);
    auto max_diff = [](const std::vector<float>& a, const std::vector<float>& b) {
        float d = 0.0f;
        for (std::size_t i = 0; i < a.size(); ++i) {
            d = std::max(d, std::abs(a[i] - b[i]));
        }
        return d;
    };
    EXPECT_LT(max_diff(h1, h2), 4e-6f);
    EXPECT_GT(max_diff(h1, std::vector<float>(h1.size(), 0.0f)), 0.5f);  // H was written
    std::fill(h2.begin(), h2.end(), 0.0f);
    tangent::compute_light_vectors_parallel(pool, s, r, ranges, l2.data(), h2.data());  // reuse
    EXPECT_LT(max_diff(h1, h2), 4e-6f);
}
