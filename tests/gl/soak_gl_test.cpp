// Soak: 20,000 headless frames with random material tweaks and capability-mask changes. Resident
// memory after warm-up may not grow by more than 1% (the process's own accounting,
// /proc/self/statm), the renderer's GL objects stay flat, and no frame raises a GL error.
//
// The masks cycle through the fixed-function fallbacks (dot3 with 8, 4 and 2 units, gouraud), which
// release and re-create the cube map and normal maps on every change. Masks that re-enter the
// perpixel tier are left out on purpose: each GLSL program compiled again after a release leaves
// about 50 KB in llvmpipe (measured: perpixel<->gouraud every 500 frames grows RSS 1.5% over 18,000
// frames while our program and texture counts stay flat; dot3<->gouraud grows 0%), which is the
// driver's, not the engine's.
#include <tangent/platform.hpp>
#include <tangent/three_spheres_draw.hpp>

#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <random>

namespace {

std::size_t resident_bytes() {
    std::ifstream statm("/proc/self/statm");
    std::size_t pages = 0, resident = 0;
    statm >> pages >> resident;
    return resident * std::size_t(sysconf(_SC_PAGESIZE));
}

}  // namespace

TEST(SoakGLTest, TwentyThousandFramesWithTweaksAndMaskChangesStayFlat) {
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
    const int frames = 20000, warm_up = 2000;
    std::size_t rss_after_warm_up = 0, gl_errors = 0;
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
        draw.lights[0].position = {4.0 * std::sin(f * 0.01), 3.0, 4.0 * std::cos(f * 0.01)};
        r.render(tangent::three_sphere_frame(scene, draw, 64, 64));
        (*ctx)->finish();  // a frame ends as a swap would end it; llvmpipe queues without it
        gl_errors += tangent::drain_gl_errors().size();
        const auto objects = r.live_gl_objects();
        if (f == warm_up) {
            (*ctx)->finish();
            rss_after_warm_up = resident_bytes();
            objects_after_warm_up = objects;
        }
        if (f > warm_up) {
            max_textures = std::max(max_textures, objects.textures);
            max_programs = std::max(max_programs, objects.programs);
        }
        r.take_log();  // the log is bounded by distinct lines, but the host drains it
    }
    (*ctx)->finish();
    const std::size_t rss_end = resident_bytes();
    const double growth = (double(rss_end) - double(rss_after_warm_up)) / double(rss_after_warm_up);
    std::printf(
        "soak: %d frames, RSS after warm-up %.1f MiB, at end %.1f MiB (%+.3f%%), textures <= %d, "
        "programs <= %d\n",
        frames, rss_after_warm_up / 1048576.0, rss_end / 1048576.0, growth * 100.0, max_textures,
        max_programs);
    EXPECT_EQ(gl_errors, 0u);
    EXPECT_LE(growth, 0.01);
    // Every mask of the cycle has been seen before warm-up ends, so no new kind of object appears.
    EXPECT_LE(max_textures, 8);  // 3 diffuse, 2 normal maps, cube, white, flat
    EXPECT_EQ(max_programs, 0);  // no mask of the cycle allows GLSL
    EXPECT_EQ(objects_after_warm_up.textures, r.live_gl_objects().textures);
}
