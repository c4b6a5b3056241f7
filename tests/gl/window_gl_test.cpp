// Runs under xvfb-run (see tests/CMakeLists.txt): a real GLFW window on an X server.
#include "subprocess.hpp"

#include <tangent/panel.hpp>
#include <tangent/platform.hpp>
#include <tangent/renderer.hpp>

#include <epoxy/gl.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <fstream>

TEST(WindowGLTest, OpensAWindowWithAFullCompatibilityContext) {
    ASSERT_TRUE(tangent::display_available()) << "no DISPLAY: run under xvfb-run";
    auto w = tangent::Window::create({200, 100, "tangent window test", true, false});
    ASSERT_TRUE(w) << w.error();
    const tangent::Capabilities caps = tangent::probe_capabilities();
    EXPECT_TRUE(caps.has(tangent::Feature::TextureEnvDot3));
    EXPECT_TRUE(caps.has(tangent::Feature::Glsl));
    EXPECT_EQ((*w)->framebuffer_width(), 200);
    GLint stencil = -1;  // none unless asked (WindowDesc::stencil_bits)
    glGetIntegerv(GL_STENCIL_BITS, &stencil);
    EXPECT_EQ(stencil, 0);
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

TEST(WindowGLTest, AStencilBufferIsThereWhenAskedAndABadSizeIsRefused) {
    tangent::WindowDesc d{64, 64, "tangent stencil test", false, false};
    d.stencil_bits = 8;
    {
        auto w = tangent::Window::create(d);
        ASSERT_TRUE(w) << w.error();
        GLint stencil = 0;
        glGetIntegerv(GL_STENCIL_BITS, &stencil);
        EXPECT_EQ(stencil, 8);
    }
    d.stencil_bits = 16;
    auto refused = tangent::Window::create(d);
    ASSERT_FALSE(refused);
    EXPECT_NE(refused.error().find("stencil_bits 16"), std::string::npos) << refused.error();
}

TEST(WindowGLTest, DemoRunsWindowedForAFixedFrameCount) {
    const std::string report = "/tmp/tangent-window-demo-" + std::to_string(getpid()) + ".json";
    const std::string shot = "/tmp/tangent-window-demo-" + std::to_string(getpid()) + ".png";
    const auto r =
        testutil::run("-u TANGENT_TECHNIQUE",
                      testutil::bin("tangent-demo") + " --frames 3 --size 320x180 --report " +
                          report + " --screenshot " + shot,
                      true);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    // The frame-time summary line is the headless mode's output.
    EXPECT_EQ(r.output.find("frame_ms median"), std::string::npos) << r.output;
    std::ifstream in(report);
    const auto j = nlohmann::json::parse(in);
    EXPECT_FALSE(j["headless"].get<bool>());
    EXPECT_EQ(j["frames"], 3);
    EXPECT_GT(j["stats"]["passes"].get<int>(), 0);
    auto img = tangent::load_image8(shot);
    ASSERT_TRUE(img) << img.error();
    EXPECT_EQ(img->width, 320);
    std::remove(report.c_str());
    std::remove(shot.c_str());
}

TEST(WindowGLTest, TheWindowedDemoDrawsThePanelBesideTheScene) {
    const std::string base = "/tmp/tangent-window-panel-" + std::to_string(getpid());
    auto run = [&](const std::string& flag) {
        const auto r =
            testutil::run("-u TANGENT_TECHNIQUE",
                          testutil::bin("tangent-demo") + " --frames 4 --size 640x360 --report " +
                              base + flag + ".json --screenshot " + base + flag + ".png " + flag,
                          true);
        EXPECT_EQ(r.exit_code, 0) << r.output;
        std::ifstream in(base + flag + ".json");
        const auto j = nlohmann::json::parse(in);
        EXPECT_EQ(j["panel"].get<bool>(), flag == "--panel");
        EXPECT_TRUE(j.contains("gl_errors"));
        EXPECT_TRUE(j["gl_errors"].empty()) << j["gl_errors"].dump();
        auto img = tangent::load_image8(base + flag + ".png");
        EXPECT_TRUE(img) << img.error();
        return img ? img.value() : tangent::Image8{};
    };
    const tangent::Image8 with = run("--panel");
    const tangent::Image8 without = run("--no-panel");
    ASSERT_EQ(with.width, 640);
    ASSERT_EQ(without.width, 640);
    // The panel sits top left (10, 10): its title bar is there in one image and not the other.
    int differ = 0;
    for (int y = 12; y < 30; ++y) {
        for (int x = 12; x < 300; ++x) {
            const std::uint8_t *a = with.at(x, y), *b = without.at(x, y);
            differ += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 30;
        }
    }
    EXPECT_GT(differ, 18 * 288 / 2) << "no panel where the window should be";
    for (const char* flag : {"--panel", "--no-panel"}) {
        std::remove((base + flag + ".json").c_str());
        std::remove((base + flag + ".png").c_str());
    }
}

// Real X input (xdotool through Xvfb) into the windowed demo: GLFW's callbacks feed ImGui's GLFW
// backend, the panel hands view drags and the wheel to the orbit camera, Escape quits.
TEST(WindowGLTest, DragWheelAndEscapeReachTheOrbitCamera) {
    const std::string report = "/tmp/tangent-window-input-" + std::to_string(getpid()) + ".json";
    // The view beside the panel starts at x = 400 at this size; input goes well right of it.
    const std::string script =
        "sh -c '" + testutil::bin("tangent-demo") + " --size 800x450 --frames 20000 --report " +
        report +
        " & pid=$!; "
        "wid=$(timeout 20 xdotool search --sync --name \"Tangent\" | head -n 1); "
        "sleep 1; "
        "xdotool mousemove --window $wid 650 200; sleep 0.3; "
        "xdotool mousedown 1; sleep 0.3; "
        "xdotool mousemove_relative -- 60 0; sleep 0.3; "
        "xdotool mousemove_relative -- 60 20; sleep 0.3; "
        "xdotool mouseup 1; sleep 0.3; "
        "xdotool click 4; sleep 0.2; xdotool click 4; sleep 0.3; "
        "xdotool key --window $wid Escape; "
        "wait $pid'";
    const auto r = testutil::run("-u TANGENT_TECHNIQUE", script, true);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(report);
    ASSERT_TRUE(in) << "no report: the demo did not end through Escape\n" << r.output;
    const auto j = nlohmann::json::parse(in);
    EXPECT_TRUE(j["camera"]["orbited"].get<bool>()) << j["camera"].dump();
    // The built-in camera sits at (0, 0, 9) looking at the origin: a rightward drag turns the
    // eye off the +Z axis, two wheel steps bring it to 9 * 0.81.
    const auto eye = j["camera"]["eye"];
    EXPECT_GT(std::abs(eye[0].get<double>()), 0.5) << eye.dump();
    EXPECT_NEAR(j["camera"]["distance"].get<double>(), 9.0 * 0.9 * 0.9, 1e-6) << j["camera"].dump();
    EXPECT_LT(j["frames"].get<int>(), 20000) << "Escape did not end the run";
    EXPECT_TRUE(j["gl_errors"].empty());
    std::remove(report.c_str());
}

// Workaround "imgui-186-lost-key-press": a key pressed and released while the host is not polling
// arrives as two events in one glfwPollEvents, and ImGui 1.86's key state never sees it down. With
// the latch (the default) Escape still quits; with PanelDesc::latch_keys off the press is lost,
// which is what this workaround is for (if that half fails, ImGui no longer needs it).
TEST(WindowGLTest, AKeyPressedAndReleasedBetweenTwoPollsIsNotLost) {
    for (const bool latch : {true, false}) {
        auto w = tangent::Window::create({320, 200, "tangent latch test", true, false});
        ASSERT_TRUE(w) << w.error();
        auto r = tangent::Renderer::create(tangent::probe_capabilities());
        ASSERT_TRUE(r) << r.error();
        tangent::PanelDesc pd;
        pd.glfw_window = (*w)->native_handle();
        pd.latch_keys = latch;
        auto panel = tangent::Panel::create(pd);
        ASSERT_TRUE(panel) << panel.error();
        tangent::PanelState state;
        tangent::FrameDesc f;
        f.width = 320;
        f.height = 200;
        const tangent::FrameStats stats;
        auto frame = [&] {
            (*w)->poll_events();
            const tangent::PanelEdits e = (*panel)->draw(**r, state, f, stats, 16.0, nullptr);
            (*w)->swap_buffers();
            return e;
        };
        for (int i = 0; i < 3; ++i) {
            state = frame().state;  // mapped and laid out
        }
        // Sent while this process is not polling: the next poll gets the press and the release.
        ASSERT_EQ(std::system("xdotool search --sync --name 'tangent latch test' key --window %1 "
                              "Escape"),
                  0);
        usleep(300000);
        const tangent::PanelEdits e = frame();
        EXPECT_EQ(e.state.quit, latch) << (latch ? "the latch lost the Escape press"
                                                 : "ImGui saw the press without the latch");
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
    }
}

TEST(WindowGLTest, TheWindowedDemoRunsOnACoreProfileWithItsPanel) {
    const std::string report = "/tmp/tangent-window-core-" + std::to_string(getpid()) + ".json";
    const std::string shot = "/tmp/tangent-window-core-" + std::to_string(getpid()) + ".png";
    const auto r = testutil::run("-u TANGENT_TECHNIQUE",
                                 testutil::bin("tangent-demo") +
                                     " --profile core --frames 5 --size 640x360 --report " +
                                     report + " --screenshot " + shot,
                                 true);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(report);
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["capabilities"]["supported"]["profile"], "core");
    ASSERT_TRUE(j.contains("gl_errors"));
    EXPECT_TRUE(j["gl_errors"].empty()) << j["gl_errors"].dump();
    for (const auto& m : j["materials"]) {
        EXPECT_EQ(m["technique"], "perpixel");
    }
    auto img = tangent::load_image8(shot);
    ASSERT_TRUE(img) << img.error();
    // The panel (OpenGL3 backend) at the top left: its title bar is ImGui's blue, not the clear.
    const std::uint8_t* title = img->at(100, 10);
    EXPECT_GT(int(title[2]), int(title[0]) + 40);
    std::remove(report.c_str());
    std::remove(shot.c_str());
}
