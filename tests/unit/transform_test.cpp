#include <tangent/light_vectors.hpp>
#include <tangent/mesh.hpp>
#include <tangent/transform.hpp>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

namespace {

// World-space reference for vertex i: frames transformed as the spec says, L and H in them.
struct Ref {
    glm::dvec3 l, h;
};
Ref world_reference(const tangent::Mesh& m, std::size_t i, const glm::dmat4& world,
                    glm::dvec3 light, glm::dvec3 eye) {
    const glm::dmat3 a(world);
    const glm::dvec3 p = glm::dvec3(world * glm::dvec4(glm::dvec3(m.positions[i]), 1.0));
    const glm::dvec3 t = glm::normalize(a * glm::dvec3(glm::vec3(m.tangents[i])));
    const glm::dvec3 n = glm::normalize(glm::transpose(glm::inverse(a)) * glm::dvec3(m.normals[i]));
    const glm::dvec3 b =
        glm::cross(n, t) * double(tangent::world_handedness(m.tangents[i].w, world));
    const glm::dvec3 l = light - p, v = eye - p;
    const glm::dvec3 h = glm::normalize(l) + glm::normalize(v);
    return {{glm::dot(t, l), glm::dot(b, l), glm::dot(n, l)},
            {glm::dot(t, h), glm::dot(b, h), glm::dot(n, h)}};
}

// The engine's path: decompose, bake the stretch, move light/eye into baked space, run the kernel.
double worst_angle(const tangent::Mesh& mesh, const glm::dmat4& world, glm::dvec3 light,
                   glm::dvec3 eye) {
    const tangent::ObjectFrame f = tangent::decompose_world(world);
    EXPECT_FALSE(f.singular);
    const tangent::Mesh baked = f.uniform ? mesh : tangent::bake_stretch(mesh, f.stretch);
    const auto s = tangent::make_lighting_streams(baked);
    tangent::LightVectorRequest r;
    r.light = glm::vec3(tangent::world_point_to_baked(f, light));
    r.eye = glm::vec3(tangent::world_point_to_baked(f, eye));
    std::vector<float> l(3 * s.count), h(3 * s.count);
    const tangent::VertexRange all{0, std::uint32_t(s.count)};
    tangent::compute_light_vectors(s, r, std::span(&all, 1), l.data(), h.data());
    double worst = 0.0;
    for (std::size_t i = 0; i < s.count; ++i) {
        const Ref ref = world_reference(mesh, i, world, light, eye);
        const glm::dvec3 ol(l[3 * i], l[3 * i + 1], l[3 * i + 2]);
        const glm::dvec3 oh(h[3 * i], h[3 * i + 1], h[3 * i + 2]);
        auto ang = [](glm::dvec3 a, glm::dvec3 b) {
            return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0));
        };
        worst = std::max({worst, ang(ol, ref.l), ang(oh, ref.h)});
    }
    return worst;
}

const tangent::Mesh& sphere() {
    static const tangent::Mesh m = tangent::make_uv_sphere(1.0f, 24, 12);
    return m;
}

}  // namespace

TEST(TransformTest, NonUniformScaleMatchesTheWorldSpaceReference) {
    glm::dmat4 w = glm::translate(glm::dmat4(1.0), glm::dvec3(1, -2, 3));
    w = glm::rotate(w, 0.7, glm::normalize(glm::dvec3(1, 2, 0.5)));
    w = glm::scale(w, glm::dvec3(3.0, 0.25, 1.5));
    const tangent::ObjectFrame f = tangent::decompose_world(w);
    EXPECT_FALSE(f.uniform);
    EXPECT_LT(worst_angle(sphere(), w, {4, 5, 6}, {-3, 1, 8}), 1e-5);
    // Using raw object space with the plain inverse (no baking) is measurably wrong.
    const glm::dmat4 inv = glm::inverse(w);
    tangent::LightVectorRequest r;
    r.light = glm::vec3(inv * glm::dvec4(4, 5, 6, 1));
    r.eye = glm::vec3(inv * glm::dvec4(-3, 1, 8, 1));
    const auto s = tangent::make_lighting_streams(sphere());
    std::vector<float> l(3 * s.count), h(3 * s.count);
    const tangent::VertexRange all{0, std::uint32_t(s.count)};
    tangent::compute_light_vectors(s, r, std::span(&all, 1), l.data(), h.data());
    double worst = 0.0;
    for (std::size_t i = 0; i < s.count; ++i) {
        const glm::dvec3 ref = world_reference(sphere(), i, w, {4, 5, 6}, {-3, 1, 8}).l;
        const glm::dvec3 o(l[3 * i], l[3 * i + 1], l[3 * i + 2]);
        worst = std::max(worst, std::acos(std::clamp(
                                    glm::dot(glm::normalize(o), glm::normalize(ref)), -1.0, 1.0)));
    }
    EXPECT_GT(worst, 0.05);
}

TEST(TransformTest, ShearFromANonUniformParentIsHandled) {
    glm::dmat4 parent = glm::scale(glm::dmat4(1.0), glm::dvec3(4.0, 1.0, 1.0));
    glm::dmat4 child = glm::rotate(glm::dmat4(1.0), 0.6, glm::dvec3(0, 0, 1));
    EXPECT_LT(worst_angle(sphere(), parent * child, {2, 7, 3}, {0, 0, 9}), 1e-5);
}

TEST(TransformTest, NegativeDeterminantMirrorsWindingAndHandedness) {
    const glm::dmat4 w = glm::scale(glm::rotate(glm::dmat4(1.0), 0.4, glm::dvec3(0, 1, 0)),
                                    glm::dvec3(-1.0, 1.0, 1.0));
    const tangent::ObjectFrame f = tangent::decompose_world(w);
    EXPECT_TRUE(f.mirrored);
    EXPECT_NEAR(glm::determinant(f.rotation), -1.0, 1e-12);
    EXPECT_EQ(tangent::world_handedness(1.0f, w), -1.0f);
    EXPECT_LT(worst_angle(sphere(), w, {3, 2, 5}, {0, 1, 7}), 1e-5);
    // Mirrored and non-uniform together.
    const glm::dmat4 w2 = glm::scale(glm::dmat4(1.0), glm::dvec3(2.0, -0.5, 1.0));
    EXPECT_LT(worst_angle(sphere(), w2, {3, 2, 5}, {0, 1, 7}), 1e-5);
    // Normals stay outward through a mirror.
    const glm::dmat3 nm = tangent::normal_matrix(w2);
    EXPECT_GT((nm * glm::dvec3(1, 0, 0)).x, 0.0);
    EXPECT_LT((nm * glm::dvec3(0, 1, 0)).y, 0.0);
}

TEST(TransformTest, ExtremeScalesNeitherOverflowNorUnderflow) {
    for (double s : {1e-20, 1e20}) {
        const glm::dmat4 w = glm::scale(glm::dmat4(1.0), glm::dvec3(s, 2 * s, s));
        const tangent::ObjectFrame f = tangent::decompose_world(w);
        EXPECT_FALSE(f.singular) << s;
        EXPECT_NEAR(f.scale / s, std::cbrt(2.0), 1e-9);
        EXPECT_NEAR(glm::determinant(f.stretch), 1.0, 1e-9);
        EXPECT_LT(worst_angle(sphere(), w, glm::dvec3(3, 4, 5) * s, glm::dvec3(-1, 2, 6) * s), 1e-5)
            << s;
        const glm::dmat3 nm = tangent::normal_matrix(w);
        for (int c = 0; c < 3; ++c) {
            for (int k = 0; k < 3; ++k) {
                EXPECT_TRUE(std::isfinite(nm[c][k]));
            }
        }
        EXPECT_NEAR(glm::length(glm::normalize(nm * glm::dvec3(0.3, 0.4, 0.5))), 1.0, 1e-12);
    }
}

TEST(TransformTest, FarFromTheOriginLosesNoPrecision) {
    // Object and light 1e6 units out; offsets that float world coordinates cannot hold there.
    const glm::dmat4 w = glm::translate(glm::dmat4(1.0), glm::dvec3(1e6, -1e6, 1e6));
    const glm::dvec3 light = glm::dvec3(1e6 + 1.3, -1e6 + 0.7, 1e6 + 2.1);
    const glm::dvec3 eye = glm::dvec3(1e6 - 0.4, -1e6 + 0.2, 1e6 + 3.3);
    EXPECT_LT(worst_angle(sphere(), w, light, eye), 1e-3);
    // What float world coordinates would have given: the light snapped to 1/16 units.
    const glm::vec3 lf(light);
    EXPECT_GT(glm::distance(glm::dvec3(lf), light), 1e-3);
}

TEST(TransformTest, ZeroScaleIsSingularNotNaN) {
    const glm::dmat4 w = glm::scale(glm::dmat4(1.0), glm::dvec3(1.0, 0.0, 1.0));
    EXPECT_TRUE(tangent::decompose_world(w).singular);
    const glm::dmat3 nm = tangent::normal_matrix(glm::dmat4(0.0));
    EXPECT_EQ(nm, glm::dmat3(1.0));
}
