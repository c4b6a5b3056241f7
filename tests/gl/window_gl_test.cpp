// Runs under xvfb-run (see tests/CMakeLists.txt): a real GLFW window on an X server.
#include "subprocess.hpp"

#include <tangent/platform.hpp>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

TEST(WindowGLTest, OpensAWindowWithAFullCompatibilityContext) {
    ASSERT_TRUE(tangent::display_available()) << "no DISPLAY: run under xvfb-run";
    auto w = tangent::Window::create({200, 100, "tangent window test", true, false});
    ASSERT_TRUE(w) << w.error();
    const tangent::Capabilities caps = tangent::probe_capabilities();
    EXPECT_TRUE(caps.has(tangent::Feature::TextureEnvDot3));
    EXPECT_TRUE(caps.has(tangent::Feature::Glsl));
    EXPECT_EQ((*w)->framebuffer_width(), 200);
    glClearColor(1.0f, 0.5f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    const tangent::Image8 img = (*w)->read_pixels();
    ASSERT_EQ(img.width, 200);
    EXPECT_EQ(img.at(100, 50)[0], 255);
    EXPECT_NEAR(img.at(100, 50)[1], 128, 1);
    EXPECT_EQ(img.at(100, 50)[2], 0);
    (*w)->swap_buffers();
    (*w)->poll_events();
    EXPECT_FALSE((*w)->should_close());
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

TEST(WindowGLTest, DemoRunsWindowedForAFixedFrameCount) {
    const auto r = testutil::run(
        "-u TANGENT_TECHNIQUE", testutil::bin("tangent-demo") + " --frames 3 --size 320x180", true);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    // Windowed runs print no per-material summary: that is the headless mode's output.
    EXPECT_EQ(r.output.find("material 'plain'"), std::string::npos) << r.output;
}
