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

#include <functional>
#include <limits>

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
          tangent::GlProfile profile = tangent::GlProfile::Compatibility,
          bool authored_lods = false, int segments = 24)
        : gl(context(profile)) {
        if (!gl.ctx) {
            return;
        }
        r = gl.renderer(desc);
        tangent::CrowdDesc cd;
        cd.count = n;
        cd.texture_width = 32;
        cd.authored_lods = authored_lods;
        cd.segments = segments;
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
            // Every item at least once; perpixel: one instanced run per material.
            if (t == Tier::PerPixel) {
                EXPECT_EQ(s.draw_calls, 3);
            } else {
                EXPECT_GE(s.draw_calls, 100) << tangent::tier_name(t);
            }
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
        // dot3: its pair's L and H (3 floats each) and self-shadow colours (4 bytes) per vertex;
        // perpixel: its model matrix in its run's instance buffer.
        const std::size_t expected = t == Tier::Dot3       ? nv * (12 + 12 + 4)
                                     : t == Tier::PerPixel ? 16 * sizeof(float)
                                                           : 0;
        EXPECT_EQ(s.bytes_uploaded, expected) << tangent::tier_name(t);
        EXPECT_EQ(s.pairs_recomputed, t == Tier::Dot3 ? 1u : 0u) << tangent::tier_name(t);
        EXPECT_EQ(c.frame().bytes_uploaded, 0u) << tangent::tier_name(t);  // still again
    }
}

// The fallback: client arrays, every draw counted in full, and not one buffer call; the picture
// is the one the buffers give.
TEST(ScaleGLTest, WithoutVertexBuffersEveryDrawHandsItsArraysAndNoBufferCallIsMade) {
    for (const Tier t : kTiers) {
        tangent::RendererDesc full = forced(t);
        full.lod_pixels = 0.0;  // every draw its full index list (the levels: the test below)
        Crowd with(50, full);
        ASSERT_TRUE(with.r);
        with.frame();
        with.frame();
        const tangent::Image8 buffered = with.gl.ctx->read_pixels();
        with.r.reset();
        with.gl.ctx.reset();

        tangent::RendererDesc no_buffers = forced(t, false);
        no_buffers.lod_pixels = 0.0;
        Crowd without(50, no_buffers);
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
        d.instance_runs = instanced;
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
            // One node moves: its own matrix is written again, nothing else.
            ASSERT_TRUE(c.turn(7));
            EXPECT_EQ(c.frame().bytes_uploaded, 16 * sizeof(float));
            // Two far apart in the same run (items 7 and 52, material 1 of 3): the span between.
            ASSERT_TRUE(c.turn(7));
            ASSERT_TRUE(c.turn(52));
            EXPECT_EQ(c.frame().bytes_uploaded, (52 / 3 - 7 / 3 + 1) * 16 * sizeof(float));
        }
    }
    EXPECT_EQ(draws[0], 60);
    EXPECT_EQ(draws[1], 3);  // one run per material
    EXPECT_LT(tangent::compare_images(images[1], images[0]).rmse, 2e-3);
}

// Levels of detail (tangent/mesh_lod.hpp): a crowd far enough away draws its spheres' coarser level
// in perpixel, within half a pixel of the full mesh, with no new buffer after the first frame and
// the same picture from client arrays; the picture moves by little against the full meshes' and
// the reference. Near (the camera moved in), the middle of the crowd draws full meshes again. The
// fixed-function tiers, which light at the vertices, always draw the full mesh.
struct LodRun {
    tangent::Image8 image;
    std::size_t triangles = 0, lod_items = 0;
    double against_reference = 0.0;
};

static LodRun lod_run(Tier t, double lod_pixels, bool buffers, bool authored = false) {
    tangent::RendererDesc d = forced(t, buffers);
    d.lod_pixels = lod_pixels;
    Crowd c(400, d, tangent::GlProfile::Compatibility, authored);
    LodRun out;
    if (!c.r) {
        ADD_FAILURE() << "no context";
        return out;
    }
    const tangent::PreparedMesh& mesh = *c.r->mesh(c.nodes.mesh);
    EXPECT_EQ(c.r->mesh_lods(c.nodes.mesh).empty(), lod_pixels == 0.0);
    c.frame();
    const tangent::FrameStats s = c.frame();
    if (buffers && t == Tier::PerPixel) {
        EXPECT_EQ(s.bytes_uploaded, 0u);
        // The levels' indices are 16-bit in the element buffer: the mesh's GPU copy stays within
        // 1.2x the full mesh's vertex and index bytes (beside the run's instance matrices).
        const std::size_t mesh_bytes =
            mesh.mesh.positions.size() * 12 * sizeof(float) + mesh.mesh.indices.size() * 4;
        EXPECT_LE(double(s.buffer_bytes - 400 * 16 * sizeof(float)), 1.2 * double(mesh_bytes));
    }
    out = {c.gl.ctx->read_pixels(), s.triangles, s.lod_items,
           tangent::compare_images(c.gl.ctx->read_pixels(),
                                   testutil::reference_of(c.scene.frame(kW, kH), *c.r))
               .rmse};
    if (lod_pixels > 0.0 && t != Tier::Gouraud) {
        // The camera walks up to the grid: the spheres in front of it draw full meshes.
        EXPECT_TRUE(
            c.scene.set_matrix(c.nodes.camera, glm::translate(glm::dmat4(1.0), {0.0, 0.0, 6.0})));
        EXPECT_LT(c.frame().lod_items, 400u);
    }
    EXPECT_TRUE(tangent::drain_gl_errors().empty()) << tangent::tier_name(t);
    return out;
}

// Renderer::set_lod_pixels, live: turned on after the meshes were added and drawn, the levels are
// built then and the element buffer is made again with them; the picture is the one a renderer
// created with the same bound draws. Off again, full meshes and the levels kept; a bad value
// changes nothing.
TEST(ScaleGLTest, LevelsOfDetailTurnOnAndOffLive) {
    Crowd c(400, forced(Tier::PerPixel));
    ASSERT_TRUE(c.r);
    c.frame();
    const tangent::FrameStats full = c.frame();
    EXPECT_EQ(full.lod_items, 0u);
    EXPECT_TRUE(c.r->mesh_lods(c.nodes.mesh).empty());
    ASSERT_TRUE(c.r->set_lod_pixels(0.5));
    EXPECT_FALSE(c.r->mesh_lods(c.nodes.mesh).empty());
    EXPECT_EQ(c.r->desc().lod_pixels, 0.5);
    const tangent::FrameStats on = c.frame();
    EXPECT_EQ(on.lod_items, 400u);
    EXPECT_LT(double(on.triangles), 0.6 * double(full.triangles));
    EXPECT_GT(on.bytes_uploaded, 0u);  // the mesh's buffers again, with the levels' indices
    EXPECT_EQ(c.frame().bytes_uploaded, 0u);
    const tangent::Image8 live = c.gl.ctx->read_pixels();
    for (const double bad : {-1.0, std::numeric_limits<double>::quiet_NaN()}) {
        const tangent::Status st = c.r->set_lod_pixels(bad);
        ASSERT_FALSE(st);
        EXPECT_NE(st.error().find("lod_pixels"), std::string::npos) << st.error();
        EXPECT_EQ(c.r->desc().lod_pixels, 0.5);
    }
    ASSERT_TRUE(c.r->set_lod_pixels(0.0));
    const tangent::FrameStats off = c.frame();
    EXPECT_EQ(off.lod_items, 0u);
    EXPECT_EQ(off.triangles, full.triangles);
    EXPECT_EQ(off.bytes_uploaded, 0u);
    EXPECT_FALSE(c.r->mesh_lods(c.nodes.mesh).empty());
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    // Last: lod_run makes its own context current.
    EXPECT_LT(tangent::compare_images(live, lod_run(Tier::PerPixel, 0.5, true).image).rmse, 1e-6);
}

TEST(ScaleGLTest, AskedForLevelsFarItemsDrawACoarserOne) {
    for (const Tier t : kTiers) {
        const LodRun full = lod_run(t, 0.0, true), lod = lod_run(t, 0.5, true);
        const LodRun client = lod_run(t, 0.5, false);
        const bool levels = t != Tier::Gouraud;
        EXPECT_EQ(full.lod_items, 0u);
        EXPECT_EQ(lod.lod_items, levels ? 400u : 0u) << tangent::tier_name(t);
        EXPECT_EQ(client.lod_items, lod.lod_items) << tangent::tier_name(t);
        if (levels) {
            EXPECT_LT(double(lod.triangles), 0.6 * double(full.triangles));
        } else {
            EXPECT_EQ(lod.triangles, full.triangles) << tangent::tier_name(t);
        }
        // Measured (320x180, spheres ~7 px across): perpixel 0.0138 between the two, 0.0193 and
        // 0.0242 against the reference; dot3 0.0170, 0.0214 and 0.0269. The geometry is within
        // 0.22 px; the rest is the shading re-interpolated across larger faces (normals, texture
        // coordinates, dot3's light and half vectors) on tiny, bumped, shiny spheres, which is why
        // the levels are an opt-in. Gouraud, lit at the vertices, would move by 0.0239 and reach
        // 0.0343 (1.43x): it takes none.
        const double moved = tangent::compare_images(lod.image, full.image).rmse;
        EXPECT_LT(moved, levels ? 0.02 : 1e-9) << tangent::tier_name(t);
        EXPECT_LT(tangent::compare_images(client.image, lod.image).rmse, 1e-3);
        EXPECT_LT(lod.against_reference, full.against_reference * (levels ? 1.4 : 1.0) + 1e-6);
        std::printf(
            "%s: %zu -> %zu triangles, RMSE %.4f between them; against the reference "
            "%.4f (full) %.4f (levels)\n",
            tangent::tier_name(t).data(), full.triangles, lod.triangles, moved,
            full.against_reference, lod.against_reference);
        testutil::save_if_asked("TANGENT_LOD_DIR", std::string(tangent::tier_name(t)) + "_full",
                                full.image);
        testutil::save_if_asked("TANGENT_LOD_DIR", std::string(tangent::tier_name(t)) + "_lod",
                                lod.image);
    }
}

// A sphere that carries its own levels (CrowdDesc::authored_lods: spheres of 12, 8 and 6 segments,
// as a game's asset carries them) draws them where the bound allows, measured as simplified ones
// are (0.065, 0.124 and 0.25 of the radius off): every sphere under a quarter of a pixel draws the
// 12-segment sphere and under half a pixel the 8-segment one, the very picture of a crowd whose
// sphere is that one, in both tiers that take levels and from client arrays too. The bound is
// geometric: the 12-segment level moves the picture by RMSE 0.0202 (perpixel) and 0.0229 (dot3),
// the 8-segment one by 0.0346 and 0.0398, where the simplified 224-triangle level moved it 0.0138.
TEST(ScaleGLTest, AuthoredLevelsDrawTheMeshesTheyWereMadeFrom) {
    const auto plain = [](Tier t, int segments) {  // the crowd with the coarser sphere alone
        Crowd d(400, forced(t), tangent::GlProfile::Compatibility, false, segments);
        if (!d.r) {
            return tangent::Image8{};
        }
        d.frame();
        d.frame();
        return d.gl.ctx->read_pixels();
    };
    for (const Tier t : kTiers) {
        const LodRun full = lod_run(t, 0.0, true, true), quarter = lod_run(t, 0.25, true, true);
        const LodRun client = lod_run(t, 0.25, false, true), half = lod_run(t, 0.5, true, true);
        const bool levels = t != Tier::Gouraud;
        const std::size_t passes = t == Tier::Dot3 ? 2 : 1;
        EXPECT_EQ(quarter.lod_items, levels ? 400u : 0u) << tangent::tier_name(t);
        EXPECT_EQ(quarter.triangles, passes * 400 * (levels ? 120 : 528)) << tangent::tier_name(t);
        EXPECT_EQ(half.triangles, passes * 400 * (levels ? 48 : 528)) << tangent::tier_name(t);
        if (levels) {
            EXPECT_EQ(tangent::compare_images(quarter.image, plain(t, 12)).rmse, 0.0)
                << tangent::tier_name(t);
            EXPECT_EQ(tangent::compare_images(half.image, plain(t, 8)).rmse, 0.0)
                << tangent::tier_name(t);
        } else {
            EXPECT_EQ(tangent::compare_images(quarter.image, full.image).rmse, 0.0);
        }
        EXPECT_LT(tangent::compare_images(client.image, quarter.image).rmse, 1e-3);
        std::printf("%s, authored levels: %zu -> %zu and %zu triangles, RMSE %.4f and %.4f\n",
                    tangent::tier_name(t).data(), full.triangles, quarter.triangles, half.triangles,
                    tangent::compare_images(quarter.image, full.image).rmse,
                    tangent::compare_images(half.image, full.image).rmse);
    }
}

// dot3 lights at the vertices what perpixel lights per pixel: the light and half vectors, and a
// spot's falloff. Its items take a level only where those would not move on larger faces: no spot
// reaches the item, and the eye and every point light are at least 10 of its bounding radii away
// (tangent::vertex_lighting_allows_lod). perpixel items take theirs in every case.
TEST(ScaleGLTest, Dot3ItemsKeepTheirFullMeshWhereASpotOrANearLightReachesThem) {
    const auto lod_items = [](Tier t, const std::function<void(Crowd&)>& change) {
        tangent::RendererDesc d = forced(t);
        d.lod_pixels = 0.5;
        Crowd c(400, d);
        if (!c.r) {
            ADD_FAILURE() << "no context";
            return std::size_t(0);
        }
        change(c);
        return c.frame().lod_items;
    };
    const auto none = [](Crowd&) {};
    const auto spot = [](Crowd& c) {
        tangent::SceneLight l;
        l.spot = tangent::SpotCone{0.0, 3.0};
        EXPECT_TRUE(c.scene.set_light(c.nodes.light, l));
    };
    // The light 2 units in front of the first sphere: the spheres within 10 radii (the unit
    // sphere's bounds: sqrt(3)) of it keep their full meshes, the rest take a level.
    std::size_t near = 0;
    const auto near_light = [&near](Crowd& c) {
        c.scene.update();  // world() reads the last update's matrices
        const glm::dvec3 first(c.scene.world(c.nodes.nodes[0]).value()[3]);
        const glm::dvec3 light = first + glm::dvec3(0.0, 0.0, 2.0);
        EXPECT_TRUE(c.scene.set_matrix(c.nodes.light, glm::translate(glm::dmat4(1.0), light)));
        near = 0;
        for (const tangent::NodeHandle n : c.nodes.nodes) {
            near += glm::length(glm::dvec3(c.scene.world(n).value()[3]) - light) <
                    10.0 * std::sqrt(3.0);
        }
    };
    EXPECT_EQ(lod_items(Tier::Dot3, none), 400u);
    EXPECT_EQ(lod_items(Tier::Dot3, spot), 0u);
    const std::size_t near_lod_items = lod_items(Tier::Dot3, near_light);
    EXPECT_EQ(near_lod_items, 400u - near);
    EXPECT_GT(near, 10u);
    EXPECT_LT(near, 100u);
    for (const auto& change : {std::function<void(Crowd&)>(none), std::function<void(Crowd&)>(spot),
                               std::function<void(Crowd&)>(near_light)}) {
        EXPECT_EQ(lod_items(Tier::PerPixel, change), 400u);
        EXPECT_EQ(lod_items(Tier::Gouraud, change), 0u);
    }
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
