#pragma once
// A headless GL context for a test: created (a failure is a test failure, never a skip), its
// capabilities probed and KHR_debug errors routed to drain_gl_errors().
#include <tangent/environment.hpp>
#include <tangent/frame_reference.hpp>
#include <tangent/image.hpp>
#include <tangent/platform.hpp>
#include <tangent/renderer.hpp>
#include <tangent/three_spheres_draw.hpp>

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>

namespace testutil {

struct HeadlessGl {
    std::unique_ptr<tangent::HeadlessContext> ctx;
    tangent::Capabilities caps;

    explicit HeadlessGl(const tangent::HeadlessDesc& desc) {
        auto c = tangent::HeadlessContext::create(desc);
        EXPECT_TRUE(c) << c.error();
        if (c) {
            ctx = std::move(c).value();
            caps = tangent::probe_capabilities();
            tangent::enable_gl_debug_output(caps);
        }
    }
    std::unique_ptr<tangent::Renderer> renderer(const tangent::RendererDesc& desc) const {
        auto r = tangent::Renderer::create(caps, desc);
        EXPECT_TRUE(r) << r.error();
        return r ? std::move(r).value() : nullptr;
    }
    std::unique_ptr<tangent::Renderer> renderer(tangent::CapabilityMask mask = {}) const {
        tangent::RendererDesc d;
        d.mask = std::move(mask);
        return renderer(d);
    }
    // A renderer whose every material is drawn by `tier`.
    std::unique_ptr<tangent::Renderer> renderer_for(tangent::Tier tier) const {
        tangent::CapabilityMask mask;
        mask.technique = tier;
        return renderer(std::move(mask));
    }
};

// The CPU reference of frame `f` as renderer `r` holds its meshes and materials; a failure is a
// test failure (and an empty image).
inline tangent::Image8 reference_of(const tangent::FrameDesc& f, const tangent::Renderer& r) {
    const auto environment = r.environment(f.environment);  // the frame's, as prepared
    tangent::FrameReferenceDesc rd;
    rd.environment = environment.get();
    auto ref = tangent::render_frame_reference(
        f, [&](tangent::MeshHandle h) { return r.mesh(h); },
        [&](tangent::MaterialHandle h) { return r.material(h); }, rd);
    EXPECT_TRUE(ref) << (ref ? "" : ref.error());
    return ref ? std::move(ref).value() : tangent::Image8{};
}

// The studio at `size`^2 faces added to `r` under `name` and prepared (a failed add fails the test
// and gives an invalid handle).
inline tangent::EnvironmentHandle prepared_studio(tangent::Renderer& r, int size,
                                                  const std::string& name = "studio") {
    auto env = r.add_environment(
        std::make_shared<const tangent::EnvironmentCube>(tangent::studio_environment(size)), name);
    EXPECT_TRUE(env) << env.error();
    if (!env) {
        return {};
    }
    r.wait_for_environment(*env);
    return *env;
}

// Writes `img` as DIR/`name`.png when the environment variable `env` names a folder DIR: a test's
// pictures, to look at.
inline void save_if_asked(const char* env, const std::string& name, const tangent::Image8& img) {
    if (const char* dir = std::getenv(env)) {
        EXPECT_TRUE(tangent::save_image(img, std::string(dir) + "/" + name + ".png"));
    }
}

// RMSE of sphere `i`'s screen rectangle against the reference.
inline double sphere_error(const tangent::ThreeSphereScene& scene, const tangent::Image8& img,
                           const tangent::Image8& ref, int i) {
    const auto r = tangent::sphere_screen_rect(scene, i, img.width, img.height);
    return tangent::compare_images(img, ref, 0.1, r.x0, r.y0, r.x1, r.y1).rmse;
}

}  // namespace testutil
