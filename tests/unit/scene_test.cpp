#include <tangent/frame_prep.hpp>
#include <tangent/scene.hpp>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

using tangent::NodeHandle;
using tangent::Scene;
using tangent::Trs;

namespace {

glm::dmat4 translate(double x, double y, double z) {
    return glm::translate(glm::dmat4(1.0), glm::dvec3(x, y, z));
}

// Every item takes the dot3 path with specular unless told otherwise: the tier that needs vectors.
tangent::ItemNeeds dot3(bool specular = true) {
    return {true, true, specular};
}

struct Prep {
    tangent::FramePreparer prep;
    std::shared_ptr<const tangent::PreparedMesh> mesh;
    tangent::PrepStats run(const tangent::FrameDesc& f, bool specular = true) {
        tangent::PrepStats s;
        const std::vector<tangent::PlannedItem> plan(f.items.size(), {mesh.get(), dot3(specular)});
        prep.prepare(f, plan, s);
        return s;
    }
};

// A camera at +Z looking at the origin, a point light, and `n` small spheres on a grid in view.
struct Grid {
    Scene scene;
    Prep prep;
    std::vector<NodeHandle> nodes;
    NodeHandle light;
    explicit Grid(int n, double light_range = 0.0) {
        prep.mesh = tangent::prepare_mesh(tangent::make_uv_sphere(0.4f, 8, 4));
        const NodeHandle cam = scene.create_node({}, "camera");
        EXPECT_TRUE(scene.set_trs(cam, Trs{{0, 0, 300}, {1, 0, 0, 0}, {1, 1, 1}}));
        EXPECT_TRUE(scene.set_camera(cam, {0.8, 0.1, 1000.0}));
        light = scene.create_node({}, "light");
        EXPECT_TRUE(scene.set_trs(light, Trs{{0, 0, 50}, {1, 0, 0, 0}, {1, 1, 1}}));
        EXPECT_TRUE(scene.set_light(
            light, {tangent::LightKind::Point, {1, 1, 1}, 1.0f, light_range, std::nullopt}));
        const int side = int(std::ceil(std::sqrt(double(n))));
        for (int i = 0; i < n; ++i) {
            const NodeHandle h = scene.create_node();
            EXPECT_TRUE(scene.set_matrix(
                h, translate((i % side - side / 2) * 1.0, (i / side - side / 2) * 1.0, 0.0)));
            EXPECT_TRUE(scene.set_mesh(h, prep.mesh, {0, 1}, {0, 1}));
            nodes.push_back(h);
        }
    }
};

// Vertices the mesh's triangles use: what the kernel computes (a UV sphere leaves two unused).
std::size_t referenced(const tangent::PreparedMesh& m) {
    std::size_t n = 0;
    for (const auto& r : m.referenced) {
        n += r.end - r.begin;
    }
    return n;
}

}  // namespace

TEST(SceneTest, WorldTransformsComposeDownTheHierarchy) {
    Scene s;
    const NodeHandle parent = s.create_node({}, "parent");
    const NodeHandle child = s.create_node(parent, "child");
    ASSERT_TRUE(s.set_matrix(parent, translate(10, 0, 0)));
    ASSERT_TRUE(s.set_trs(
        child, Trs{{0, 1, 0}, glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 0, 1)), {2, 2, 2}}));
    s.update();
    const glm::dmat4 w = *s.world(child);
    const glm::dvec3 p = glm::dvec3(w * glm::dvec4(1, 0, 0, 1));  // x -> rotated to y, scaled 2
    EXPECT_NEAR(glm::distance(p, glm::dvec3(10, 3, 0)), 0.0, 1e-12);
    ASSERT_TRUE(s.set_matrix(parent, translate(0, 0, 5)));
    s.update();
    EXPECT_NEAR(
        glm::distance(glm::dvec3(*s.world(child) * glm::dvec4(0, 0, 0, 1)), glm::dvec3(0, 1, 5)),
        0.0, 1e-12);
    EXPECT_EQ(*s.name(child), "child");
    EXPECT_EQ(s.children(parent).size(), 1u);
    EXPECT_EQ(s.roots().size(), 1u);
}

TEST(SceneTest, OnlyDirtySubtreesAreRecomputed) {
    Scene s;
    std::vector<NodeHandle> roots;
    for (int r = 0; r < 10; ++r) {
        const NodeHandle root = s.create_node();
        for (int c = 0; c < 9; ++c) {
            s.create_node(root);
        }
        roots.push_back(root);
    }
    s.update();
    EXPECT_EQ(s.stats().worlds_updated, 100u);
    s.update();
    EXPECT_EQ(s.stats().worlds_updated, 0u);  // nothing changed
    ASSERT_TRUE(s.set_matrix(roots[3], translate(1, 2, 3)));
    ASSERT_TRUE(
        s.set_matrix(s.children(roots[3])[4], translate(0, 1, 0)));  // inside the same subtree
    s.update();
    EXPECT_EQ(s.stats().worlds_updated, 10u);  // the root and its 9 children, once each
}

TEST(SceneTest, StaleHandlesAreDetected) {
    Scene s;
    const NodeHandle a = s.create_node();
    const NodeHandle b = s.create_node(a);
    ASSERT_TRUE(s.destroy_node(a));  // and b with it
    EXPECT_FALSE(s.alive(a));
    EXPECT_FALSE(s.alive(b));
    EXPECT_EQ(s.node_count(), 0u);
    const NodeHandle c = s.create_node();  // reuses a slot with a new generation
    EXPECT_TRUE(s.alive(c));
    EXPECT_FALSE(s.alive(a));
    const auto r = s.set_matrix(a, glm::dmat4(1.0));
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().find("stale or invalid node handle"), std::string::npos);
    EXPECT_FALSE(s.world(b));
    EXPECT_FALSE(s.destroy_node(b));
}

TEST(SceneTest, NodesOutsideTheFrustumAreCulled) {
    Grid g(4);
    ASSERT_TRUE(g.scene.set_matrix(g.nodes[0], translate(0, 0, 500)));   // behind the camera
    ASSERT_TRUE(g.scene.set_matrix(g.nodes[1], translate(5000, 0, 0)));  // far to the side
    g.scene.update();
    const auto& f = g.scene.frame(320, 180);
    EXPECT_EQ(f.items.size(), 2u);
    EXPECT_EQ(g.scene.stats().nodes_culled, 2u);
    EXPECT_EQ(g.scene.stats().nodes_visible, 2u);
}

TEST(SceneTest, AStaticSceneUpdatesNoVerticesAfterTheFirstFrame) {
    Grid g(100);
    g.scene.update();
    const auto first = g.prep.run(g.scene.frame(320, 180));
    EXPECT_EQ(first.pairs_recomputed, 100u);
    EXPECT_EQ(first.vertices_updated, 100u * referenced(*g.prep.mesh));
    for (int k = 0; k < 3; ++k) {
        g.scene.update();
        const auto again = g.prep.run(g.scene.frame(320, 180));
        EXPECT_EQ(again.vertices_updated, 0u);
        EXPECT_EQ(again.pairs_reused, 100u);
        EXPECT_EQ(g.scene.stats().worlds_updated, 0u);
    }
}

TEST(SceneTest, OneMovingNodeAmongTenThousandUpdatesOnlyItsVertices) {
    Grid g(10000);
    g.scene.update();
    g.prep.run(g.scene.frame(320, 180));
    ASSERT_TRUE(g.scene.set_matrix(g.nodes[1234], translate(0.25, 0.5, 1.0)));
    g.scene.update();
    EXPECT_EQ(g.scene.stats().worlds_updated, 1u);
    const auto s = g.prep.run(g.scene.frame(320, 180));
    EXPECT_EQ(s.pairs_recomputed, 1u);
    EXPECT_EQ(s.pairs_reused, 9999u);
    EXPECT_EQ(s.vertices_updated, referenced(*g.prep.mesh));
}

TEST(SceneTest, TurningSpecularOffDropsHalfVectorWorkToZero) {
    Grid g(50);
    g.scene.update();
    const auto with = g.prep.run(g.scene.frame(320, 180), true);
    EXPECT_GT(with.half_vectors_updated, 0u);
    // The light moves, so L is recomputed; without specular no H is.
    ASSERT_TRUE(g.scene.set_trs(g.light, Trs{{1, 0, 50}, {1, 0, 0, 0}, {1, 1, 1}}));
    g.scene.update();
    const auto without = g.prep.run(g.scene.frame(320, 180), false);
    EXPECT_EQ(without.pairs_recomputed, 50u);
    EXPECT_GT(without.vertices_updated, 0u);
    EXPECT_EQ(without.half_vectors_updated, 0u);
}

TEST(SceneTest, ALightOutOfRangeCostsNothing) {
    Grid g(20, /*light_range=*/10.0);  // the light is 50 units from the grid
    g.scene.update();
    const auto& f = g.scene.frame(320, 180);
    EXPECT_EQ(f.lights.size(), 0u);
    EXPECT_EQ(g.scene.stats().lights, 1u);
    EXPECT_EQ(g.scene.stats().lights_used, 0u);
    EXPECT_EQ(g.scene.stats().pairs_planned, 0u);
    for (const auto& item : f.items) {
        EXPECT_TRUE(item.lights.empty());
    }
    const auto s = g.prep.run(f);
    EXPECT_EQ(s.pairs_recomputed + s.pairs_reused, 0u);
    EXPECT_EQ(s.vertices_updated, 0u);
    // In range again: it reaches them.
    ASSERT_TRUE(g.scene.set_trs(g.light, Trs{{0, 0, 5}, {1, 0, 0, 0}, {1, 1, 1}}));
    g.scene.update();
    EXPECT_GT(g.scene.frame(320, 180).lights.size(), 0u);
    EXPECT_GT(g.scene.stats().pairs_planned, 0u);
}

TEST(SceneTest, DirectionalLightsShineAlongTheNodesMinusZ) {
    Scene s;
    const NodeHandle l = s.create_node();
    // Rotated 90° about +X its -Z points up (+Y): it shines upwards, so it lies towards -Y.
    ASSERT_TRUE(s.set_trs(
        l, Trs{{0, 0, 0}, glm::angleAxis(glm::radians(90.0), glm::dvec3(1, 0, 0)), {1, 1, 1}}));
    ASSERT_TRUE(
        s.set_light(l, {tangent::LightKind::Directional, {1, 1, 1}, 1.0f, 0.0, std::nullopt}));
    const NodeHandle m = s.create_node();
    ASSERT_TRUE(s.set_mesh(m, tangent::prepare_mesh(tangent::make_cube(1.0f)), {0, 1}, {0, 1}));
    s.update();
    const auto& f = s.frame(64, 64);
    ASSERT_EQ(f.lights.size(), 1u);
    EXPECT_NEAR(glm::distance(f.lights[0].direction, glm::dvec3(0, -1, 0)), 0.0, 1e-12);
}

// The kept frame: a still scene and a few moved nodes change only their items' worlds (named in
// changed_items, the version stepping from base_version), and the preparer's vectors then equal a
// fresh preparer's on the same frame. Anything else builds the frame anew (base_version 0).
TEST(SceneTest, MovedNodesUpdateTheKeptFrameAndTheVectorsMatchAFullPrepare) {
    Grid g(400);
    g.scene.update();
    const tangent::FrameDesc& f0 = g.scene.frame(320, 180);
    EXPECT_EQ(f0.base_version, 0u);
    const std::uint64_t v0 = f0.version;
    g.prep.run(f0);
    g.scene.update();
    const tangent::FrameDesc& still = g.scene.frame(320, 180);
    EXPECT_EQ(still.version, v0);
    EXPECT_EQ(still.base_version, v0);
    EXPECT_TRUE(still.changed_items.empty());
    EXPECT_EQ(g.prep.run(still).pairs_recomputed, 0u);

    for (const int i : {17, 250}) {
        ASSERT_TRUE(g.scene.set_matrix(
            g.nodes[std::size_t(i)],
            glm::rotate(g.scene.world(g.nodes[std::size_t(i)]).value(), 0.4, {0.0, 1.0, 0.0})));
    }
    g.scene.update();
    const tangent::FrameDesc& moved = g.scene.frame(320, 180);
    EXPECT_EQ(moved.base_version, v0);
    EXPECT_EQ(moved.version, v0 + 1);
    ASSERT_EQ(moved.changed_items.size(), 2u);
    for (const std::uint32_t item : moved.changed_items) {
        const NodeHandle n{std::uint32_t(moved.items[item].id & 0xffffffffu),
                           std::uint32_t(moved.items[item].id >> 32)};
        EXPECT_EQ(moved.items[item].world, g.scene.world(n).value());
    }
    const std::vector<tangent::PlannedItem> plan(moved.items.size(), {g.prep.mesh.get(), dot3()});
    tangent::PrepStats kept_stats, fresh_stats;
    const auto& kept = g.prep.prep.prepare(moved, plan, kept_stats);
    EXPECT_EQ(kept_stats.pairs_recomputed, 2u);
    tangent::FramePreparer fresh;
    tangent::FrameDesc full = moved;
    full.version = full.base_version = 0;  // everything looked at
    const auto& all = fresh.prepare(full, plan, fresh_stats);
    ASSERT_EQ(kept.size(), all.size());
    for (std::size_t i = 0; i < all.size(); ++i) {
        ASSERT_EQ(kept[i].vectors.size(), all[i].vectors.size()) << i;
        EXPECT_EQ(kept[i].model, all[i].model) << i;
        EXPECT_EQ(kept[i].vectors[0]->l, all[i].vectors[0]->l) << i;
        EXPECT_EQ(kept[i].vectors[0]->h, all[i].vectors[0]->h) << i;
    }

    // A light that moves, and a node that leaves the view: the frame is built anew.
    ASSERT_TRUE(g.scene.set_matrix(g.light, translate(5, 0, 50)));
    g.scene.update();
    EXPECT_EQ(g.scene.frame(320, 180).base_version, 0u);
    ASSERT_TRUE(g.scene.set_matrix(g.nodes[3], translate(0, 0, 5000)));
    g.scene.update();
    const tangent::FrameDesc& rebuilt = g.scene.frame(320, 180);
    EXPECT_EQ(rebuilt.base_version, 0u);
    EXPECT_EQ(rebuilt.items.size(), 399u);
}

// frame_bounds: a box is seen in three-quarter view from +Z, turned towards +X and above; a flat
// floor and a wall facing X are never seen edge-on (a two-sided plane filled 4 rows of pixels when
// the camera looked from +Z a little above).
TEST(SceneTest, FrameBoundsNeverLooksEdgeOnAtAFlatModel) {
    auto eye_dir = [](const tangent::Aabb& b) {
        const tangent::CameraDesc c = tangent::frame_bounds(b, 16.0 / 9.0);
        const glm::dvec3 eye(glm::inverse(c.view)[3]);
        return glm::normalize(eye - (b.min + b.max) * 0.5);
    };
    const tangent::Aabb box{{-1, -1, -1}, {1, 1, 1}, true};
    const tangent::CameraDesc c = tangent::frame_bounds(box, 1.0);
    const glm::dvec3 at = glm::normalize(glm::dvec3(0.6, 0.45, 1.0)) * std::sqrt(3.0 * 9.09);
    const glm::dmat4 want = glm::lookAt(at, glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    for (int k = 0; k < 16; ++k) {
        EXPECT_NEAR(c.view[k / 4][k % 4], want[k / 4][k % 4], 1e-9);
    }
    const glm::dvec3 three_quarter = eye_dir(box);
    EXPECT_GT(three_quarter.x, 0.4);  // turned: two faces of a box in view, and its top
    EXPECT_GT(three_quarter.y, 0.3);
    const glm::dvec3 floor = eye_dir({{-2, 0, -2}, {2, 0.01, 2}, true});
    EXPECT_GE(floor.y, std::sin(glm::radians(30.0)));
    const glm::dvec3 wall = eye_dir({{0, -2, -2}, {0.01, 2, 2}, true});
    EXPECT_GE(wall.x, std::sin(glm::radians(30.0)));
    const glm::dvec3 facing = eye_dir({{-2, -2, 0}, {2, 2, 0.01}, true});  // faces +Z already
    EXPECT_GE(facing.z, 0.8);
}

TEST(SceneTest, TheSceneNamesItsEnvironmentInEveryFrame) {
    tangent::Scene scene;
    scene.update();
    EXPECT_FALSE(scene.frame(64, 64).environment.valid());
    scene.set_environment({3, 7}, 0.5f, 1.25f);
    const tangent::FrameDesc& f = scene.frame(64, 64);
    EXPECT_EQ(f.environment.index, 3u);
    EXPECT_EQ(f.environment.generation, 7u);
    EXPECT_EQ(f.environment_intensity, 0.5f);
    EXPECT_EQ(f.environment_rotation, 1.25f);
    scene.set_environment({});
    EXPECT_FALSE(scene.frame(64, 64).environment.valid());
}

// A node attached to the view takes the camera's inverse view times its matrix in every frame():
// a still camera keeps the frame as it was (nothing moved), a moved one moves the node and its
// light with it; detached, it stays where it was; destroyed, it is forgotten.
TEST(SceneTest, ANodeAttachedToTheViewFollowsTheCamera) {
    tangent::Scene s;
    const tangent::NodeHandle key = s.create_node({}, "key");
    ASSERT_TRUE(s.set_light(key, {}));
    const glm::dmat4 in_view = glm::translate(glm::dmat4(1.0), glm::dvec3(-1.0, 1.0, 2.0));
    ASSERT_TRUE(s.attach_to_view(key, in_view));
    tangent::CameraDesc cam;
    cam.view = glm::lookAt(glm::dvec3(0, 0, 5), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    cam.projection = glm::perspective(0.8, 1.0, 0.1, 100.0);
    s.set_camera_override(cam);
    s.update();
    const std::uint64_t v0 = s.frame(64, 64).version;
    auto position = [&] { return glm::dvec3((*s.world(key))[3]); };
    const glm::dvec3 at = position();
    EXPECT_LT(glm::length(at - glm::dvec3(-1.0, 1.0, 7.0)), 1e-12);
    s.update();
    EXPECT_EQ(s.frame(64, 64).version, v0);  // still: kept
    EXPECT_EQ(s.stats().worlds_updated, 0u);
    cam.view = glm::lookAt(glm::dvec3(5, 0, 0), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    s.set_camera_override(cam);
    s.update();
    s.frame(64, 64);
    const glm::dvec3 moved = position();
    EXPECT_LT(glm::length(moved - glm::dvec3(7.0, 1.0, 1.0)), 1e-12);
    ASSERT_TRUE(s.attach_to_view(key, std::nullopt));
    cam.view = glm::lookAt(glm::dvec3(0, 5, 0.1), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    s.set_camera_override(cam);
    s.update();
    s.frame(64, 64);
    EXPECT_EQ(position(), moved);  // detached: where it was
    ASSERT_TRUE(s.attach_to_view(key, in_view));
    ASSERT_TRUE(s.destroy_node(key));
    s.update();
    s.frame(64, 64);                               // forgets it
    EXPECT_FALSE(s.attach_to_view(key, in_view));  // stale: an error
}
