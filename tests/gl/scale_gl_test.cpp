// Scale (DESIGN §12): what each frame hands the driver. Static data lives in buffers and is
// uploaded once; a moved node costs only its own recomputed vectors; without the vertex buffer
// feature no buffer entry point is called and every draw counts its client arrays; an instanced
// run draws the same picture as the draws it replaces.
#include "../unit/gltf_fixture.hpp"
#include "headless_gl.hpp"

#include <tangent/gltf.hpp>
#include <tangent/scene_assembly.hpp>

#include <tangent/crowd.hpp>
#include <tangent/scene.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <gtest/gtest.h>

namespace {

using tangent::Feature;
using tangent::Tier;

constexpr int kW = 320, kH = 180;

tangent::HeadlessDesc context(tangent::GlProfile profile = tangent::GlProfile::Compatibility) {
    tangent::HeadlessDesc d{kW, kH};
    d.profile = profile;
    return d;
}

struct Crowd {
    testutil::HeadlessGl gl;
    std::unique_ptr<tangent::Renderer> r;
    tangent::Scene scene;
    tangent::CrowdNodes nodes;

    Crowd(int n, tangent::RendererDesc desc,
          tangent::GlProfile profile = tangent::GlProfile::Compatibility)
        : gl(context(profile)) {
        if (!gl.ctx) {
            return;
        }
        r = gl.renderer(desc);
        tangent::CrowdDesc cd;
        cd.count = n;
        cd.texture_width = 32;
        nodes = tangent::add_crowd(*r, scene, cd);
    }
    const tangent::FrameStats& frame() {
        scene.update();
        return r->render(scene.frame(kW, kH));
    }
    std::size_t vertices() const { return r->mesh(nodes.mesh)->mesh.positions.size(); }
    // Turns node `i` about its vertical axis (it stays where it is, uniform).
    bool turn(std::size_t i) {
        const glm::dmat4 world = scene.world(nodes.nodes[i]).value();
        return bool(scene.set_matrix(nodes.nodes[i], glm::rotate(world, 0.3, {0.0, 1.0, 0.0})));
    }
};

tangent::RendererDesc forced(Tier t, bool buffers = true) {
    tangent::RendererDesc d;
    d.mask.technique = t;
    if (!buffers) {
        d.mask.disabled_extensions = {"GL_ARB_vertex_buffer_object"};
    }
    return d;
}

const Tier kTiers[] = {Tier::Gouraud, Tier::Dot3, Tier::PerPixel};

}  // namespace

TEST(ScaleGLTest, AStaticCrowdUploadsNothingAfterItsFirstFrameInEveryTier) {
    for (const Tier t : kTiers) {
        Crowd c(100, forced(t));
        ASSERT_TRUE(c.r);
        const tangent::FrameStats first = c.frame();
        EXPECT_GT(first.bytes_uploaded, 0u) << tangent::tier_name(t);
        EXPECT_GT(first.buffer_bytes, 0u) << tangent::tier_name(t);
        for (int f = 0; f < 3; ++f) {
            const tangent::FrameStats& s = c.frame();
            EXPECT_EQ(s.bytes_uploaded, 0u) << tangent::tier_name(t) << " frame " << f + 2;
            EXPECT_EQ(s.buffer_bytes, first.buffer_bytes) << tangent::tier_name(t);
            EXPECT_GE(s.draw_calls, 100) << tangent::tier_name(t);  // llvmpipe: one per item
        }
        EXPECT_GT(c.r->last_stats().feature_calls.of(Feature::VertexBufferObject), 0u);
        EXPECT_TRUE(tangent::drain_gl_errors().empty()) << tangent::tier_name(t);
    }
}

TEST(ScaleGLTest, OneMovingNodeOfAThousandUploadsOnlyItsOwnVectors) {
    for (const Tier t : kTiers) {
        Crowd c(1000, forced(t));
        ASSERT_TRUE(c.r);
        c.frame();
        c.frame();
        ASSERT_TRUE(c.turn(417));
        const tangent::FrameStats& s = c.frame();
        const std::size_t nv = c.vertices();
        // dot3: its pair's L and H (3 floats each) and self-shadow colours (4 bytes) per vertex.
        const std::size_t expected = t == Tier::Dot3 ? nv * (12 + 12 + 4) : 0;
        EXPECT_EQ(s.bytes_uploaded, expected) << tangent::tier_name(t);
        EXPECT_EQ(s.pairs_recomputed, t == Tier::Dot3 ? 1u : 0u) << tangent::tier_name(t);
        EXPECT_EQ(c.frame().bytes_uploaded, 0u) << tangent::tier_name(t);  // still again
    }
}

// The fallback: client arrays, every draw counted in full, and not one buffer call; the picture
// is the one the buffers give.
TEST(ScaleGLTest, WithoutVertexBuffersEveryDrawHandsItsArraysAndNoBufferCallIsMade) {
    for (const Tier t : kTiers) {
        Crowd with(50, forced(t));
        ASSERT_TRUE(with.r);
        with.frame();
        with.frame();
        const tangent::Image8 buffered = with.gl.ctx->read_pixels();
        with.r.reset();
        with.gl.ctx.reset();

        Crowd without(50, forced(t, false));
        ASSERT_TRUE(without.r);
        EXPECT_FALSE(without.r->active().has(Feature::VertexBufferObject));
        without.frame();
        const tangent::FrameStats& s = without.frame();
        EXPECT_EQ(s.feature_calls.of(Feature::VertexBufferObject), 0u) << tangent::tier_name(t);
        EXPECT_EQ(s.buffer_bytes, 0u);
        EXPECT_EQ(without.r->live_gl_objects().buffers, 0) << tangent::tier_name(t);
        // At least positions and indices for every draw call, every frame.
        const std::size_t per_draw =
            without.vertices() * 12 + without.r->mesh(without.nodes.mesh)->mesh.indices.size() * 4;
        EXPECT_GE(s.bytes_uploaded, per_draw * std::size_t(s.draw_calls)) << tangent::tier_name(t);
        const tangent::Image8 client = without.gl.ctx->read_pixels();
        EXPECT_LT(tangent::compare_images(client, buffered).rmse, 1e-3) << tangent::tier_name(t);
        EXPECT_TRUE(tangent::drain_gl_errors().empty()) << tangent::tier_name(t);
    }
}

class InstancingGLTest : public ::testing::TestWithParam<tangent::GlProfile> {};

TEST_P(InstancingGLTest, AnInstancedRunDrawsTheSameImageInOneCall) {
    tangent::Image8 images[2];
    int draws[2] = {};
    for (const bool instanced : {false, true}) {
        tangent::RendererDesc d = forced(Tier::PerPixel);
        d.instance_runs = instanced;  // llvmpipe leaves it off by default (its workaround)
        Crowd c(60, d, GetParam());
        ASSERT_TRUE(c.r);
        ASSERT_TRUE(c.r->active().has(Feature::Instancing));
        c.frame();
        const tangent::FrameStats& s = c.frame();
        images[instanced] = c.gl.ctx->read_pixels();
        draws[instanced] = s.draw_calls;
        EXPECT_EQ(s.bytes_uploaded, 0u) << instanced;  // the matrices did not change
        EXPECT_EQ(s.feature_calls.of(Feature::Instancing) > 0, instanced);
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
        if (instanced) {
            // One node moves: its run's matrices are written again, nothing else.
            ASSERT_TRUE(c.turn(7));
            EXPECT_EQ(c.frame().bytes_uploaded, 20u * 16 * sizeof(float));  // 60 / 3 materials
        }
    }
    EXPECT_EQ(draws[0], 60);
    EXPECT_EQ(draws[1], 3);  // one run per material
    EXPECT_LT(tangent::compare_images(images[1], images[0]).rmse, 2e-3);
}

INSTANTIATE_TEST_SUITE_P(Profiles, InstancingGLTest,
                         ::testing::Values(tangent::GlProfile::Compatibility,
                                           tangent::GlProfile::Core),
                         [](const auto& info) {
                             return info.param == tangent::GlProfile::Core ? "core" : "compat";
                         });

// Effects on demand under animation: a glTF of 40 bumped quads, one of them animated (its
// translation keyed over 2 s); in dot3, posing the animation at a new time recomputes only that
// node's (node, light) pair and reuses the other 39, and a static frame recomputes none.
#include <tangent/scene_assembly.hpp>
#include "../unit/gltf_fixture.hpp"

TEST(ScaleGLTest, OneAnimatedNodeAmongManyRecomputesOnlyItsPairs) {
    namespace fx = gltf_fixture;
    const auto dir = fx::dir("animated-crowd");
    const auto path = fx::write(dir, "crowd", {}, [](nlohmann::json& j) {
        auto& nodes = j["nodes"];
        for (int i = 0; i < 40; ++i) {
            nodes.push_back(
                {{"mesh", 0}, {"translation", {(i % 8) * 2.5 - 9.0, (i / 8) * 2.5 - 5.0, -6.0}}});
            j["scenes"][0]["nodes"].push_back(nodes.size() - 1);
        }
        const int animated = int(nodes.size()) - 1;
        fx::add_channel(j, animated, "translation", {0, 2}, {0, 5, -6, 2, 5, -6});
    });
    auto g = tangent::load_gltf(path.string());
    ASSERT_TRUE(g) << g.error();
    testutil::HeadlessGl gl(context());
    ASSERT_TRUE(gl.ctx);
    auto r = gl.renderer(forced(Tier::Dot3));
    tangent::Scene scene;
    const tangent::GltfInstance inst = tangent::instantiate_gltf(*g, *r, scene);
    auto frame = [&] {
        scene.update();
        return r->render(scene.frame(kW, kH));
    };
    ASSERT_TRUE(tangent::animate_gltf(*g, inst, scene, 0, 0.0));
    const tangent::FrameStats first = frame();
    ASSERT_GE(first.pairs_recomputed, 40u);  // every visible quad and the lamp
    const std::size_t pairs = first.pairs_recomputed + first.pairs_reused;
    EXPECT_EQ(frame().pairs_recomputed, 0u);  // nothing moved
    ASSERT_TRUE(tangent::animate_gltf(*g, inst, scene, 0, 1.0));
    const tangent::FrameStats moved = frame();
    EXPECT_EQ(moved.pairs_recomputed, 1u);
    EXPECT_EQ(moved.pairs_reused, pairs - 1);
    EXPECT_FALSE(tangent::animate_gltf(*g, inst, scene, 3, 0.0));  // no animation 3
    std::filesystem::remove_all(dir);
}
