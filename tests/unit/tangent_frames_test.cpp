#include <tangent/mesh.hpp>
#include <tangent/tangent_frames.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

using tangent::Mesh;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

bool finite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Every frame finite, N and T unit and perpendicular, w exactly +-1.
void expect_valid_frames(const Mesh& m) {
    ASSERT_EQ(m.tangents.size(), m.positions.size());
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3 n = m.normals[i], t(m.tangents[i]);
        ASSERT_TRUE(finite(n) && finite(t)) << "vertex " << i;
        EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f) << i;
        EXPECT_NEAR(glm::length(t), 1.0f, 1e-5f) << i;
        EXPECT_NEAR(glm::dot(n, t), 0.0f, 1e-5f) << i;
        EXPECT_TRUE(m.tangents[i].w == 1.0f || m.tangents[i].w == -1.0f) << i;
    }
}

// Two quads side by side in the XY plane facing +Z; the right one's u runs backwards (a mirrored
// seam at x = 0). Vertices 1 and 4 on the seam are shared.
Mesh mirrored_quads() {
    Mesh m;
    m.positions = {{-1, 1, 0}, {0, 1, 0}, {-1, -1, 0}, {0, -1, 0}, {1, 1, 0}, {1, -1, 0}};
    m.uvs = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {0, 0}, {0, 1}};
    m.normals.assign(6, glm::vec3(0, 0, 1));
    m.indices = {0, 2, 1, 1, 2, 3, 1, 3, 4, 4, 3, 5};
    return m;
}

// Tangent at each triangle corner, so meshes whose vertices were split or renumbered compare.
std::vector<glm::vec4> corner_tangents(const Mesh& m) {
    std::vector<glm::vec4> out;
    for (std::uint32_t i : m.indices) {
        out.push_back(m.tangents[i]);
    }
    return out;
}

}  // namespace

TEST(TangentFramesTest, SphereTangentsMatchTheAnalyticFrame) {
    Mesh analytic = tangent::make_uv_sphere(1.0f, 32, 16);
    Mesh m = analytic;
    m.tangents.clear();
    const auto rep = tangent::generate_tangents(m);
    EXPECT_EQ(rep.split_vertices, 0u);
    EXPECT_EQ(m.vertex_count(), analytic.vertex_count());
    expect_valid_frames(m);
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
        const float v = m.uvs[i].y;
        if (v < 0.01f || v > 0.99f) {
            continue;  // pole vertices average a fan: any tangent there is as good as another
        }
        // Seam vertices (u = 0 or 1) see triangles on one side only, as MikkTSpace does not weld
        // across a UV seam: their tangent is a chord's, half a segment (5.6°) off the analytic one.
        const bool seam = m.uvs[i].x == 0.0f || m.uvs[i].x == 1.0f;
        const float tolerance_deg = seam ? 0.5f * 360.0f / 32.0f + 0.1f : 1.0f;
        EXPECT_GT(glm::dot(glm::vec3(m.tangents[i]), glm::vec3(analytic.tangents[i])),
                  std::cos(glm::radians(tolerance_deg)))
            << "vertex " << i;
        EXPECT_EQ(m.tangents[i].w, 1.0f);
    }
}

TEST(TangentFramesTest, UprightPlaneHasTangentXAndBitangentUp) {
    Mesh m = tangent::make_plane(2.0f, 3);
    m.tangents.clear();
    tangent::generate_tangents(m);
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
        EXPECT_NEAR(glm::distance(glm::vec3(m.tangents[i]), glm::vec3(1, 0, 0)), 0.0f, 1e-6f);
        EXPECT_EQ(m.tangents[i].w, 1.0f);
        const glm::vec3 b = glm::cross(m.normals[i], glm::vec3(m.tangents[i])) * m.tangents[i].w;
        EXPECT_NEAR(glm::distance(b, glm::vec3(0, 1, 0)), 0.0f, 1e-6f);  // image up = -v = +Y
    }
}

TEST(TangentFramesTest, ClockwiseWindingGivesTheSameFrames) {
    Mesh ccw = tangent::make_plane(2.0f, 2);
    Mesh cw = ccw;
    for (std::size_t t = 0; t < cw.indices.size(); t += 3) {
        std::swap(cw.indices[t + 1], cw.indices[t + 2]);
    }
    tangent::generate_tangents(ccw);
    tangent::generate_tangents(cw);
    for (std::size_t i = 0; i < ccw.vertex_count(); ++i) {
        EXPECT_NEAR(glm::distance(ccw.tangents[i], cw.tangents[i]), 0.0f, 1e-6f);
    }
}

TEST(TangentFramesTest, MirroredUvSeamSplitsVerticesWithOppositeW) {
    Mesh m = mirrored_quads();
    const auto rep = tangent::generate_tangents(m);
    EXPECT_EQ(rep.split_vertices, 2u);
    ASSERT_EQ(m.vertex_count(), 8u);
    expect_valid_frames(m);
    // Left quad: unmirrored. Right quad: u runs towards -X, so T = -X and w = -1 keeps B = +Y.
    for (int t = 0; t < 2; ++t) {
        for (int k = 0; k < 3; ++k) {
            const glm::vec4 tw = m.tangents[m.indices[3 * t + k]];
            EXPECT_EQ(tw.w, 1.0f);
            EXPECT_NEAR(tw.x, 1.0f, 1e-6f);
        }
    }
    for (int t = 2; t < 4; ++t) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = m.indices[3 * t + k];
            const glm::vec4 tw = m.tangents[v];
            EXPECT_EQ(tw.w, -1.0f);
            EXPECT_NEAR(tw.x, -1.0f, 1e-6f);
            const glm::vec3 b = glm::cross(m.normals[v], glm::vec3(tw)) * tw.w;
            EXPECT_NEAR(b.y, 1.0f, 1e-6f);
        }
    }
    // The split copies carry the seam vertices' position, normal and UV.
    EXPECT_EQ(m.positions[6], m.positions[1]);
    EXPECT_EQ(m.positions[7], m.positions[3]);
    EXPECT_EQ(m.uvs[6], m.uvs[1]);
}

TEST(TangentFramesTest, ZeroUvAreaTriangleAloneGetsAFallbackFrame) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.normals.assign(3, glm::vec3(0, 0, 1));
    m.uvs.assign(3, glm::vec2(0.5f, 0.5f));
    m.indices = {0, 1, 2};
    const auto rep = tangent::generate_tangents(m);
    EXPECT_EQ(rep.degenerate_uv_triangles, 1u);
    EXPECT_EQ(rep.fallback_frames, 3u);
    expect_valid_frames(m);
}

TEST(TangentFramesTest, ZeroUvAreaTriangleBesideGoodOnesTakesTheirTangent) {
    Mesh m =
        tangent::make_plane(2.0f, 1);  // 0 (-1,1) uv(0,0), 1 (1,1) uv(1,0), 2, 3: two triangles
    m.positions.push_back({0.0f, 2.0f, 0.0f});
    m.normals.push_back({0, 0, 1});
    m.uvs.push_back({0.5f, 0.0f});  // on the line through uv0 and uv1: zero UV area
    m.indices.insert(m.indices.end(), {0, 4, 1});
    m.tangents.clear();
    const auto rep = tangent::generate_tangents(m);
    EXPECT_EQ(rep.degenerate_uv_triangles, 1u);
    EXPECT_EQ(rep.split_vertices, 0u);
    expect_valid_frames(m);
    EXPECT_NEAR(m.tangents[0].x, 1.0f, 1e-6f);  // shared with good triangles: their tangent
    EXPECT_NEAR(m.tangents[1].x, 1.0f, 1e-6f);
    EXPECT_EQ(rep.fallback_frames, 1u);  // only vertex 4 has nothing but the degenerate one
}

TEST(TangentFramesTest, CoincidentAndCollinearPositionsStayFinite) {
    Mesh m;
    m.positions = {{0, 0, 0}, {0, 0, 0}, {1, 1, 1},   // coincident pair
                   {0, 0, 0}, {1, 0, 0}, {2, 0, 0}};  // collinear
    m.uvs = {{0, 0}, {1, 0}, {0, 1}, {0, 0}, {1, 0}, {0, 1}};
    m.indices = {0, 1, 2, 3, 4, 5};
    EXPECT_EQ(tangent::generate_smooth_normals(m), 6u);  // zero area everywhere: +Z fallback
    for (const glm::vec3& n : m.normals) {
        EXPECT_EQ(n, glm::vec3(0, 0, 1));
    }
    const auto rep = tangent::generate_tangents(m);
    EXPECT_EQ(rep.degenerate_position_triangles, 2u);
    expect_valid_frames(m);
}

TEST(TangentFramesTest, GltfHandednessValuesAreSanitized) {
    EXPECT_EQ(tangent::sanitize_handedness(1.0f), 1.0f);
    EXPECT_EQ(tangent::sanitize_handedness(-1.0f), -1.0f);
    EXPECT_EQ(tangent::sanitize_handedness(0.0f), 1.0f);
    EXPECT_EQ(tangent::sanitize_handedness(-0.0f), 1.0f);
    EXPECT_EQ(tangent::sanitize_handedness(0.5f), 1.0f);
    EXPECT_EQ(tangent::sanitize_handedness(kNaN), 1.0f);
    EXPECT_EQ(tangent::sanitize_handedness(kInf), 1.0f);
    EXPECT_EQ(tangent::sanitize_handedness(-kInf), 1.0f);
    EXPECT_EQ(tangent::sanitize_handedness(-0.5f), -1.0f);
    Mesh m = tangent::make_plane(1.0f, 1);
    const float ws[4] = {0.0f, -0.0f, 0.5f, kNaN};
    for (int i = 0; i < 4; ++i) {
        m.tangents[i].w = ws[i];
    }
    tangent::sanitize_frames(m);
    for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(m.tangents[i].w, 1.0f);
        const glm::vec3 b = glm::cross(m.normals[i], glm::vec3(m.tangents[i])) * m.tangents[i].w;
        EXPECT_NEAR(glm::length(b), 1.0f, 1e-6f);
    }
}

TEST(TangentFramesTest, SanitizeRepairsNonFiniteAndParallelTangents) {
    Mesh m = tangent::make_plane(1.0f, 1);
    m.tangents[0] = {kNaN, 0, 0, 1};
    m.tangents[1] = {0, 0, 5, 1};   // parallel to N
    m.tangents[2] = {2, 0, 1, -1};  // not perpendicular, not unit
    m.normals[3] = {0, 0, 3};       // not unit
    EXPECT_EQ(tangent::sanitize_frames(m), 4u);
    expect_valid_frames(m);
    EXPECT_NEAR(m.tangents[2].x, 1.0f, 1e-6f);  // Gram-Schmidt keeps its direction in the plane
    EXPECT_EQ(m.tangents[2].w, -1.0f);
}

TEST(TangentFramesTest, FlatNormalsReplaceMissingNormalsAndDropTangents) {
    Mesh m = tangent::make_cube(2.0f);
    m.normals.clear();  // TANGENT without NORMAL: tangents are ignored, flat normals made
    tangent::generate_flat_normals(m);
    EXPECT_TRUE(m.tangents.empty());
    EXPECT_EQ(m.vertex_count(), m.indices.size());
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const glm::vec3 a = m.positions[3 * t], b = m.positions[3 * t + 1],
                        c = m.positions[3 * t + 2];
        const glm::vec3 face = glm::normalize(glm::cross(b - a, c - a));
        EXPECT_NEAR(glm::distance(m.normals[3 * t], face), 0.0f, 1e-6f);
        EXPECT_GT(glm::dot(face, a), 0.0f);  // outward
    }
    tangent::generate_tangents(m);
    expect_valid_frames(m);
}

TEST(TangentFramesTest, SmoothNormalsAreAreaWeighted) {
    Mesh m;
    // Vertex 0 is shared by a big triangle facing +Z and a small one facing +X.
    m.positions = {{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 1, 0}, {0, 0, -1}};
    m.indices = {0, 1, 2, 0, 3, 4};
    tangent::generate_smooth_normals(m);
    // Cross products: (0,0,16) and (-1,0,0)... the second faces -X with area 0.5.
    const glm::vec3 expected = glm::normalize(glm::vec3(-1, 0, 16));
    EXPECT_NEAR(glm::distance(m.normals[0], expected), 0.0f, 1e-6f);
}

TEST(TangentFramesTest, SkewedFrameRoundTripsThroughItsExactInverse) {
    const glm::dvec3 t(1.0, 0.3, 0.1), b(0.2, 1.0, -0.4), n(0.1, 0.2, 1.0);
    const auto basis = tangent::make_tangent_basis(t, b, n);
    const glm::dvec3 v(0.3, -2.0, 5.0);
    const glm::dvec3 back = basis.to_object * (basis.to_tangent * v);
    EXPECT_NEAR(glm::distance(back, v), 0.0, 1e-12);
    // The TBN-rows shortcut (eq. 4) is not the inverse of a skewed frame.
    const glm::dmat3 rows = glm::transpose(basis.to_object);
    EXPECT_GT(glm::distance(basis.to_object * (rows * v), v), 0.1);
    // A singular frame falls back to an orthonormal one around N.
    const auto flat = tangent::make_tangent_basis(t, t, n);
    const glm::dvec3 r = flat.to_object * (flat.to_tangent * v);
    EXPECT_NEAR(glm::distance(r, v), 0.0, 1e-9);
    EXPECT_NEAR(glm::determinant(flat.to_object), 1.0, 1e-6);
}

TEST(TangentFramesTest, ResultsDoNotDependOnFaceOrderOrCornerRotation) {
    // A torus plus the mirrored quads: smooth regions, seams and splits.
    Mesh base = tangent::make_torus(2.0f, 0.5f, 24, 12);
    const Mesh quads = mirrored_quads();
    const std::uint32_t off = std::uint32_t(base.positions.size());
    base.positions.insert(base.positions.end(), quads.positions.begin(), quads.positions.end());
    base.normals.insert(base.normals.end(), quads.normals.begin(), quads.normals.end());
    base.uvs.insert(base.uvs.end(), quads.uvs.begin(), quads.uvs.end());
    for (std::uint32_t i : quads.indices) {
        base.indices.push_back(i + off);
    }
    base.tangents.clear();
    Mesh a = base;
    tangent::generate_tangents(a);
    const auto ta = corner_tangents(a);

    std::mt19937 rng(7);
    const std::size_t nt = base.triangle_count();
    std::vector<std::size_t> order(nt);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    Mesh b = base;
    std::vector<int> rotation(nt);
    for (std::size_t k = 0; k < nt; ++k) {
        rotation[k] = int(rng() % 3);
        for (int c = 0; c < 3; ++c) {
            b.indices[3 * k + c] = base.indices[3 * order[k] + (c + rotation[k]) % 3];
        }
    }
    tangent::generate_tangents(b);
    EXPECT_EQ(b.vertex_count(), a.vertex_count());
    const auto tb = corner_tangents(b);
    for (std::size_t k = 0; k < nt; ++k) {
        for (int c = 0; c < 3; ++c) {
            const glm::vec4 x = ta[3 * order[k] + (c + rotation[k]) % 3];
            const glm::vec4 y = tb[3 * k + c];
            EXPECT_EQ(x.w, y.w);
            EXPECT_NEAR(glm::distance(glm::vec3(x), glm::vec3(y)), 0.0f, 1e-5f);
        }
    }
}

TEST(TangentFramesTest, NoUvsAndOutOfRangeIndicesNeverCrashOrNaN) {
    Mesh m = tangent::make_uv_sphere(1.0f, 8, 4);
    m.uvs.clear();
    m.tangents.clear();
    m.indices.push_back(9999);
    m.indices.push_back(0);
    m.indices.push_back(1);
    const auto rep = tangent::generate_tangents(m);
    EXPECT_EQ(rep.out_of_range_indices, 1u);
    expect_valid_frames(m);
}

TEST(TangentFramesTest, AnyPerpendicularIsUnitAndPerpendicularEverywhere) {
    const glm::vec3 cases[] = {{0, 0, 1},
                               {0, 0, -1},
                               {0, 0, -0.0f},
                               {1, 0, 0},
                               {0, -1, 0},
                               {1e-30f, 0, 0},
                               {1e30f, 1e30f, 0},
                               {0, 0, 0},
                               {kNaN, 0, 1},
                               {kInf, 0, 0},
                               {0.577f, -0.577f, -0.577f}};
    for (glm::vec3 n : cases) {
        const glm::vec3 t = tangent::any_perpendicular(n);
        ASSERT_TRUE(finite(t));
        EXPECT_NEAR(glm::length(t), 1.0f, 1e-6f);
        if (finite(n) && glm::length(glm::dvec3(n)) > 1e-20) {
            EXPECT_NEAR(glm::dot(t, glm::vec3(glm::normalize(glm::dvec3(n)))), 0.0f, 1e-6f);
        }
    }
}
