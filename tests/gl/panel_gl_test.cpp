// The panel driven headlessly through ImGui's input (synthetic mouse and keyboard on an offscreen
// context), checked by what the renderer then does: the frame plan, tiers, feature calls, files.
#include "headless_gl.hpp"

#include <tangent/environment.hpp>
#include <tangent/material_library.hpp>
#include <tangent/panel.hpp>
#include <tangent/platform.hpp>
#include <tangent/three_spheres_draw.hpp>

#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

namespace fs = std::filesystem;
using namespace tangent;

namespace {

constexpr int kW = 1024, kH = 640;

struct Harness {
    std::unique_ptr<HeadlessContext> ctx;
    std::unique_ptr<Renderer> renderer;
    std::unique_ptr<Panel> panel;
    ThreeSphereScene scene = make_three_sphere_scene();
    ThreeSphereDraw draw;
    PanelState state;
    FrameDesc frame;
    FrameStats stats;
    MaterialLibrary* files = nullptr;
    std::vector<std::string> errors;
    bool move_light = false;         // every frame, so light vectors are recomputed, never reused
    bool compare_requested = false;  // some frame's edits asked for compare_tiers()

    explicit Harness(CapabilityMask mask = {}) {
        auto c = HeadlessContext::create({kW, kH, true});
        EXPECT_TRUE(c) << c.error();
        if (!c) {
            return;
        }
        ctx = std::move(c).value();
        const Capabilities caps = probe_capabilities();
        enable_gl_debug_output(caps);
        RendererDesc d;
        d.mask = mask;
        auto r = Renderer::create(caps, d);
        EXPECT_TRUE(r) << r.error();
        renderer = std::move(r).value();
        ThreeSphereDrawDesc dd;
        dd.segments = 32;
        dd.texture_width = 128;
        draw = add_three_spheres(*renderer, scene, dd);
        auto p = Panel::create({});
        EXPECT_TRUE(p) << p.error();
        panel = std::move(p).value();
        // ImGui lays a new window out over its first frames (tab bars a frame later).
        step();
        step();
    }

    // One frame: render with the panel's toggles, then the panel with `input`.
    void step(const PanelInput& input = {}) {
        if (move_light) {
            draw.lights[0].position.x += 0.01;
        }
        frame = three_sphere_frame(scene, draw, kW, kH);
        frame.diffuse = state.diffuse;
        frame.specular = state.specular;
        // As a host without a Scene does: the panel's environment into the frame.
        if (state.environment.on) {
            frame.environment = state.environment.handle;
            frame.environment_intensity = state.environment.intensity;
            frame.environment_rotation = state.environment.rotation;
        }
        stats = renderer->render(frame);
        panel->feed(input);
        // As a host does: files polled in one place, the panel's edits applied before the next
        // frame.
        if (files) {
            panel->note(files->poll(*renderer));
        }
        const PanelEdits edits = panel->draw(*renderer, state, frame, stats, 16.0, files);
        compare_requested = compare_requested || edits.compare_tiers;
        panel->note(apply_panel_edits(edits, *renderer, state, files));
        ctx->finish();
        for (std::string& e : drain_gl_errors()) {
            errors.push_back(std::move(e));
        }
    }
    // Moves the pointer over a widget, presses and releases the left button: three frames.
    bool click(const std::string& id) {
        step();  // lays the panel out so the widget has a rect
        const auto rect = panel->widget(id);
        if (!rect) {
            ADD_FAILURE() << "no widget '" << id << "'";
            return false;
        }
        click_at(rect->centre());
        return true;
    }
    void click_at(glm::dvec2 at) {
        PanelInput in;
        in.mouse = at;
        step(in);
        in.buttons[0] = true;
        step(in);
        in.buttons[0] = false;
        step(in);
    }
    void type(const std::string& text) {
        PanelInput in;
        in.mouse = {-1, -1};
        in.text = text;
        step(in);
        in.text.clear();
        in.enter = true;
        step(in);
        in.enter = false;
        step(in);
    }
};

CapabilityMask dot3_mask() {
    CapabilityMask m;
    m.technique = Tier::Dot3;
    return m;
}

fs::path scratch(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("tangent-panel-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

}  // namespace

TEST(PanelGLTest, DrawsEverySectionWithoutGlErrors) {
    Harness h;
    ASSERT_TRUE(h.panel);
    for (const char* tab : {"tab.capabilities", "tab.lights", "tab.stats", "tab.materials"}) {
        ASSERT_TRUE(h.click(tab));
    }
    h.step();
    for (const char* id : {"pass.diffuse", "pass.specular", "material.pick", "material.force",
                           "material.exponent", "material.diffuse", "material.normal_scale"}) {
        EXPECT_TRUE(h.panel->widget(id)) << id;
    }
    EXPECT_TRUE(h.errors.empty()) << h.errors.front();
    // The panel draws over the frame: its pixels are not the clear colour.
    const Image8 img = h.ctx->read_pixels();
    const auto r = *h.panel->widget("pass.specular");
    const std::uint8_t* p = img.at(int(r.min.x) + 3, int(r.centre().y));
    const int clear = 3 * 20 + 26;  // FrameDesc's clear colour (0.08, 0.08, 0.1)
    EXPECT_GT(std::abs(int(p[0]) + p[1] + p[2] - clear), 60)
        << "no panel drawn at the specular checkbox";
}

TEST(PanelGLTest, SpecularToggleRemovesTheSpecularPassesFromTheNextFrame) {
    Harness h(dot3_mask());
    ASSERT_TRUE(h.panel);
    h.move_light = true;
    h.step();
    const int with_specular = h.stats.item_passes[2];
    EXPECT_GT(h.stats.half_vectors_updated, 0u);
    ASSERT_TRUE(h.click("pass.specular"));
    EXPECT_FALSE(h.state.specular);
    h.step();
    EXPECT_FALSE(h.frame.specular);
    EXPECT_LT(h.stats.item_passes[2], with_specular);
    EXPECT_EQ(h.stats.item_passes[1], h.stats.item_passes[2])
        << "bump_specular now draws like bump";
    EXPECT_GT(h.stats.vertices_updated, 0u);
    EXPECT_EQ(h.stats.half_vectors_updated, 0u) << "H computed for a pass that is not drawn";
    ASSERT_TRUE(h.click("pass.specular"));
    h.step();
    EXPECT_EQ(h.stats.item_passes[2], with_specular);
}

// The Stats tab's levels-of-detail slider sets Renderer::set_lod_pixels: a click in the middle of
// the widget (its bar is the left two thirds, the label the rest) turns levels on and the meshes'
// levels are built then; one at its left end turns them off.
TEST(PanelGLTest, TheLevelsOfDetailSliderSetsTheRenderersBound) {
    Harness h;
    ASSERT_TRUE(h.panel);
    ASSERT_TRUE(h.click("tab.stats"));
    h.step();
    const auto slider = h.panel->widget("stats.lod_pixels");
    ASSERT_TRUE(slider);
    EXPECT_EQ(h.renderer->desc().lod_pixels, 0.0);
    EXPECT_TRUE(h.renderer->mesh_lods(h.draw.mesh).empty());
    h.click_at({slider->min.x + 0.5 * (slider->max.x - slider->min.x), slider->centre().y});
    const double on = h.renderer->desc().lod_pixels;
    EXPECT_GT(on, 1.0);
    EXPECT_LT(on, 4.0);
    EXPECT_FALSE(h.renderer->mesh_lods(h.draw.mesh).empty());
    bool said = false;
    for (const std::string& l : h.panel->take_log()) {
        said |= l.find("levels of detail: at most") != std::string::npos;
    }
    EXPECT_TRUE(said);
    h.click_at({slider->min.x + 1.0, slider->centre().y});
    EXPECT_EQ(h.renderer->desc().lod_pixels, 0.0);
    EXPECT_TRUE(h.errors.empty()) << h.errors.front();
}

TEST(PanelGLTest, TheCompressTexturesBoxSwitchesTheRenderersCompression) {
    Harness h;
    ASSERT_TRUE(h.panel);
    ASSERT_TRUE(h.click("tab.stats"));
    h.step();
    ASSERT_TRUE(h.panel->widget("stats.compress_textures"));
    EXPECT_FALSE(h.renderer->desc().compress_textures);
    const std::size_t plain = h.renderer->last_stats().texture_bytes;
    ASSERT_TRUE(h.click("stats.compress_textures"));
    h.step();
    EXPECT_TRUE(h.renderer->desc().compress_textures);
    EXPECT_LT(h.renderer->last_stats().texture_bytes, plain);
    bool said = false;
    for (const std::string& l : h.panel->take_log()) {
        said |= l == "texture compression: colour maps as S3TC";
    }
    EXPECT_TRUE(said);
    ASSERT_TRUE(h.click("stats.compress_textures"));
    h.step();
    EXPECT_FALSE(h.renderer->desc().compress_textures);
    EXPECT_EQ(h.renderer->last_stats().texture_bytes, plain);
    EXPECT_TRUE(h.errors.empty()) << h.errors.front();
}

TEST(PanelGLTest, RemovingDot3MovesDot3MaterialsToTheirFallback) {
    Harness h(dot3_mask());
    ASSERT_TRUE(h.panel);
    for (auto m : h.draw.materials) {
        ASSERT_EQ(h.renderer->material_tier(m)->tier, Tier::Dot3);
    }
    ASSERT_TRUE(h.click("tab.capabilities"));
    ASSERT_TRUE(h.click("cap.texture_env_dot3"));
    const auto& d = h.renderer->mask().disabled_extensions;
    EXPECT_NE(std::find(d.begin(), d.end(), "GL_ARB_texture_env_dot3"), d.end());
    for (auto m : h.draw.materials) {
        EXPECT_EQ(h.renderer->material_tier(m)->tier, Tier::Gouraud);
        EXPECT_NE(h.renderer->material_tier(m)->reason.find("GL_ARB_texture_env_dot3"),
                  std::string::npos)
            << h.renderer->material_tier(m)->reason;
    }
    const auto before = h.renderer->last_stats().feature_calls.of(Feature::TextureEnvDot3);
    for (int i = 0; i < 3; ++i) {
        h.step();
    }
    EXPECT_EQ(h.renderer->last_stats().feature_calls.of(Feature::TextureEnvDot3), before)
        << "dot3 called after the panel removed it";
    EXPECT_EQ(h.stats.passes_per_tier[1], 0);
    // Unticking brings dot3 back.
    ASSERT_TRUE(h.click("cap.texture_env_dot3"));
    EXPECT_EQ(h.renderer->material_tier(h.draw.materials[2])->tier, Tier::Dot3);
    EXPECT_TRUE(h.errors.empty()) << h.errors.front();
}

TEST(PanelGLTest, PresetsEmulateOldDriversInOneClick) {
    Harness h;
    ASSERT_TRUE(h.panel);
    ASSERT_TRUE(h.click("tab.capabilities"));
    ASSERT_TRUE(h.click("cap.preset.gl11"));
    EXPECT_EQ(h.renderer->active().gl_version, (GlVersion{1, 1}));
    for (std::size_t i = 0; i < kFeatureCount; ++i) {
        EXPECT_FALSE(h.renderer->active().has(Feature(i))) << feature_name(Feature(i));
    }
    for (auto m : h.draw.materials) {
        EXPECT_EQ(h.renderer->material_tier(m)->tier, Tier::Gouraud);
    }
    ASSERT_TRUE(h.click("cap.preset.gl13"));
    EXPECT_EQ(h.renderer->material_tier(h.draw.materials[2])->tier, Tier::Dot3);
    ASSERT_TRUE(h.click("cap.preset.units2"));
    EXPECT_EQ(h.renderer->active().max_texture_units, 2);
    EXPECT_EQ(h.renderer->material_tier(h.draw.materials[2])->tier, Tier::Dot3);
    ASSERT_TRUE(h.click("cap.reset"));
    EXPECT_EQ(h.renderer->material_tier(h.draw.materials[2])->tier, Tier::PerPixel);
    h.step();
    EXPECT_TRUE(h.errors.empty()) << h.errors.front();
}

TEST(PanelGLTest, TextureUnitAndVersionCapsApplyLive) {
    Harness h;
    ASSERT_TRUE(h.panel);
    ASSERT_TRUE(h.click("tab.capabilities"));
    // The slider at its left edge is "no cap"; dragging to the right caps the units.
    h.step();
    const auto units = *h.panel->widget("cap.units");
    PanelInput in;
    in.mouse = {units.min.x + 2, units.centre().y};
    h.step(in);
    in.buttons[0] = true;
    h.step(in);
    in.mouse.x = units.min.x + (units.max.x - units.min.x) * 0.25;
    h.step(in);
    in.buttons[0] = false;
    h.step(in);
    ASSERT_TRUE(h.renderer->mask().max_texture_units.has_value());
    EXPECT_EQ(h.renderer->active().max_texture_units, *h.renderer->mask().max_texture_units);
}

TEST(PanelGLTest, ClickingASphereSelectsItsMaterial) {
    Harness h;
    ASSERT_TRUE(h.panel);
    h.step();
    // The right sphere's centre on screen.
    const glm::dvec4 c = h.frame.camera.projection * h.frame.camera.view *
                         glm::dvec4(h.scene.spheres[2].centre, 1.0);
    const glm::dvec2 at((c.x / c.w * 0.5 + 0.5) * kW, (0.5 - c.y / c.w * 0.5) * kH);
    h.click_at(at);
    EXPECT_EQ(h.state.selected, 2u);
    // A drag does not pick, and it reports the motion for the camera.
    PanelInput in;
    in.mouse = at;
    h.state.selected = 0;
    h.step(in);
    in.buttons[0] = true;
    h.step(in);
    in.mouse.x -= 40.0;
    h.step(in);
    EXPECT_DOUBLE_EQ(h.panel->view_input().drag.x, -40.0);
    in.buttons[0] = false;
    h.step(in);
    EXPECT_EQ(h.state.selected, 0u);
    EXPECT_FALSE(h.panel->view_input().clicked);
}

TEST(PanelGLTest, MaterialEditsReachTheRenderer) {
    Harness h(dot3_mask());
    ASSERT_TRUE(h.panel);
    h.state.selected = 2;
    ASSERT_TRUE(h.click("material.specular_pass"));
    const MaterialDesc* m = h.renderer->material(h.draw.materials[2]);
    EXPECT_FALSE(m->specular_enabled);
    h.step();
    EXPECT_EQ(h.stats.item_passes[2], h.stats.item_passes[1]);

    // Force the tier through the combo: open it, pick "gouraud".
    ASSERT_TRUE(h.click("material.force"));
    h.step();
    PanelInput in;
    const auto combo = *h.panel->widget("material.force");
    // The popup lists auto, gouraud, dot3, perpixel below the combo, one line each.
    const double line = combo.max.y - combo.min.y;
    in.mouse = {combo.min.x + 20, combo.max.y + line * 1.5 + 4};
    h.step(in);
    in.buttons[0] = true;
    h.step(in);
    in.buttons[0] = false;
    h.step(in);
    EXPECT_EQ(h.renderer->material_forced_tier(h.draw.materials[2]), Tier::Gouraud);
    EXPECT_EQ(h.renderer->material_tier(h.draw.materials[2])->tier, Tier::Gouraud);
}

TEST(PanelGLTest, ABadTexturePathIsReportedAndChangesNothing) {
    Harness h;
    ASSERT_TRUE(h.panel);
    h.state.selected = 1;
    const auto before = h.renderer->material(h.draw.materials[1])->normal_map;
    ASSERT_TRUE(h.click("material.normal_map.path"));
    h.type("/nonexistent/normal.png");
    const auto log = h.panel->take_log();
    bool said = false;
    for (const std::string& l : log) {
        said = said || (l.find("/nonexistent/normal.png") != std::string::npos &&
                        l.find("unchanged") != std::string::npos);
    }
    EXPECT_TRUE(said) << (log.empty() ? std::string("(no log)") : log.back());
    EXPECT_EQ(h.renderer->material(h.draw.materials[1])->normal_map, before);
}

// The Lights tab's environment: its box turns it on and off, a file that cannot be one is said
// (in the tab and the log) and changes nothing, a good one is added and drawn.
TEST(PanelGLTest, TheLightsTabTurnsTheEnvironmentAndLoadsAFile) {
    Harness h;
    ASSERT_TRUE(h.panel);
    const EnvironmentHandle studio = testutil::prepared_studio(*h.renderer, 16);
    ASSERT_TRUE(studio.valid());
    h.state.environment.handle = studio;
    h.state.environment.on = false;
    h.step();
    EXPECT_EQ(h.stats.environment_items, 0u);
    ASSERT_TRUE(h.click("tab.lights"));
    ASSERT_TRUE(h.click("env.on"));
    EXPECT_TRUE(h.state.environment.on);
    h.step();
    EXPECT_GT(h.stats.environment_items, 0u);
    ASSERT_TRUE(h.click("env.path"));
    h.type("/nonexistent/sky.hdr");
    EXPECT_NE(h.state.environment.error.find("/nonexistent/sky.hdr"), std::string::npos)
        << h.state.environment.error;
    EXPECT_EQ(h.state.environment.handle, studio);
    bool said = false;
    for (const std::string& l : h.panel->take_log()) {
        said |= l.find("/nonexistent/sky.hdr") != std::string::npos &&
                l.find("(environment unchanged)") != std::string::npos;
    }
    EXPECT_TRUE(said);
    ASSERT_TRUE(h.click("env.on"));  // off again: no term
    EXPECT_FALSE(h.state.environment.on);
    h.step();
    EXPECT_EQ(h.stats.environment_items, 0u);

    Harness g;
    ASSERT_TRUE(g.panel);
    const std::string sky =
        std::string(TANGENT_SOURCE_DIR) + "/tests/fuzz/corpus/environment/made-sky.hdr";
    ASSERT_TRUE(g.click("tab.lights"));
    ASSERT_TRUE(g.click("env.path"));
    g.type(sky);
    ASSERT_TRUE(g.state.environment.handle.valid()) << g.state.environment.error;
    EXPECT_TRUE(g.state.environment.on);
    EXPECT_TRUE(g.state.environment.error.empty());
    g.renderer->wait_for_environment(g.state.environment.handle);
    EXPECT_EQ(g.renderer->environment(g.state.environment.handle)->name, sky);
    g.step();
    EXPECT_GT(g.stats.environment_items, 0u);
    EXPECT_TRUE(h.errors.empty());
    EXPECT_TRUE(g.errors.empty());
}

TEST(PanelGLTest, SaveWritesTheFileAndEditsOnDiskReloadWithinASecond) {
    const fs::path dir = scratch("reload");
    Harness h(dot3_mask());
    ASSERT_TRUE(h.panel);
    MaterialLibrary lib;
    lib.bind_all(*h.renderer, dir);
    h.files = &lib;
    h.state.selected = 2;
    const fs::path file = dir / "bump_specular.json";
    EXPECT_FALSE(fs::exists(file));
    ASSERT_TRUE(h.click("material.save"));
    ASSERT_TRUE(fs::exists(file));
    auto saved = read_material_file(file.string());
    ASSERT_TRUE(saved) << saved.error();
    EXPECT_FLOAT_EQ(*saved->shininess, 32.0f);

    // A valid edit on disk is applied within a second.
    { std::ofstream(file, std::ios::trunc) << R"({"shininess": 8, "specular": [0, 0.5, 0]})"; }
    fs::last_write_time(file, fs::last_write_time(file) + std::chrono::seconds(1));
    const auto t0 = std::chrono::steady_clock::now();
    double waited = 0.0;
    while (h.renderer->material(h.draw.materials[2])->shininess != 8.0f && waited < 3.0) {
        h.step();
        waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    EXPECT_EQ(h.renderer->material(h.draw.materials[2])->shininess, 8.0f);
    EXPECT_EQ(h.renderer->material(h.draw.materials[2])->specular, glm::vec3(0, 0.5f, 0));
    EXPECT_LT(waited, 1.0) << "reload took " << waited << " s";

    // Garbage: the previous material stays and the panel shows file:line:column.
    { std::ofstream(file, std::ios::trunc) << "{\n  \"shininess\": 64,\n  \"specular\": [1, 1\n"; }
    fs::last_write_time(file, fs::last_write_time(file) + std::chrono::seconds(2));
    const auto t1 = std::chrono::steady_clock::now();
    while (h.panel->shown_error().empty() &&
           std::chrono::steady_clock::now() - t1 < std::chrono::seconds(3)) {
        h.step();
    }
    EXPECT_EQ(h.panel->shown_error().rfind(file.string() + ":4:1: ", 0), 0u)
        << h.panel->shown_error();
    EXPECT_EQ(h.renderer->material(h.draw.materials[2])->shininess, 8.0f);
    EXPECT_TRUE(h.panel->widget("material.error")) << "error not drawn";
    EXPECT_TRUE(h.errors.empty()) << h.errors.front();
    fs::remove_all(dir);
}

// --- The panel as a guest in a host's ImGui (DESIGN §13) -------------------------------------

namespace {

// The host's own ImGui: a context with its fonts built, frames begun and rendered by the host.
struct HostImGui {
    ImGuiContext* ctx = ImGui::CreateContext();
    HostImGui() {
        ImGui::SetCurrentContext(ctx);
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;
        io.DisplaySize = ImVec2(float(kW), float(kH));
        unsigned char* pixels = nullptr;
        int w = 0, h = 0;
        io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);  // a backend would upload these
    }
    ~HostImGui() { ImGui::DestroyContext(ctx); }
};

}  // namespace

TEST(PanelHostGLTest, EveryPanelCallLeavesTheHostsImGuiContextCurrent) {
    Harness h;  // a standalone headless panel, created with no context current
    ASSERT_TRUE(h.panel);
    EXPECT_EQ(ImGui::GetCurrentContext(), nullptr);
    HostImGui host;
    ASSERT_EQ(ImGui::GetCurrentContext(), host.ctx);
    h.step();
    EXPECT_EQ(ImGui::GetCurrentContext(), host.ctx) << "draw()";
    (void)h.panel->wants_mouse();
    (void)h.panel->wants_keyboard();
    EXPECT_EQ(ImGui::GetCurrentContext(), host.ctx) << "wants_*()";
    {
        auto p = Panel::create({});
        ASSERT_TRUE(p);
        EXPECT_EQ(ImGui::GetCurrentContext(), host.ctx) << "create()";
    }
    EXPECT_EQ(ImGui::GetCurrentContext(), host.ctx) << "~Panel()";
    h.panel.reset();
    EXPECT_EQ(ImGui::GetCurrentContext(), host.ctx) << "~Panel()";
}

TEST(PanelHostGLTest, AGuestPanelDrawsInTheHostsFrameAndItsClicksBecomeEdits) {
    Harness h;
    ASSERT_TRUE(h.panel);
    HostImGui host;
    PanelDesc guest_desc;
    guest_desc.host_imgui = true;
    auto g = Panel::create(guest_desc);
    ASSERT_TRUE(g) << g.error();
    Panel& guest = **g;
    guest_desc.glfw_window = reinterpret_cast<GLFWwindow*>(&host);  // any non-null window
    EXPECT_FALSE(Panel::create(guest_desc));
    ImGuiIO& io = ImGui::GetIO();
    int windows_before = 0;
    // The host's frames: its NewFrame, its own window, the panel's widgets, its Render.
    auto host_frame = [&](glm::dvec2 mouse, bool down) {
        io.DeltaTime = 1.0f / 60.0f;
        io.MousePos = ImVec2(float(mouse.x), float(mouse.y));
        io.MouseDown[0] = down;
        ImGui::NewFrame();
        ImGui::SetNextWindowPos(ImVec2(600.0f, 10.0f));
        ImGui::Begin("Host window");
        ImGui::TextUnformatted("the game's own UI");
        ImGui::End();
        const PanelEdits edits =
            guest.draw_widgets(*h.renderer, h.state, h.frame, h.stats, 16.0, nullptr);
        EXPECT_EQ(ImGui::GetCurrentContext(), host.ctx);
        ImGui::Render();
        windows_before = ImGui::GetDrawData()->CmdListsCount;
        apply_panel_edits(edits, *h.renderer, h.state, nullptr);
    };
    for (int i = 0; i < 3; ++i) {
        host_frame({-1, -1}, false);
    }
    EXPECT_EQ(windows_before, 2);  // the host's window and the panel's, in one draw data
    const auto rect = guest.widget("pass.specular");
    ASSERT_TRUE(rect);
    ASSERT_TRUE(h.state.specular);
    host_frame(rect->centre(), false);
    host_frame(rect->centre(), true);
    host_frame(rect->centre(), false);
    EXPECT_FALSE(h.state.specular);
    EXPECT_TRUE(guest.wants_mouse());  // the host's io says the pointer is over a window
    // draw_widgets() is for guests; a standalone panel says so and changes nothing.
    const PanelEdits none =
        h.panel->draw_widgets(*h.renderer, h.state, h.frame, h.stats, 16.0, nullptr);
    EXPECT_TRUE(none.empty());
    const auto log = h.panel->take_log();
    ASSERT_FALSE(log.empty());
    EXPECT_NE(log.back().find("draw_widgets() is for a guest panel"), std::string::npos);
}

TEST(PanelHostGLTest, AClickAndKeysPressedAndReleasedWithinOnePollAreNotLost) {
    Harness h;
    ASSERT_TRUE(h.panel);
    h.step();
    const auto rect = h.panel->widget("pass.specular");
    ASSERT_TRUE(rect);
    PanelInput in;
    in.mouse = rect->centre();
    h.step(in);
    // Down and up in the same poll, as a fast click between two frames arrives.
    in.button_events = {{0, true}, {0, false}};
    h.step(in);
    in.button_events.clear();
    h.step(in);
    h.step(in);
    EXPECT_FALSE(h.state.specular);
    // A text field: type, then Home, Delete (drops the stray 'X') and Enter, all as events.
    h.state.selected = 1;
    ASSERT_TRUE(h.click("material.normal_map.path"));
    PanelInput typed;
    typed.text = "X/nonexistent/normal.png";
    h.step(typed);
    PanelInput keys;
    keys.key_events = {{PanelKey::Home, true},   {PanelKey::Home, false},
                       {PanelKey::Delete, true}, {PanelKey::Delete, false},
                       {PanelKey::Enter, true},  {PanelKey::Enter, false}};
    h.step(keys);
    for (int i = 0; i < 6; ++i) {
        h.step();
    }
    bool said = false;
    std::string lines;
    for (const std::string& l : h.panel->take_log()) {
        said = said || l.rfind("/nonexistent/normal.png: cannot read image", 0) == 0;
        lines += l + "\n";
    }
    EXPECT_TRUE(said) << lines;
}

TEST(PanelHostGLTest, GivenTheSceneThePanelReadsAndEditsItsLightsItself) {
    Harness h;
    ASSERT_TRUE(h.panel);
    Scene scene;
    const NodeHandle parent = scene.create_node({}, "rig");
    Trs t;
    t.translation = {1.0, 0.0, 0.0};
    ASSERT_TRUE(scene.set_trs(parent, t));
    const NodeHandle lamp = scene.create_node(parent, "lamp");
    ASSERT_TRUE(scene.set_light(lamp, {}));
    scene.update();
    PanelState state;
    PanelEdits none;
    none.state = state;
    apply_panel_edits(none, *h.renderer, state, nullptr, &scene);
    ASSERT_EQ(state.lights.size(), 1u);
    EXPECT_EQ(state.lights[0].name, "lamp");
    EXPECT_EQ(state.lights[0].position, glm::dvec3(1.0, 0.0, 0.0));
    // An edit as the Lights tab makes it: the scene's node moves (in world space, under its
    // parent) and its light changes; the state shows what the scene now holds.
    PanelEdits e;
    e.state = state;
    e.state.lights[0].position = {2.0, 3.0, 4.0};
    e.state.lights[0].intensity = 2.5f;
    e.state.lights_edited = true;
    apply_panel_edits(e, *h.renderer, state, nullptr, &scene);
    EXPECT_FLOAT_EQ(scene.light(lamp)->intensity, 2.5f);
    EXPECT_LT(glm::length(glm::dvec3((*scene.world(lamp))[3]) - glm::dvec3(2.0, 3.0, 4.0)), 1e-9);
    EXPECT_LT(glm::length(state.lights[0].position - glm::dvec3(2.0, 3.0, 4.0)), 1e-9);
    // The scene changes on its own (the host animates it): the next apply shows it.
    t.translation = {5.0, 0.0, 0.0};
    ASSERT_TRUE(scene.set_trs(parent, t));
    scene.update();
    none.state = state;
    apply_panel_edits(none, *h.renderer, state, nullptr, &scene);
    EXPECT_NEAR(state.lights[0].position.x, 6.0, 1e-9);
    EXPECT_FALSE(state.lights_edited);  // consumed by the scene
}

// Given the scene, the environment as the Lights tab edits it lands in the scene, and the state
// shows what the scene holds.
TEST(PanelHostGLTest, GivenTheSceneThePanelReadsAndEditsItsEnvironment) {
    Harness h;
    ASSERT_TRUE(h.panel);
    const EnvironmentHandle studio = testutil::prepared_studio(*h.renderer, 8);
    ASSERT_TRUE(studio.valid());
    Scene scene;
    scene.set_environment(studio, 0.5f, 1.0f);
    PanelState state;
    PanelEdits none;
    none.state = state;
    apply_panel_edits(none, *h.renderer, state, nullptr, &scene);
    EXPECT_EQ(state.environment.handle, studio);
    EXPECT_TRUE(state.environment.on);
    EXPECT_EQ(state.environment.intensity, 0.5f);
    EXPECT_EQ(state.environment.rotation, 1.0f);
    PanelEdits e;
    e.state = state;
    e.state.environment.intensity = 2.0f;
    e.state.environment_edited = true;
    apply_panel_edits(e, *h.renderer, state, nullptr, &scene);
    EXPECT_EQ(scene.environment_intensity(), 2.0f);
    e.state = state;
    e.state.environment.on = false;
    e.state.environment_edited = true;
    apply_panel_edits(e, *h.renderer, state, nullptr, &scene);
    EXPECT_FALSE(scene.environment().valid());
    EXPECT_FALSE(state.environment.on);
    none.state = state;
    apply_panel_edits(none, *h.renderer, state, nullptr, &scene);  // stays off
    EXPECT_FALSE(state.environment.on);
    EXPECT_EQ(state.environment.handle, studio);
}

// --- The Accuracy tab ------------------------------------------------------------------------

namespace {

// Steps until the tab has finished `n` references (the worker runs beside the frames).
bool wait_for_references(Harness& h, std::size_t n) {
    for (int i = 0; i < 400 && h.panel->accuracy_stats().references_finished < n; ++i) {
        h.step();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return h.panel->accuracy_stats().references_finished >= n;
}

double material_rmse(const Panel& p, const std::string& name) {
    for (const MaterialAccuracy& m : p.accuracy()->per_material) {
        if (m.name == name) {
            return m.rmse;
        }
    }
    ADD_FAILURE() << "no " << name << " in the accuracy result";
    return -1.0;
}

}  // namespace

TEST(PanelAccuracyGLTest, TheTabMeasuresOnlyWhenTheFrameChanges) {
    Harness h;
    ASSERT_TRUE(h.panel);
    EXPECT_EQ(h.panel->accuracy_stats().references_started, 0u);  // closed tab: no work
    ASSERT_TRUE(h.click("tab.accuracy"));
    ASSERT_TRUE(wait_for_references(h, 1));
    ASSERT_TRUE(h.panel->accuracy());
    EXPECT_EQ(h.panel->accuracy()->per_material.size(), 3u);
    EXPECT_GT(h.panel->accuracy()->psnr_db, 30.0);
    const std::size_t started = h.panel->accuracy_stats().references_started;
    // Steady frames: no reference work at all.
    for (int i = 0; i < 20; ++i) {
        h.step();
    }
    EXPECT_EQ(h.panel->accuracy_stats().references_started, started);
    const double perpixel = material_rmse(*h.panel, "bump");
    // A material's tier changes: measured again, and a bumped material under gouraud is worse.
    ASSERT_TRUE(h.renderer->force_material_tier(h.draw.materials[1], Tier::Gouraud));
    ASSERT_TRUE(wait_for_references(h, started + 1));
    EXPECT_EQ(h.panel->accuracy_stats().references_started, started + 1);
    const double gouraud = material_rmse(*h.panel, "bump");
    EXPECT_GT(gouraud, 2.0 * perpixel) << perpixel << " vs " << gouraud;
    // A pass toggle changes the frame too.
    h.state.specular = false;
    ASSERT_TRUE(wait_for_references(h, started + 2));
    EXPECT_TRUE(h.errors.empty()) << h.errors.front();
}

TEST(PanelAccuracyGLTest, CompareTiersPlotsEveryTierAndItsParetoFront) {
    Harness h;
    ASSERT_TRUE(h.panel);
    ASSERT_TRUE(h.click("tab.accuracy"));
    ASSERT_TRUE(h.click("accuracy.compare"));
    ASSERT_TRUE(h.compare_requested);
    const std::vector<TierPoint> points = compare_tiers(*h.renderer, h.frame);
    h.panel->set_tier_comparison(points);
    EXPECT_FALSE(h.renderer->mask().technique.has_value());  // the mask is put back
    std::map<std::string, TierPoint> by;
    for (const TierPoint& p : points) {
        by[p.label] = p;
    }
    for (const char* label : {"perpixel", "dot3", "dot3 3 units", "dot3 2 units", "gouraud"}) {
        EXPECT_EQ(by.count(label), 1u) << label;
    }
    EXPECT_LT(by["perpixel"].rmse, by["gouraud"].rmse);
    EXPECT_LT(by["perpixel"].rmse, by["dot3 2 units"].rmse);
    EXPECT_TRUE(by["perpixel"].pareto);  // nothing is more accurate
    for (const TierPoint& p : points) {
        EXPECT_GT(p.frame_ms, 0.0) << p.label;
        for (const TierPoint& q : points) {  // no Pareto point is dominated
            if (p.pareto) {
                EXPECT_FALSE(q.rmse < p.rmse && q.frame_ms < p.frame_ms) << p.label << q.label;
            }
        }
    }
    for (int i = 0; i < 3; ++i) {
        h.step();  // the plot draws
    }
    EXPECT_EQ(h.panel->tier_comparison().size(), points.size());
    EXPECT_TRUE(h.errors.empty()) << h.errors.front();
}

// Given the scene, the Passes toggles and the ambient as the panel edits them land in the scene,
// whose frames carry them (issue 31, item 6: before, a host had to copy them into its FrameDesc);
// one the host sets on the scene shows in the panel's state.
TEST(PanelHostGLTest, GivenTheSceneThePassesAndAmbientDriveItsFrames) {
    Harness h;
    ASSERT_TRUE(h.panel);
    Scene scene;
    scene.set_ambient(glm::vec3(0.1f));
    PanelState state;
    PanelEdits none;
    none.state = state;
    apply_panel_edits(none, *h.renderer, state, nullptr, &scene);
    EXPECT_EQ(state.ambient, glm::vec3(0.1f));  // the scene's, shown
    PanelEdits e;
    e.state = state;
    e.state.specular = false;
    e.state.ambient = glm::vec3(0.3f);
    apply_panel_edits(e, *h.renderer, state, nullptr, &scene);
    scene.update();
    const tangent::FrameDesc& f = scene.frame(64, 64);
    EXPECT_TRUE(f.diffuse);
    EXPECT_FALSE(f.specular);
    EXPECT_EQ(f.ambient, glm::vec3(0.3f));
    EXPECT_FALSE(state.specular);
}
