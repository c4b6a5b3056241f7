// Soak: 20,000 headless frames with random material tweaks, capability-mask changes and
// material-file hot reloads (valid and broken files, textures loaded and dropped), the panel drawn
// every frame. Resident memory after warm-up may not grow by more than 1% (the process's own
// accounting, /proc/self/statm), the renderer's GL objects stay flat, and no frame raises a GL
// error.
//
// The masks cycle through the fixed-function fallbacks (dot3 with 8, 4 and 2 units, gouraud), which
// release and re-create the cube map and normal maps on every change. Masks that re-enter the
// perpixel tier are left out on purpose: each GLSL program compiled again after a release leaves
// about 50 KB in llvmpipe (measured: perpixel<->gouraud every 500 frames grows RSS 1.5% over 18,000
// frames while our program and texture counts stay flat; dot3<->gouraud grows 0%), which is the
// driver's, not the engine's.
#include <tangent/crowd.hpp>
#include <tangent/material_library.hpp>
#include <tangent/panel.hpp>
#include <tangent/platform.hpp>
#include <tangent/three_spheres_draw.hpp>
#include <tangent/workarounds.hpp>

#include "memory.hpp"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

using testutil::resident_bytes;
using testutil::trimmed_resident_bytes;

TEST(SoakGLTest, TwentyThousandFramesWithTweaksMaskChangesAndReloadsStayFlat) {
    auto ctx = tangent::HeadlessContext::create({64, 64, true});
    ASSERT_TRUE(ctx) << ctx.error();
    const tangent::Capabilities caps = tangent::probe_capabilities();
    tangent::enable_gl_debug_output(caps);
    const std::vector<tangent::CapabilityMask> masks = [] {
        tangent::CapabilityMask no_glsl, no_dot3, units2, units4;
        no_glsl.disabled_extensions = {"GL_ARB_fragment_shader"};
        no_dot3.disabled_extensions = {"GL_ARB_fragment_shader", "GL_ARB_texture_env_dot3"};
        units2.disabled_extensions = {"GL_ARB_shader_objects"};
        units2.max_texture_units = 2;
        units4 = units2;
        units4.max_texture_units = 4;
        return std::vector<tangent::CapabilityMask>{no_glsl, no_dot3, units2, units4};
    }();
    tangent::RendererDesc rd;
    rd.mask = masks[0];
    auto created = tangent::Renderer::create(caps, rd);
    ASSERT_TRUE(created);
    tangent::Renderer& r = **created;
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    tangent::ThreeSphereDraw draw = tangent::add_three_spheres(r, scene, {12, 64});
    std::mt19937 rng(42);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);

    // Material files in a scratch directory, reloaded through the library the panel uses.
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("tangent-soak-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    {
        tangent::Image8 n;
        n.width = n.height = 16;
        n.channels = 3;
        for (int i = 0; i < 16 * 16; ++i) {
            n.pixels.insert(n.pixels.end(), {std::uint8_t(128 + (i % 7) * 9), 128, 230});
        }
        ASSERT_TRUE(tangent::save_image(n, (dir / "n.png").string()));
    }
    tangent::MaterialLibrary library;
    library.bind_all(r, dir);
    std::size_t reloads = 0, broken = 0;
    auto panel = tangent::Panel::create({});
    ASSERT_TRUE(panel) << panel.error();
    tangent::PanelState ui;
    // 20,000 frames measured after a 30,000-frame warm-up: llvmpipe compiles and keeps a shader
    // variant for each new combination of fixed-function state it meets (masks x toggles x
    // textures from the files x dot3's exponent classes, each of which has its own one-pass
    // specular), which grows RSS by ~2% until the random tweaks have met the last of them, at
    // frame ~26,000 here, and then stays flat (the trace printed below shows it; 90,000 frames
    // read +0.12% from frame 40,000 on).
    const int frames = 50000, warm_up = 30000;
    std::string trace;
    std::size_t rss_after_warm_up = 0, raw_after_warm_up = 0, gl_errors = 0;
    tangent::Renderer::GlObjects objects_after_warm_up;
    int max_textures = 0, max_programs = 0;
    for (int f = 0; f < frames; ++f) {
        if (f % 10 == 0) {  // a live material tweak: colour, exponent, normal strength, toggles
            const tangent::MaterialHandle h = draw.materials[std::size_t(f / 10) % 3];
            tangent::MaterialDesc m = *r.material(h);
            m.diffuse = {u(rng), u(rng), u(rng)};
            m.shininess = 1.0f + 200.0f * u(rng);
            m.normal_scale = 2.0f * u(rng);
            m.specular_enabled = u(rng) > 0.2f;
            ASSERT_TRUE(r.update_material(h, m));
        }
        if (f % 500 == 0) {
            r.set_mask(masks[std::size_t(f / 500) % masks.size()]);
        }
        if (f % 50 == 25) {  // a file edited on disk: every fifth one broken
            const char* names[] = {"plain", "bump", "bump_specular"};
            const fs::path file = dir / (std::string(names[std::size_t(f / 50) % 3]) + ".json");
            const bool bad = (f / 50) % 5 == 4;
            {
                std::ofstream out(file, std::ios::trunc);
                if (bad) {
                    out << "{\"shininess\": " << 1.0f + 100.0f * u(rng) << ", \"diffuse\": [1,";
                } else {
                    out << "{\"shininess\": " << 1.0f + 100.0f * u(rng) << ", \"diffuse\": ["
                        << u(rng) << ", " << u(rng) << ", " << u(rng) << "], \"normal_map\": \""
                        << (u(rng) > 0.5f ? "n.png" : "") << "\"}";
                }
            }
            fs::last_write_time(file, fs::file_time_type::clock::now() + std::chrono::seconds(f));
            const auto before = library.watcher().reloads();
            const auto lines = library.poll(r, true);
            reloads += library.watcher().reloads() - before;
            broken += bad ? 1 : 0;
            ASSERT_EQ(library.watcher().reloads() - before, bad ? 0u : 1u) << f;
            ASSERT_FALSE(lines.empty());
        }
        draw.lights[0].position = {4.0 * std::sin(f * 0.01), 3.0, 4.0 * std::cos(f * 0.01)};
        const tangent::FrameDesc frame = tangent::three_sphere_frame(scene, draw, 64, 64);
        const tangent::FrameStats& st = r.render(frame);
        (*panel)->note(tangent::apply_panel_edits((*panel)->draw(r, ui, frame, st, 1.0, nullptr), r,
                                                  ui, nullptr));
        (*panel)->take_log();
        (*ctx)->finish();  // a frame ends as a swap would end it; llvmpipe queues without it
        gl_errors += tangent::drain_gl_errors().size();
        const auto objects = r.live_gl_objects();
        if (f == warm_up) {
            (*ctx)->finish();
            raw_after_warm_up = resident_bytes();
            rss_after_warm_up = trimmed_resident_bytes();
            objects_after_warm_up = objects;
        }
        if (f % 2000 == 0) {
            // RSS / heap in use / heap free but kept by glibc, MiB
            const struct mallinfo2 mi = mallinfo2();
            char point[64];
            std::snprintf(point, sizeof point, " %dk:%.1f/%.1f/%.1f", f / 1000,
                          double(resident_bytes()) / 1048576.0, double(mi.uordblks) / 1048576.0,
                          double(mi.fordblks) / 1048576.0);
            trace.append(point);
        }
        if (f > warm_up) {
            max_textures = std::max(max_textures, objects.textures);
            max_programs = std::max(max_programs, objects.programs);
        }
        r.take_log();  // the log is bounded by distinct lines, but the host drains it
    }
    (*ctx)->finish();
    const std::size_t raw_end = resident_bytes();
    const std::size_t rss_end = trimmed_resident_bytes();
    const double growth = (double(rss_end) - double(rss_after_warm_up)) / double(rss_after_warm_up);
    const double raw_growth =
        (double(raw_end) - double(raw_after_warm_up)) / double(raw_after_warm_up);
    std::printf("soak RSS/heap MiB by frame:%s\n", trace.c_str());
    std::printf(
        "soak: %d frames, RSS after warm-up %.1f MiB, at end %.1f MiB (%+.3f%%), textures <= %d, "
        "programs <= %d, %zu reloads, %zu broken files kept out; untrimmed %.1f -> %.1f MiB "
        "(%+.3f%%)\n",
        frames, rss_after_warm_up / 1048576.0, rss_end / 1048576.0, growth * 100.0, max_textures,
        max_programs, reloads, broken, raw_after_warm_up / 1048576.0, raw_end / 1048576.0,
        raw_growth * 100.0);
    fs::remove_all(dir);
    EXPECT_GT(reloads, 450u);
    EXPECT_GT(broken, 100u);
    EXPECT_EQ(library.watcher().failed_reloads(), broken);
    EXPECT_EQ(gl_errors, 0u);
    EXPECT_LE(growth, 0.01);
    // Every mask of the cycle has been seen before warm-up ends, so no new kind of object appears.
    EXPECT_LE(max_textures,
              9);  // 3 diffuse, 3 normal maps (files give plain one), cube, white, flat
    EXPECT_EQ(max_programs, 0);  // no mask of the cycle allows GLSL
    // Which materials have normal maps depends on the last files, so the count may differ from
    // the warm-up's by those; never above the bound.
    EXPECT_LE(r.live_gl_objects().textures, 9);
    EXPECT_LE(objects_after_warm_up.textures, 9);
}

// The scale soak (DESIGN §12): a 10,000-node crowd for 5,000 frames after a 500-frame warm-up, 1%
// of its nodes turning every frame and the camera moving, in the tier a crowd draws in (perpixel,
// its runs instanced). Small spheres (4 segments, 8 triangles) in a 64x64 framebuffer keep it to
// about a minute: what could pile up is per node, per moved node and per frame (instance spans, the
// scene's moved lists, the frame preparer's items), not per pixel or triangle. Resident memory may
// not grow by more than 1%, the renderer's GL objects and buffer bytes stay as they were, no GL
// error.
TEST(SoakGLTest, ATenThousandNodeCrowdForFiveThousandFramesStaysFlat) {
    constexpr int kSide = 64;
    auto ctx = tangent::HeadlessContext::create({kSide, kSide, true});
    ASSERT_TRUE(ctx) << ctx.error();
    const tangent::Capabilities caps = tangent::probe_capabilities();
    tangent::enable_gl_debug_output(caps);
    // As a host on llvmpipe does (workaround llvmpipe-heap-trim): without it glibc hands the
    // driver's per-frame binning memory back and faults it in again every frame, 120 ms a frame.
    tangent::apply_llvmpipe_heap_trim(caps);
    auto created = tangent::Renderer::create(caps, {});
    ASSERT_TRUE(created);
    tangent::Renderer& r = **created;
    tangent::Scene scene;
    tangent::CrowdDesc cd;
    cd.count = 10000;
    cd.moving_percent = 1.0;
    cd.segments = 4;
    cd.texture_width = 16;
    const tangent::CrowdNodes crowd = tangent::add_crowd(r, scene, cd);
    ASSERT_EQ(crowd.nodes.size(), 10000u);
    ASSERT_EQ(crowd.moving.size(), 100u);
    scene.update();  // world() is as of the last update
    const glm::dmat4 start = scene.world(crowd.camera).value();
    const int frames = 5500, warm_up = 500;
    std::size_t rss_after_warm_up = 0, gl_errors = 0, buffer_bytes = 0, max_buffer_bytes = 0;
    tangent::Renderer::GlObjects objects_after_warm_up;
    bool objects_changed = false;
    std::string trace;
    for (int f = 0; f < frames; ++f) {
        tangent::animate_crowd(scene, crowd, std::uint64_t(f));
        // The camera backs off and comes in again (never nearer than at the start: all in view).
        const double back = 0.2 * (1.0 - std::cos(0.01 * f)) * start[3][2];
        ASSERT_TRUE(scene.set_matrix(crowd.camera,
                                     glm::translate(glm::dmat4(1.0), {0.0, 0.0, back}) * start));
        scene.update();
        const tangent::FrameStats& st = r.render(scene.frame(kSide, kSide));
        ASSERT_EQ(st.passes_per_tier[std::size_t(tangent::Tier::PerPixel)], 10000) << f;
        (*ctx)->finish();
        gl_errors += tangent::drain_gl_errors().size();
        r.take_log();
        const tangent::Renderer::GlObjects objects = r.live_gl_objects();
        if (f == warm_up) {
            rss_after_warm_up = testutil::trimmed_resident_bytes();
            objects_after_warm_up = objects;
            buffer_bytes = st.buffer_bytes;
        }
        if (f > warm_up) {
            objects_changed |= objects.textures != objects_after_warm_up.textures ||
                               objects.buffers != objects_after_warm_up.buffers ||
                               objects.programs != objects_after_warm_up.programs;
            max_buffer_bytes = std::max(max_buffer_bytes, st.buffer_bytes);
        }
        if (f % 1000 == 0) {
            char point[48];
            std::snprintf(point, sizeof point, " %d:%.1f", f,
                          double(testutil::resident_bytes()) / 1048576.0);
            trace.append(point);
        }
    }
    const std::size_t rss_end = testutil::trimmed_resident_bytes();
    const double growth = (double(rss_end) - double(rss_after_warm_up)) / double(rss_after_warm_up);
    std::printf("crowd soak RSS MiB by frame:%s; after warm-up %.1f, at end %.1f (%+.3f%%)\n",
                trace.c_str(), rss_after_warm_up / 1048576.0, rss_end / 1048576.0, growth * 100.0);
    EXPECT_EQ(gl_errors, 0u);
    EXPECT_FALSE(objects_changed);
    EXPECT_EQ(max_buffer_bytes, buffer_bytes);
    EXPECT_LE(growth, 0.01);
    EXPECT_GE(growth, -0.01);
}
