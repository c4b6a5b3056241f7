#pragma once
// A headless GL context for a test: created (a failure is a test failure, never a skip), its
// capabilities probed and KHR_debug errors routed to drain_gl_errors().
#include <tangent/image.hpp>
#include <tangent/platform.hpp>
#include <tangent/renderer.hpp>
#include <tangent/three_spheres_draw.hpp>

#include <gtest/gtest.h>

#include <memory>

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
};

// RMSE of sphere `i`'s screen rectangle against the reference.
inline double sphere_error(const tangent::ThreeSphereScene& scene, const tangent::Image8& img,
                           const tangent::Image8& ref, int i) {
    const auto r = tangent::sphere_screen_rect(scene, i, img.width, img.height);
    return tangent::compare_images(img, ref, 0.1, r.x0, r.y0, r.x1, r.y1).rmse;
}

}  // namespace testutil
