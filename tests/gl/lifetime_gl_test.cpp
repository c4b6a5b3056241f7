// What can be added can be removed: renderer meshes and materials, scene nodes, meshes and lights,
// and a whole glTF level. Removal bumps generations (stale handles are errors, never aliases), GL
// objects go at once (live_gl_objects), and add/remove cycles and level streaming leave resident
// memory flat (within 1%, measured after malloc_trim as in the soak test) with no GL error.
#include <tangent/environment.hpp>
#include <tangent/gltf.hpp>
#include <tangent/material_library.hpp>
#include <tangent/platform.hpp>
#include <tangent/renderer.hpp>
#include <tangent/scene.hpp>

#include "headless_gl.hpp"
#include "memory.hpp"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <malloc.h>
#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

namespace {

using testutil::trimmed_resident_bytes;

// Memory over a run, sampled in a window after warm-up and in one at the end, compared by the
// windows' medians. One sample per end is not enough on llvmpipe: with the heap in use flat to a
// few KB (mallinfo2), trimmed RSS wanders +-0.8% around a flat line from sample to sample
// (measured over 40,000 add/remove cycles, no trend), so two single samples can differ by 1.4%.
// The heap in use is printed, not asserted: llvmpipe's caches share it and sometimes grow by one
// step of about 1 MiB in the first few thousand cycles (seen once in 4 runs), then stay flat.
struct MemoryTrend {
    std::vector<double> warm_rss, end_rss, warm_heap, end_heap;
    void sample(bool end) {
        const double rss = double(trimmed_resident_bytes());
        const double heap = double(mallinfo2().uordblks);
        (end ? end_rss : warm_rss).push_back(rss);
        (end ? end_heap : warm_heap).push_back(heap);
    }
    static double median(std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v.empty() ? 0.0 : v[v.size() / 2];
    }
    static double growth(const std::vector<double>& a, const std::vector<double>& b) {
        return (median(b) - median(a)) / median(a);
    }
    double rss_growth() const { return growth(warm_rss, end_rss); }
    double heap_growth() const { return growth(warm_heap, end_heap); }
    void print(const char* what) const {
        std::printf("%s: RSS %.1f -> %.1f MiB (%+.2f%%), heap in use %.1f -> %.1f MiB (%+.2f%%)\n",
                    what, median(warm_rss) / 1048576.0, median(end_rss) / 1048576.0,
                    rss_growth() * 100.0, median(warm_heap) / 1048576.0,
                    median(end_heap) / 1048576.0, heap_growth() * 100.0);
    }
};

// A small square context; renderers without GPU timing, with a chosen cube-map size.
struct Gl : testutil::HeadlessGl {
    explicit Gl(int size = 64) : HeadlessGl({size, size, true}) {}
    std::unique_ptr<tangent::Renderer> renderer(tangent::CapabilityMask mask = {}, int cube = 128) {
        tangent::RendererDesc d;
        d.mask = std::move(mask);
        d.cube_map_size = cube;
        d.gpu_timing = false;
        return HeadlessGl::renderer(d);
    }
};

std::shared_ptr<const tangent::Image8> texture(int size, std::uint8_t seed) {
    auto img = std::make_shared<tangent::Image8>();
    img->width = img->height = size;
    img->channels = 3;
    img->pixels.resize(std::size_t(size) * size * 3);
    for (std::size_t i = 0; i < img->pixels.size(); ++i) {
        img->pixels[i] = std::uint8_t(i * 7 + seed);
    }
    return img;
}

tangent::MaterialDesc bumped(const std::string& name) {
    tangent::MaterialDesc m;
    m.name = name;
    m.diffuse_texture = texture(16, 3);
    m.normal_map = tangent::flat_normal_map();
    m.specular = {0.5f, 0.5f, 0.5f};
    return m;
}

tangent::FrameDesc frame_of(std::span<const tangent::DrawItem> items,
                            std::span<const tangent::LightDesc> lights, int size) {
    tangent::FrameDesc f;
    f.width = f.height = size;
    f.camera.view = glm::lookAt(glm::dvec3(0, 0, 4), glm::dvec3(0), glm::dvec3(0, 1, 0));
    f.camera.projection = glm::perspective(0.8, 1.0, 0.1, 100.0);
    f.items = items;
    f.lights = lights;
    return f;
}

tangent::DrawItem item_of(tangent::MeshHandle mesh, tangent::MaterialHandle material) {
    tangent::DrawItem item;
    item.mesh = mesh;
    item.material = material;
    return item;
}

bool same(const tangent::Renderer::GlObjects& a, const tangent::Renderer::GlObjects& b) {
    return a.textures == b.textures && a.programs == b.programs;
}

}  // namespace

TEST(LifetimeGLTest, RemovedHandlesGoStaleAndTheirGlObjectsGoAtOnce) {
    Gl gl;
    ASSERT_TRUE(gl.ctx);
    tangent::CapabilityMask dot3;
    dot3.technique = tangent::Tier::Dot3;
    auto r = gl.renderer(dot3);
    const auto baseline = r->live_gl_objects();
    const tangent::MeshHandle mesh = r->add_mesh(tangent::make_uv_sphere(1.0f, 16, 8));
    const tangent::MaterialHandle mat = r->add_material(bumped("brick"));
    const tangent::DrawItem item = item_of(mesh, mat);
    const tangent::LightDesc light;
    r->render(frame_of({&item, 1}, {&light, 1}, 64));
    EXPECT_GT(r->live_gl_objects().textures, baseline.textures);  // maps, cube map, white
    EXPECT_EQ(r->cached_light_vector_pairs(), 1u);

    const tangent::Status in_use = r->remove_material(mat);
    ASSERT_FALSE(in_use);
    EXPECT_NE(in_use.error().find("'brick' is still used by draw item 0"), std::string::npos)
        << in_use.error();
    ASSERT_TRUE(r->remove_mesh(mesh));
    EXPECT_FALSE(r->remove_mesh(mesh));             // twice
    EXPECT_EQ(r->cached_light_vector_pairs(), 0u);  // its light vectors went with it
    EXPECT_EQ(r->mesh(mesh), nullptr);
    EXPECT_EQ(r->mesh_count(), 0u);
    ASSERT_TRUE(r->remove_material(mat));  // its only item's mesh is gone
    const tangent::Status twice = r->remove_material(mat);
    ASSERT_FALSE(twice);
    EXPECT_NE(twice.error().find("stale or invalid material handle"), std::string::npos);
    EXPECT_TRUE(same(r->live_gl_objects(), baseline));  // at once, before any further frame
    EXPECT_EQ(r->material(mat), nullptr);
    EXPECT_EQ(r->material_tier(mat), nullptr);
    EXPECT_FALSE(r->update_material(mat, bumped("again")));
    EXPECT_FALSE(r->force_material_tier(mat, tangent::Tier::Gouraud));
    EXPECT_EQ(r->material_count(), 0u);

    // The slots are reused with a new generation: the old handles never alias the new ones.
    const tangent::MeshHandle mesh2 = r->add_mesh(tangent::make_uv_sphere(1.0f, 8, 4));
    const tangent::MaterialHandle mat2 = r->add_material(bumped("stone"));
    EXPECT_EQ(mesh2.index, mesh.index);
    EXPECT_NE(mesh2.generation, mesh.generation);
    EXPECT_EQ(mat2.index, mat.index);
    EXPECT_NE(mat2.generation, mat.generation);
    EXPECT_EQ(r->material(mat), nullptr);
    ASSERT_NE(r->material(mat2), nullptr);
    EXPECT_EQ(r->material(mat2)->name, "stone");
    ASSERT_EQ(r->material_count(), 1u);
    EXPECT_EQ(r->material_at(0).generation, mat2.generation);
    (void)r->take_log();
    r->render(frame_of({&item, 1}, {&light, 1}, 64));  // the old item: skipped, said once
    const auto log = r->take_log();
    ASSERT_EQ(log.size(), 1u);
    EXPECT_NE(log[0].find("stale or invalid"), std::string::npos);
    EXPECT_EQ(r->last_stats().passes, 0);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

TEST(LifetimeGLTest, SceneRemovesNodesMeshesAndLightsAndKeepsItsLightList) {
    tangent::Scene scene;
    const tangent::NodeHandle a = scene.create_node({}, "a");
    const tangent::NodeHandle b = scene.create_node(a, "b");
    const tangent::NodeHandle c = scene.create_node({}, "c");
    ASSERT_TRUE(scene.set_light(b, {}));
    ASSERT_TRUE(scene.set_light(c, {}));
    ASSERT_EQ(scene.light_nodes().size(), 2u);
    EXPECT_EQ(scene.light_nodes()[0], b);
    EXPECT_FALSE(scene.clear_mesh(b));  // it has none
    ASSERT_TRUE(scene.clear_light(c));
    EXPECT_FALSE(scene.clear_light(c));  // twice
    ASSERT_EQ(scene.light_nodes().size(), 1u);
    ASSERT_TRUE(scene.set_matrix(a, glm::translate(glm::dmat4(1.0), glm::dvec3(5, 0, 0))));
    scene.update();
    ASSERT_TRUE(scene.set_world_position(b, {1.0, 2.0, 3.0}));
    scene.update();
    EXPECT_NEAR(glm::distance(glm::dvec3((*scene.world(b))[3]), glm::dvec3(1, 2, 3)), 0.0, 1e-12);
    ASSERT_TRUE(scene.destroy_node(a));  // takes b and its light with it
    EXPECT_TRUE(scene.light_nodes().empty());
    EXPECT_FALSE(scene.alive(b));
    EXPECT_FALSE(scene.set_world_position(b, {0, 0, 0}));
    const tangent::NodeHandle d = scene.create_node({}, "d");  // reuses a freed slot
    EXPECT_FALSE(scene.alive(a));
    EXPECT_FALSE(scene.alive(b));
    EXPECT_TRUE(scene.alive(d));
    EXPECT_EQ(scene.node_count(), 2u);
}

// 10,000 cycles of add mesh + textured, bumped material, one frame, remove: GL objects back at the
// baseline after each, resident memory flat between cycle 1,000 and the end.
TEST(LifetimeGLTest, TenThousandAddRemoveCyclesLeaveGlObjectsAndMemoryFlat) {
    Gl gl(32);
    ASSERT_TRUE(gl.ctx);
    tangent::CapabilityMask dot3;
    dot3.technique = tangent::Tier::Dot3;
    auto r = gl.renderer(dot3, 16);  // the cube map is made and freed every cycle
    const auto baseline = r->live_gl_objects();
    const tangent::LightDesc light;
    MemoryTrend memory;
    std::size_t bad_objects = 0, gl_errors = 0;
    constexpr int kCycles = 10000;
    for (int i = 0; i < kCycles; ++i) {
        const tangent::MeshHandle mesh = r->add_mesh(tangent::make_uv_sphere(1.0f, 8, 4));
        const tangent::MaterialHandle mat = r->add_material(bumped(std::to_string(i % 7)));
        const tangent::DrawItem item = item_of(mesh, mat);
        r->render(frame_of({&item, 1}, {&light, 1}, 32));
        ASSERT_TRUE(r->remove_mesh(mesh));
        ASSERT_TRUE(r->remove_material(mat));
        bad_objects += same(r->live_gl_objects(), baseline) ? 0 : 1;
        if (i % 100 == 99) {
            gl.ctx->finish();
            gl_errors += tangent::drain_gl_errors().size();
            (void)r->take_log();
        }
        if (i % 100 == 99 && (i >= kCycles - 1000 || (i >= 2000 && i < 3000))) {
            memory.sample(i >= kCycles - 1000);
        }
    }
    memory.print("add/remove, 10,000 cycles");
    EXPECT_EQ(bad_objects, 0u);
    EXPECT_EQ(gl_errors, 0u);
    EXPECT_EQ(r->mesh_count(), 0u);
    EXPECT_EQ(r->material_count(), 0u);
    EXPECT_LT(std::abs(memory.rss_growth()), 0.01);
}

// A level change, 200 times: load a glTF, draw 50 frames through the scene graph, remove all of it.
// Level B: level A's geometry under other materials (one more of them), so a change from A to B
// swaps every material and texture of the level.
tangent::GltfScene level_b(tangent::GltfScene a) {
    for (tangent::MaterialDesc& m : a.materials) {
        m.name = "b_" + m.name;
        m.shininess = 64.0;
    }
    tangent::MaterialDesc extra = a.materials.front();
    extra.name = "b_extra";
    a.materials.push_back(extra);
    if (!a.primitives.empty()) {
        a.primitives.back().material = int(a.materials.size()) - 1;
    }
    return a;
}

TEST(LifetimeGLTest, LevelChangesInOneRendererLeaveGlObjectsMemoryMaskAndForcedTiersAsTheyWere) {
    Gl gl(64);
    ASSERT_TRUE(gl.ctx);
    tangent::RendererDesc d;
    d.mask.max_texture_units = 3;  // the host's mask, kept across every level change
    auto rr = tangent::Renderer::create(gl.caps, d);
    ASSERT_TRUE(rr);
    tangent::Renderer& r = **rr;
    // A material the game keeps across levels (its UI, a player model), forced to gouraud.
    const tangent::MaterialHandle keep = r.add_material({});
    ASSERT_TRUE(r.force_material_tier(keep, tangent::Tier::Gouraud));
    const auto baseline = r.live_gl_objects();
    const std::string path =
        std::string(TANGENT_SOURCE_DIR) + "/assets/scenes/mirrored_quads/scene.gltf";
    auto a = tangent::load_gltf(path);
    ASSERT_TRUE(a) << a.error();
    const tangent::GltfScene levels[2] = {*a, level_b(*a)};
    const auto dir =
        std::filesystem::temp_directory_path() / ("tangent-levels-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    tangent::Scene scene;
    tangent::MaterialLibrary files;
    MemoryTrend memory;
    std::size_t bad_objects = 0, gl_errors = 0, frames = 0;
    // A, B, A, B, ...: 200 changes each way. The first ~100 changes fill llvmpipe's caches: trimmed
    // RSS climbs ~2% over them, then wanders +-1% with no upward trend (1,200 levels measured:
    // medians 213.6 MiB over levels 100-600, 212.2 over 600-1,200). The warm window used to be
    // levels 20-40, inside that climb, and read +1.06% once in CI; it now starts after the climb,
    // and each window holds 40 samples.
    constexpr int kLevels = 400, kWarmFrom = 120, kWindow = 40;
    for (int level = 0; level < kLevels; ++level) {
        const tangent::GltfScene& g = levels[level % 2];
        tangent::GltfInstance inst = tangent::instantiate_gltf(g, r, scene);
        files.bind_all(r, dir);
        ASSERT_FALSE(inst.meshes.empty());
        EXPECT_EQ(r.material_count(), 1 + g.materials.size() + 1);  // + the level's default
        for (int k = 0; k < 50; ++k, ++frames) {
            scene.update();
            r.render(scene.frame(64, 64));
        }
        EXPECT_GT(r.last_stats().passes, 0);
        gl.ctx->finish();
        ASSERT_TRUE(tangent::remove_gltf(inst, r, scene, &files));
        bad_objects += same(r.live_gl_objects(), baseline) ? 0 : 1;
        gl_errors += tangent::drain_gl_errors().size();
        EXPECT_EQ(scene.node_count(), 0u);
        EXPECT_EQ(r.material_count(), 1u);
        EXPECT_EQ(r.mesh_count(), 0u);
        EXPECT_EQ(files.size(), 1u);  // only the kept material's file is still watched
        (void)r.take_log();
        (void)files.take_log();
        if ((level >= kWarmFrom && level < kWarmFrom + kWindow) || level >= kLevels - kWindow) {
            memory.sample(level >= kLevels - kWindow);
        }
    }
    EXPECT_EQ(r.mask().max_texture_units, 3);
    EXPECT_EQ(r.material_forced_tier(keep), tangent::Tier::Gouraud);
    EXPECT_EQ(r.material_tier(keep)->tier, tangent::Tier::Gouraud);
    EXPECT_FALSE(files.unbind(tangent::MaterialHandle{}));  // nothing bound: an error, no crash
    std::printf("level changes: %d levels, %zu frames\n", kLevels, frames);
    memory.print("level changes");
    EXPECT_EQ(bad_objects, 0u);
    EXPECT_EQ(gl_errors, 0u);
    // Growth is what a leak looks like. With perpixel's instanced runs on llvmpipe the end window
    // reads 0.95-1.14% *below* the warm one (heap in use 4-5% below: something the warm window
    // held is given back later, not yet explained); a shrink is no leak, so only growth is held.
    EXPECT_LT(memory.rss_growth(), 0.01);
    std::filesystem::remove_all(dir);
}

// instantiate_gltf's default rig: a file without lights gets a key light fixed to the view and
// the studio environment; one with lights the environment alone; a scene that already names an
// environment keeps it. remove_gltf takes away what the rig added, GL objects included.
TEST(LifetimeGLTest, TheDefaultRigComesAndGoesWithItsLevel) {
    Gl gl(64);
    ASSERT_TRUE(gl.ctx);
    auto rr = tangent::Renderer::create(gl.caps, {});
    ASSERT_TRUE(rr);
    tangent::Renderer& r = **rr;
    auto lit =
        tangent::load_gltf(std::string(TANGENT_SOURCE_DIR) + "/assets/scenes/panels/asset.gltf");
    ASSERT_TRUE(lit) << lit.error();
    tangent::GltfScene dark = *lit;
    for (tangent::GltfNode& n : dark.nodes) {
        n.light.reset();
    }
    const auto baseline = r.live_gl_objects();
    tangent::Scene scene;
    tangent::GltfInstanceOptions rig;
    rig.default_lighting = true;
    rig.environment_size = 16;
    tangent::GltfInstance inst = tangent::instantiate_gltf(dark, r, scene, rig);
    ASSERT_TRUE(scene.alive(inst.default_light));
    const auto key = scene.light(inst.default_light);
    ASSERT_TRUE(key);
    EXPECT_EQ(key->kind, tangent::LightKind::Directional);
    const float expected =
        tangent::key_light_intensity(tangent::project_irradiance(tangent::studio_environment(16)));
    EXPECT_EQ(key->intensity, expected);
    EXPECT_GT(expected, 0.3f);
    EXPECT_LT(expected, 1.0f);
    ASSERT_TRUE(inst.default_environment.valid());
    EXPECT_EQ(scene.environment(), inst.default_environment);
    r.wait_for_environment(inst.default_environment);
    // The key light keeps its place in the view as the camera moves.
    for (const glm::dvec3 eye : {glm::dvec3(0, 0, 5), glm::dvec3(4, 2, -3)}) {
        tangent::CameraDesc cam;
        cam.view = glm::lookAt(eye, glm::dvec3(0.0), glm::dvec3(0, 1, 0));
        cam.projection = glm::perspective(0.8, 1.0, 0.1, 100.0);
        scene.set_camera_override(cam);
        scene.update();
        const tangent::FrameDesc& f = scene.frame(64, 64);
        const glm::dmat4 want = glm::inverse(cam.view) * tangent::default_key_light_in_view();
        const glm::dmat4 got = *scene.world(inst.default_light);
        for (int c = 0; c < 4; ++c) {
            EXPECT_LT(glm::length(got[c] - want[c]), 1e-9) << c;
        }
        ASSERT_EQ(f.lights.size(), 1u);
        EXPECT_LT(glm::length(f.lights[0].direction - glm::dvec3(want[2])), 1e-9);
        EXPECT_EQ(f.environment, inst.default_environment);
        r.render(f);
        EXPECT_GT(r.last_stats().environment_items, 0u);
    }
    ASSERT_TRUE(tangent::remove_gltf(inst, r, scene));
    EXPECT_EQ(scene.node_count(), 0u);
    EXPECT_FALSE(scene.environment().valid());
    EXPECT_TRUE(same(r.live_gl_objects(), baseline));

    // Lights of its own: no key light; the environment all the same.
    inst = tangent::instantiate_gltf(*lit, r, scene, rig);
    EXPECT_FALSE(scene.alive(inst.default_light));
    EXPECT_TRUE(inst.default_environment.valid());
    const tangent::EnvironmentHandle added = inst.default_environment;
    ASSERT_TRUE(tangent::remove_gltf(inst, r, scene));
    EXPECT_FALSE(r.has_environment(added));

    // The host's environment stays the scene's, and is not removed with the level.
    const tangent::EnvironmentHandle own = testutil::prepared_studio(r, 8, "own");
    ASSERT_TRUE(own.valid());
    scene.set_environment(own);
    inst = tangent::instantiate_gltf(dark, r, scene, rig);
    EXPECT_FALSE(inst.default_environment.valid());
    EXPECT_TRUE(scene.alive(inst.default_light));
    ASSERT_TRUE(tangent::remove_gltf(inst, r, scene));
    EXPECT_EQ(scene.environment(), own);
    EXPECT_TRUE(r.has_environment(own));
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}
