#include <tangent/mesh.hpp>

#include <gtest/gtest.h>

#include <tangent/tangent_frames.hpp>

#include <glm/gtc/epsilon.hpp>

TEST(MeshTest, UvSphereHasUnitOrthogonalFramesOnTheSurface) {
    const tangent::Mesh m = tangent::make_uv_sphere(2.0f, 16, 8);
    ASSERT_EQ(m.vertex_count(), 17u * 9u);
    ASSERT_EQ(m.normals.size(), m.vertex_count());
    ASSERT_EQ(m.tangents.size(), m.vertex_count());
    // Poles have one triangle per segment, every other ring two.
    EXPECT_EQ(m.triangle_count(), std::size_t(16 * 2 * (8 - 1)));
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
        EXPECT_NEAR(glm::length(m.positions[i]), 2.0f, 1e-5f);
        EXPECT_NEAR(glm::length(m.normals[i]), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::length(glm::vec3(m.tangents[i])), 1.0f, 1e-5f);
        EXPECT_NEAR(glm::dot(m.normals[i], glm::vec3(m.tangents[i])), 0.0f, 1e-5f);
        EXPECT_EQ(std::abs(m.tangents[i].w), 1.0f);
    }
    for (std::uint32_t idx : m.indices) {
        EXPECT_LT(idx, m.vertex_count());
    }
}

TEST(MeshTest, UvSphereTrianglesFaceOutward) {
    const tangent::Mesh m = tangent::make_uv_sphere(1.0f, 12, 6);
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
        const glm::vec3 a = m.positions[m.indices[3 * t]];
        const glm::vec3 b = m.positions[m.indices[3 * t + 1]];
        const glm::vec3 c = m.positions[m.indices[3 * t + 2]];
        const glm::vec3 n = glm::cross(b - a, c - a);
        EXPECT_GT(glm::dot(n, (a + b + c) / 3.0f), 0.0f) << "triangle " << t;
    }
}

TEST(MeshTest, ShippedFramesAgreeWithGeneratedOnes) {
    // The analytic frames of every shape must be what MikkTSpace-style generation finds (away from
    // UV seams, where generation sees one side only; the cube's faces have no seam inside them).
    const tangent::Mesh shapes[] = {tangent::make_torus(2.0f, 0.6f, 48, 24),
                                    tangent::make_plane(3.0f, 4), tangent::make_cube(2.0f)};
    for (const tangent::Mesh& m : shapes) {
        tangent::Mesh g = m;
        g.tangents.clear();
        tangent::generate_tangents(g);
        ASSERT_EQ(g.vertex_count(), m.vertex_count());
        const bool cube = m.vertex_count() == 24;
        for (std::size_t i = 0; i < m.vertex_count(); ++i) {
            const glm::vec2 uv = m.uvs[i];
            if (!cube && (uv.x == 0.0f || uv.x == 1.0f || uv.y == 0.0f || uv.y == 1.0f)) {
                continue;
            }
            EXPECT_EQ(g.tangents[i].w, m.tangents[i].w) << i;
            EXPECT_GT(glm::dot(glm::vec3(g.tangents[i]), glm::vec3(m.tangents[i])), 0.999f) << i;
        }
    }
}
