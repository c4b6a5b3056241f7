#include <tangent/mesh.hpp>

#include <gtest/gtest.h>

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
