// The live panel (tangent/panel.hpp): widgets only; drawing is in src/gl/imgui_gl.cpp.
#include <tangent/frame_reference.hpp>
#include <tangent/panel.hpp>
#include <tangent/texture_io.hpp>
#include <tangent/workarounds.hpp>

#include "gl/imgui_gl.hpp"
#include "ui/accuracy_tab.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <map>
#include <set>

namespace tangent {

namespace {

constexpr const char* kTechniques[] = {"auto", "gouraud", "dot3", "perpixel"};
constexpr const char* kVersions[] = {"no cap", "1.1", "1.2", "1.3", "1.4", "1.5",
                                     "2.0",    "2.1", "3.0", "3.3", "4.5"};
// Headless key slots in io.KeysDown: 1 + PanelKey (a GLFW host uses GLFW's key codes instead).
int key_slot(PanelKey k) {
    return 1 + int(k);
}

void map_headless_keys(ImGuiIO& io) {
    const std::pair<ImGuiKey_, PanelKey> keys[] = {{ImGuiKey_Enter, PanelKey::Enter},
                                                   {ImGuiKey_Backspace, PanelKey::Backspace},
                                                   {ImGuiKey_A, PanelKey::A},
                                                   {ImGuiKey_Delete, PanelKey::Delete},
                                                   {ImGuiKey_Tab, PanelKey::Tab},
                                                   {ImGuiKey_LeftArrow, PanelKey::Left},
                                                   {ImGuiKey_RightArrow, PanelKey::Right},
                                                   {ImGuiKey_UpArrow, PanelKey::Up},
                                                   {ImGuiKey_DownArrow, PanelKey::Down},
                                                   {ImGuiKey_Home, PanelKey::Home},
                                                   {ImGuiKey_End, PanelKey::End},
                                                   {ImGuiKey_Escape, PanelKey::Escape},
                                                   {ImGuiKey_C, PanelKey::C},
                                                   {ImGuiKey_V, PanelKey::V},
                                                   {ImGuiKey_X, PanelKey::X},
                                                   {ImGuiKey_Z, PanelKey::Z},
                                                   {ImGuiKey_Y, PanelKey::Y}};
    for (const auto& [imgui, key] : keys) {
        io.KeyMap[imgui] = key_slot(key);
    }
}

int technique_index(std::optional<Tier> t) {
    return t ? 1 + int(*t) : 0;
}
std::optional<Tier> technique_at(int i) {
    return i <= 0 ? std::nullopt : std::optional<Tier>(Tier(i - 1));
}

std::string mask_text(const CapabilityMask& m) {
    std::string s;
    for (const std::string& e : m.disabled_extensions) {
        s.append(s.empty() ? "" : ", ").append("-").append(e);
    }
    if (m.max_gl_version) {
        s.append(s.empty() ? "" : ", ").append("GL <= ").append(m.max_gl_version->str());
    }
    if (m.max_texture_units) {
        s.append(s.empty() ? "" : ", ")
            .append("units <= ")
            .append(std::to_string(*m.max_texture_units));
    }
    if (m.technique) {
        s.append(s.empty() ? "" : ", ").append("technique ").append(tier_name(*m.technique));
    }
    return s.empty() ? std::string("none") : s;
}

}  // namespace

struct Panel::Impl {
    ImGuiContext* ctx = nullptr;
    GLFWwindow* window = nullptr;  // the host's; null when headless
    bool gl_ready = false;
    bool glfw_ready = false;
    PanelDesc desc;
    PanelInput input;
    // Fed events not yet given to ImGui (ImGui 1.86 reads key and button *state*: one change per
    // key or button per frame, the rest wait), and the state they have set so far.
    struct Event {
        bool key = true;
        int index = 0;
        bool down = true;
    };
    std::deque<Event> pending;
    std::array<bool, kPanelKeyCount> keys_down{};
    std::array<bool, 3> buttons_down{};
    void apply_events();
    ViewInput view;
    bool press_in_view = false;
    bool moved = false;
    glm::dvec2 press{0.0}, last{0.0};
    std::map<std::string, WidgetRect, std::less<>> rects;
    std::vector<std::string> log;
    std::vector<float> history;
    std::size_t history_next = 0;
    std::chrono::steady_clock::time_point last_frame{};
    std::map<std::uint32_t, std::string> diffuse_path, normal_path;  // text fields by material
    std::string shown_error;
    std::string status;
    glm::dvec2 scale{1.0};  // framebuffer pixels per ImGui unit

    // Tab items sit outside the clip rect of the content they open, so they skip the check.
    void remember(const std::string& id, bool only_visible = true) {
        if (only_visible && !ImGui::IsItemVisible()) {
            return;
        }
        const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
        if (!(b.x > a.x && b.y > a.y)) {
            return;  // not laid out yet
        }
        rects[id] = {glm::dvec2(a.x, a.y) * scale, glm::dvec2(b.x, b.y) * scale};
    }
    void say(std::string line) {
        status = line;
        log.push_back(std::move(line));
    }

    void update_view_input(const ImGuiIO& io);
    void passes(PanelState& state);
    void materials(const Renderer& r, PanelEdits& edits, const MaterialLibrary* files);
    void textures(MaterialHandle h, MaterialDesc& m, const MaterialLibrary* files,
                  PanelEdits& edits, bool& changed);
    void capabilities(const Renderer& r, PanelEdits& edits);
    bool gltf_inputs(MaterialDesc& m);
    bool alpha_inputs(MaterialDesc& m);
    void lights(PanelState& state);
    void environment(const Renderer& r, PanelEdits& edits);
    std::string environment_path;  // the Lights tab's file field
    void stats(const Renderer& r, const FrameStats& s, double frame_ms, PanelEdits& edits);
    void levels_of_detail(const Renderer& r, const FrameStats& s, PanelEdits& edits);
    void texture_compression(const Renderer& r, const FrameStats& s, PanelEdits& edits);
    void pick(const Renderer& r, const FrameDesc& drawn, PanelState& state);
    void keys(const ImGuiIO& io, PanelState& state);
    void feed_io(ImGuiIO& io, const FrameDesc& drawn);
    void contents(const Renderer& r, const FrameDesc& drawn, const FrameStats& stats,
                  double frame_ms, const MaterialLibrary* files, PanelEdits& edits);
    detail::AccuracyTab accuracy;
    PanelEdits widgets(const Renderer& r, const PanelState& state, const FrameDesc& drawn,
                       const FrameStats& stats, double frame_ms, const MaterialLibrary* files);
};

namespace {

// Every entry point runs under the panel's context (standalone) or the host's current one (guest)
// and leaves the host's current context current on return, whatever it was.
class ContextGuard {
  public:
    explicit ContextGuard(ImGuiContext* use) : previous_(ImGui::GetCurrentContext()) {
        if (use) {
            ImGui::SetCurrentContext(use);
        }
    }
    ~ContextGuard() { ImGui::SetCurrentContext(previous_); }
    // The panel's own context is going away: never make it current again.
    void forget(ImGuiContext* dying) {
        if (previous_ == dying) {
            previous_ = nullptr;
        }
    }
    ContextGuard(const ContextGuard&) = delete;
    ContextGuard& operator=(const ContextGuard&) = delete;

  private:
    ImGuiContext* previous_;
};

}  // namespace

Result<std::unique_ptr<Panel>> Panel::create(const PanelDesc& desc) {
    auto impl = std::make_unique<Impl>();
    impl->desc = desc;
    impl->history.assign(std::size_t(std::max(desc.plot_frames, 2)), 0.0f);
    if (desc.host_imgui) {
        // A guest: the host's context, fonts, backends and GLFW callbacks; nothing of our own.
        if (desc.glfw_window) {
            return Error{
                "panel: host_imgui and glfw_window exclude each other (the host's ImGui "
                "backend reads its window)"};
        }
        return std::unique_ptr<Panel>(new Panel(std::move(impl)));
    }
    impl->window = desc.glfw_window;
    IMGUI_CHECKVERSION();
    ContextGuard guard(nullptr);
    impl->ctx = ImGui::CreateContext();
    ImGui::SetCurrentContext(impl->ctx);
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;  // no imgui.ini next to the user's files
    io.LogFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui::GetStyle().WindowRounding = 4.0f;
    if (impl->window) {
        impl->glfw_ready = detail::imgui_glfw_init(impl->window, desc.latch_keys);
        if (!impl->glfw_ready) {
            ImGui::DestroyContext(impl->ctx);
            return Error{"panel: the ImGui GLFW backend did not start"};
        }
    } else {
        map_headless_keys(io);
    }
    impl->gl_ready = detail::imgui_gl_init();
    if (!impl->gl_ready) {
        if (impl->glfw_ready) {
            detail::imgui_glfw_shutdown();
        }
        ImGui::DestroyContext(impl->ctx);
        return Error{"panel: the ImGui OpenGL backend did not start"};
    }
    return std::unique_ptr<Panel>(new Panel(std::move(impl)));
}

Panel::Panel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Panel::~Panel() {
    if (!impl_->ctx) {
        return;  // a guest: nothing of ImGui is ours
    }
    ContextGuard guard(impl_->ctx);
    guard.forget(impl_->ctx);
    detail::imgui_gl_shutdown();
    if (impl_->glfw_ready) {
        detail::imgui_glfw_shutdown();
    }
    ImGui::DestroyContext(impl_->ctx);
}

void Panel::feed(const PanelInput& input) {
    const double wheel = impl_->input.wheel + input.wheel;
    const std::string text = impl_->input.text + input.text;
    impl_->input = input;
    impl_->input.wheel = wheel;
    impl_->input.text = text;
    for (const PanelKeyEvent& e : input.key_events) {
        impl_->pending.push_back({true, int(e.key), e.down});
    }
    for (const PanelButtonEvent& e : input.button_events) {
        if (e.button >= 0 && e.button < 3) {
            impl_->pending.push_back({false, e.button, e.down});
        }
    }
    impl_->input.key_events.clear();
    impl_->input.button_events.clear();
}

void Panel::Impl::apply_events() {
    std::set<std::pair<bool, int>> changed;
    while (!pending.empty()) {
        const Event e = pending.front();
        if (!changed.insert({e.key, e.index}).second) {
            break;  // a second change of the same key this frame: next frame
        }
        (e.key ? keys_down[std::size_t(e.index)] : buttons_down[std::size_t(e.index)]) = e.down;
        pending.pop_front();
    }
}

void Panel::Impl::update_view_input(const ImGuiIO& io) {
    view = {};
    const glm::dvec2 pos = glm::dvec2(io.MousePos.x, io.MousePos.y) * scale;
    const bool over_ui = io.WantCaptureMouse;
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !over_ui) {
        press_in_view = true;
        moved = false;
        press = last = pos;
    }
    if (press_in_view && io.MouseDown[0]) {
        view.drag = pos - last;
        last = pos;
        moved = moved || glm::length(pos - press) > 3.0;
    }
    if (press_in_view && ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
        press_in_view = false;
        if (!moved) {
            view.clicked = true;
            view.click = pos;
        }
    }
    if (!over_ui) {
        view.wheel = io.MouseWheel;
    }
}

void Panel::Impl::feed_io(ImGuiIO& io, const FrameDesc& drawn) {
    const auto now = std::chrono::steady_clock::now();
    if (window) {
        detail::imgui_glfw_new_frame();
    } else {
        io.DisplaySize = ImVec2(float(std::max(drawn.width, 1)), float(std::max(drawn.height, 1)));
        io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
        const double dt = last_frame == std::chrono::steady_clock::time_point{}
                              ? 1.0 / 60.0
                              : std::chrono::duration<double>(now - last_frame).count();
        io.DeltaTime = float(std::clamp(dt, 1e-4, 0.5));
        io.MousePos = input.mouse.x < 0.0 ? ImVec2(-FLT_MAX, -FLT_MAX)
                                          : ImVec2(float(input.mouse.x), float(input.mouse.y));
        apply_events();
        for (int b = 0; b < 3; ++b) {
            io.MouseDown[b] = input.buttons[std::size_t(b)] || buttons_down[std::size_t(b)];
        }
        io.MouseWheel = float(input.wheel);
        io.KeyCtrl = input.ctrl;
        io.KeyShift = input.shift;
        for (std::size_t k = 0; k < kPanelKeyCount; ++k) {
            io.KeysDown[key_slot(PanelKey(k))] = keys_down[k];
        }
        io.KeysDown[key_slot(PanelKey::Enter)] |= input.enter;
        io.KeysDown[key_slot(PanelKey::Backspace)] |= input.backspace;
        io.KeysDown[key_slot(PanelKey::A)] |= input.key_a;
        for (char c : input.text) {
            io.AddInputCharacter(static_cast<unsigned char>(c));
        }
        // Wheel and typed text are events; keys are held until fed again.
        input.wheel = 0.0;
        input.text.clear();
    }
    last_frame = now;
    scale = glm::dvec2(io.DisplayFramebufferScale.x, io.DisplayFramebufferScale.y);
}

// F1 shows or hides the panel; Escape outside a text field quits.
void Panel::Impl::keys(const ImGuiIO& io, PanelState& state) {
    int f1 = 0, escape = 0;
    if (desc.latch_keys) {
        const detail::KeyPresses p = detail::imgui_glfw_take_key_presses();
        f1 = p.f1;
        escape = p.escape;
    } else {
        f1 = ImGui::IsKeyPressed(detail::kGlfwKeyF1, false) ? 1 : 0;
        escape = ImGui::IsKeyPressed(detail::kGlfwKeyEscape, false) ? 1 : 0;
    }
    if (f1 % 2 == 1) {
        state.visible = !state.visible;
    }
    if (escape > 0 && !io.WantCaptureKeyboard) {
        state.quit = true;
    }
}

void Panel::Impl::pick(const Renderer& r, const FrameDesc& drawn, PanelState& state) {
    const auto hit = pick_item(
        drawn, [&](MeshHandle h) { return r.mesh(h); },
        [&](MaterialHandle h) { return r.material(h); }, view.click.x, view.click.y);
    if (!hit) {
        return;
    }
    for (std::size_t i = 0; i < r.material_count(); ++i) {
        const MaterialHandle m = r.material_at(i);
        if (m.index == hit->material.index && m.generation == hit->material.generation) {
            state.selected = i;
            say("picked material '" + r.material(m)->name + "'");
        }
    }
}

void Panel::Impl::contents(const Renderer& r, const FrameDesc& drawn, const FrameStats& st,
                           double frame_ms, const MaterialLibrary* files, PanelEdits& edits) {
    const double fps = frame_ms > 0.0 ? 1000.0 / frame_ms : 0.0;
    char gpu[32] = "n/a";
    if (st.gpu_ms >= 0.0) {
        std::snprintf(gpu, sizeof gpu, "%.2f ms", st.gpu_ms);
    }
    ImGui::Text("%.0f fps  %.2f ms  cpu %.2f ms  gpu %s", fps, frame_ms, st.cpu_ms, gpu);
    passes(edits.state);
    if (ImGui::BeginTabBar("tabs")) {
        const bool mat = ImGui::BeginTabItem("Materials");
        remember("tab.materials", false);
        if (mat) {
            materials(r, edits, files);
            ImGui::EndTabItem();
        }
        const bool caps = ImGui::BeginTabItem("Capabilities");
        remember("tab.capabilities", false);
        if (caps) {
            capabilities(r, edits);
            ImGui::EndTabItem();
        }
        const bool li = ImGui::BeginTabItem("Lights");
        remember("tab.lights", false);
        if (li) {
            lights(edits.state);
            environment(r, edits);
            ImGui::EndTabItem();
        }
        const bool sta = ImGui::BeginTabItem("Stats");
        remember("tab.stats", false);
        if (sta) {
            stats(r, st, frame_ms, edits);
            ImGui::EndTabItem();
        }
        // Measured only while the tab is open, and then only when the frame changed.
        const bool acc = ImGui::BeginTabItem("Accuracy");
        remember("tab.accuracy", false);
        if (acc) {
            accuracy.draw(r, drawn, st, frame_ms, edits,
                          [this](const std::string& id) { remember(id); });
            ImGui::EndTabItem();
        }
        ImGui::EndTabBar();
    }
    if (!status.empty()) {
        ImGui::Separator();
        ImGui::TextWrapped("%s", status.c_str());
    }
}

PanelEdits Panel::draw(const Renderer& renderer, const PanelState& state, const FrameDesc& drawn,
                       const FrameStats& stats, double frame_ms, const MaterialLibrary* files) {
    Impl& s = *impl_;
    if (!s.ctx) {
        return draw_widgets(renderer, state, drawn, stats, frame_ms, files);
    }
    ContextGuard guard(s.ctx);
    ImGuiIO& io = ImGui::GetIO();
    detail::imgui_gl_new_frame();
    s.feed_io(io, drawn);
    ImGui::NewFrame();
    PanelEdits edits = s.widgets(renderer, state, drawn, stats, frame_ms, files);
    ImGui::Render();
    detail::imgui_gl_render(ImGui::GetDrawData(), drawn.width, drawn.height);
    return edits;
}

PanelEdits Panel::draw_widgets(const Renderer& renderer, const PanelState& state,
                               const FrameDesc& drawn, const FrameStats& stats, double frame_ms,
                               const MaterialLibrary* files) {
    Impl& s = *impl_;
    if (s.ctx || !ImGui::GetCurrentContext()) {
        PanelEdits edits;
        edits.state = state;
        s.say(s.ctx ? "panel: draw_widgets() is for a guest panel (PanelDesc::host_imgui); call "
                      "draw()"
                    : "panel: draw_widgets() needs the host's ImGui context current, inside its "
                      "frame");
        return edits;
    }
    const ImGuiIO& io = ImGui::GetIO();
    s.scale = glm::dvec2(io.DisplayFramebufferScale.x, io.DisplayFramebufferScale.y);
    return s.widgets(renderer, state, drawn, stats, frame_ms, files);
}

PanelEdits Panel::Impl::widgets(const Renderer& renderer, const PanelState& state,
                                const FrameDesc& drawn, const FrameStats& stats, double frame_ms,
                                const MaterialLibrary* files) {
    PanelEdits edits;
    edits.state = state;
    edits.state.lights_edited = false;
    edits.state.environment_edited = false;
    history[history_next] = float(frame_ms);
    history_next = (history_next + 1) % history.size();
    const ImGuiIO& io = ImGui::GetIO();
    rects.clear();
    update_view_input(io);
    if (window) {
        keys(io, edits.state);
    }
    if (view.clicked) {
        pick(renderer, drawn, edits.state);
    }
    if (edits.state.visible) {
        const float fb_h = float(std::max(drawn.height, 1)) / float(scale.y);
        ImGui::SetNextWindowPos(ImVec2(10.0f, 10.0f), ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowSize(ImVec2(380.0f, std::min(fb_h - 20.0f, 470.0f)),
                                 ImGuiCond_FirstUseEver);
        ImGui::SetNextWindowBgAlpha(0.82f);
        ImGui::Begin("Tangent");
        const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
        rects["window"] = {glm::dvec2(pos.x, pos.y) * scale,
                           glm::dvec2(pos.x + size.x, pos.y + size.y) * scale};
        contents(renderer, drawn, stats, frame_ms, files, edits);
        ImGui::End();
    }
    return edits;
}

void Panel::frame(Renderer& renderer, PanelState& state, const FrameDesc& drawn,
                  const FrameStats& stats, double frame_ms, MaterialLibrary* files) {
    if (files) {
        for (std::string& line : files->poll(renderer)) {
            impl_->say(std::move(line));
        }
    }
    const PanelEdits edits = draw(renderer, state, drawn, stats, frame_ms, files);
    for (std::string& line : apply_panel_edits(edits, renderer, state, files)) {
        impl_->say(std::move(line));
    }
}

void Panel::note(std::vector<std::string> lines) {
    for (std::string& line : lines) {
        impl_->say(std::move(line));
    }
}

bool PanelEdits::empty() const {
    return materials.empty() && forced_tiers.empty() && !mask && !lod_pixels &&
           !compress_textures && texture_paths.empty() && save.empty() && !save_all;
}

std::vector<PanelLight> panel_lights(const Scene& scene) {
    std::vector<PanelLight> out;
    for (const NodeHandle n : scene.light_nodes()) {
        const SceneLight l = *scene.light(n);
        out.push_back({*scene.name(n), l.kind == LightKind::Point, glm::dvec3((*scene.world(n))[3]),
                       l.color, l.intensity});
    }
    return out;
}

namespace {

void write_lights(const std::vector<PanelLight>& edited, Scene& scene) {
    const std::vector<NodeHandle> nodes = scene.light_nodes();
    for (std::size_t i = 0; i < edited.size() && i < nodes.size(); ++i) {
        SceneLight l = *scene.light(nodes[i]);
        l.color = edited[i].color;
        l.intensity = edited[i].intensity;
        (void)scene.set_light(nodes[i], l);
        if (edited[i].point) {
            (void)scene.set_world_position(nodes[i], edited[i].position);
        }
    }
    scene.update();
}

}  // namespace

namespace {

// The Lights tab's environment: a loaded file added and turned on (the one it replaces removed
// once the new one is prepared), then the state written into the scene and read back from it.
void apply_environment(const PanelEdits& edits, Renderer& renderer, PanelState& state, Scene* scene,
                       std::vector<std::string>& said) {
    PanelEnvironment& env = state.environment;
    if (edits.environment_file) {
        auto added = renderer.add_environment(edits.environment_file, edits.environment_path);
        if (!added) {
            env.error = added.error();
            said.push_back(added.error() + " (environment unchanged)");
        } else {
            if (env.loaded.valid() && !env.retired.valid()) {
                env.retired = env.loaded;
            } else if (env.loaded.valid()) {
                // Replaced before it was prepared: never shown (the retired one still is).
                (void)renderer.remove_environment(env.loaded);
            }
            env.loaded = env.handle = *added;
            env.on = true;
            state.environment_edited = true;
            said.push_back("environment from " + edits.environment_path);
        }
    }
    if (env.handle.valid() && !renderer.has_environment(env.handle)) {
        env.handle = {};  // removed by the host (a level change)
    }
    if (env.retired.valid() && renderer.environment(env.handle)) {
        (void)renderer.remove_environment(env.retired);
        env.retired = {};
    }
    if (!scene) {
        return;
    }
    if (state.environment_edited) {
        scene->set_environment(env.on ? env.handle : EnvironmentHandle{}, env.intensity,
                               env.rotation);
    }
    if (scene->environment().valid()) {
        env.handle = scene->environment();
        env.on = true;
    } else if (state.environment_edited || !env.handle.valid()) {
        env.on = false;
    }
    env.intensity = scene->environment_intensity();
    env.rotation = scene->environment_rotation();
    state.environment_edited = false;
}

}  // namespace

namespace {

// The Passes toggles and the ambient into the scene where the panel changed them (since
// `before`), and `state` then shows the scene's (a host may set them on the scene itself).
void write_frame_controls(const PanelState& before, Scene& scene, PanelState& state) {
    if (state.diffuse != before.diffuse || state.specular != before.specular) {
        scene.set_passes(state.diffuse, state.specular);
    }
    if (state.ambient != before.ambient) {
        scene.set_ambient(state.ambient);
    }
    state.diffuse = scene.diffuse_pass();
    state.specular = scene.specular_pass();
    state.ambient = scene.ambient();
}

}  // namespace

std::vector<std::string> apply_panel_edits(const PanelEdits& edits, Renderer& renderer,
                                           PanelState& state, MaterialLibrary* files,
                                           Scene* scene) {
    std::vector<std::string> said;
    const PanelState before = state;
    state = edits.state;
    if (scene) {
        if (edits.state.lights_edited) {
            write_lights(edits.state.lights, *scene);
        }
        state.lights = panel_lights(*scene);
        state.lights_edited = false;  // applied: the scene holds them now
        write_frame_controls(before, *scene, state);
    }
    apply_environment(edits, renderer, state, scene, said);
    if (edits.mask) {
        renderer.set_mask(*edits.mask);
        said.push_back("mask: " + mask_text(*edits.mask) + " (every material re-picked)");
    }
    if (edits.lod_pixels) {
        const Status st = renderer.set_lod_pixels(*edits.lod_pixels);
        said.push_back(!st ? st.error()
                       : *edits.lod_pixels > 0.0
                           ? "levels of detail: at most " + std::to_string(*edits.lod_pixels) +
                                 " px of geometric error (perpixel and dot3 items)"
                           : std::string("levels of detail: off"));
    }
    if (edits.compress_textures) {
        renderer.set_compress_textures(*edits.compress_textures);
        const bool can = renderer.active().has(Feature::TextureCompressionS3tc);
        said.push_back(!*edits.compress_textures ? "texture compression: off"
                       : can
                           ? "texture compression: colour maps as S3TC"
                           : "texture compression asked, but " +
                                 renderer.active().missing_reason(Feature::TextureCompressionS3tc));
    }
    for (const auto& [h, tier] : edits.forced_tiers) {
        if (renderer.force_material_tier(h, tier) && renderer.material(h)) {
            said.push_back("material '" + renderer.material(h)->name + "': tier forced to " +
                           std::string(tier ? tier_name(*tier) : "auto") + " -> " +
                           std::string(tier_name(renderer.material_tier(h)->tier)));
        }
    }
    for (const auto& [h, desc] : edits.materials) {
        if (auto st = renderer.update_material(h, desc); !st) {
            said.push_back(st.error());
        }
    }
    if (!files) {
        return said;
    }
    for (const PanelEdits::TexturePath& t : edits.texture_paths) {
        files->set_texture_path(t.material, t.normal_map, t.path);
    }
    for (const MaterialHandle h : edits.save) {
        const MaterialBinding* b = files->binding(h);
        auto st = files->save(renderer, h);
        said.push_back(st ? "saved " + (b ? b->path : std::string("material")) : st.error());
    }
    if (edits.save_all) {
        auto st = files->save_all(renderer);
        said.push_back(st ? std::string("saved every material file") : st.error());
    }
    return said;
}

void Panel::Impl::passes(PanelState& state) {
    ImGui::TextUnformatted("Passes");
    ImGui::SameLine();
    ImGui::Checkbox("Diffuse##global", &state.diffuse);
    remember("pass.diffuse");
    ImGui::SameLine();
    ImGui::Checkbox("Specular##global", &state.specular);
    remember("pass.specular");
}

void Panel::Impl::materials(const Renderer& r, PanelEdits& edits, const MaterialLibrary* files) {
    PanelState& state = edits.state;
    const std::size_t count = r.material_count();
    if (count == 0) {
        ImGui::TextUnformatted("No materials.");
        return;
    }
    state.selected = std::min(state.selected, count - 1);
    const MaterialHandle h = r.material_at(state.selected);
    const MaterialDesc* current = r.material(h);
    const TierChoice* choice = r.material_tier(h);
    if (!current || !choice) {
        return;
    }
    if (ImGui::BeginCombo("Material", current->name.c_str())) {
        for (std::size_t i = 0; i < count; ++i) {
            const MaterialDesc* m = r.material(r.material_at(i));
            const TierChoice* c = r.material_tier(r.material_at(i));
            const std::string label =
                m->name + "  [" + std::string(tier_name(c->tier)) + "]##m" + std::to_string(i);
            if (ImGui::Selectable(label.c_str(), i == state.selected)) {
                state.selected = i;
            }
            remember("material.item." + std::to_string(i));
        }
        ImGui::EndCombo();
    }
    remember("material.pick");
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip("or click a surface in the view");
    }
    ImGui::Text("Tier: %s", std::string(tier_name(choice->tier)).c_str());
    ImGui::TextWrapped("%s", choice->reason.c_str());
    int forced = technique_index(r.material_forced_tier(h));
    if (ImGui::Combo("Force tier", &forced, kTechniques, IM_ARRAYSIZE(kTechniques))) {
        edits.forced_tiers.emplace_back(h, technique_at(forced));
    }
    remember("material.force");

    MaterialDesc m = *current;
    bool changed = false;
    changed |= ImGui::Checkbox("Diffuse pass", &m.diffuse_enabled);
    remember("material.diffuse_pass");
    ImGui::SameLine();
    changed |= ImGui::Checkbox("Specular pass", &m.specular_enabled);
    remember("material.specular_pass");
    ImGui::SameLine();
    changed |= ImGui::Checkbox("Double sided", &m.double_sided);
    remember("material.double_sided");
    changed |= ImGui::ColorEdit3("Diffuse", &m.diffuse.x, ImGuiColorEditFlags_Float);
    remember("material.diffuse");
    changed |= ImGui::ColorEdit3("Specular", &m.specular.x, ImGuiColorEditFlags_Float);
    remember("material.specular");
    changed |= ImGui::SliderFloat("Exponent", &m.shininess, 0.0f, 1024.0f, "%.1f",
                                  ImGuiSliderFlags_Logarithmic);
    remember("material.exponent");
    changed |= ImGui::SliderFloat("Normal strength", &m.normal_scale, 0.0f, 4.0f, "%.2f");
    remember("material.normal_scale");
    changed |= gltf_inputs(m);
    if (const std::string note = r.material_note(h); !note.empty()) {
        ImGui::TextWrapped("%s", note.c_str());  // what the tier really draws
    }
    textures(h, m, files, edits, changed);
    if (changed) {
        m.shininess = std::max(0.0f, m.shininess);
        edits.materials.emplace_back(h, std::move(m));
    }

    ImGui::Separator();
    shown_error.clear();
    if (!files) {
        ImGui::TextDisabled("No material files (Save disabled).");
        return;
    }
    const MaterialBinding* b = files->binding(h);
    if (!b) {
        ImGui::TextDisabled("This material has no file.");
        return;
    }
    ImGui::TextWrapped("File: %s%s", b->path.c_str(), b->exists ? "" : " (not yet written)");
    if (ImGui::Button("Save")) {
        edits.save.push_back(h);
    }
    remember("material.save");
    ImGui::SameLine();
    if (ImGui::Button("Save all")) {
        edits.save_all = true;
    }
    remember("material.save_all");
    ImGui::SameLine();
    ImGui::TextDisabled("edits on disk apply within 1 s");
    if (!b->error.empty()) {
        shown_error = b->error;
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.4f, 0.35f, 1.0f));
        ImGui::TextWrapped("%s", b->error.c_str());
        ImGui::PopStyleColor();
        remember("material.error");
    }
    for (const std::string& w : b->warnings) {
        ImGui::TextWrapped("warning: %s", w.c_str());
    }
}

void Panel::Impl::textures(MaterialHandle h, MaterialDesc& m, const MaterialLibrary* files,
                           PanelEdits& edits, bool& changed) {
    const MaterialBinding* b = files ? files->binding(h) : nullptr;
    struct Slot {
        const char* label;
        const char* id;
        bool normal;
        std::map<std::uint32_t, std::string>* buffers;
        MapImage* texture;
    };
    const Slot slots[] = {
        {"Diffuse texture", "diffuse_texture", false, &diffuse_path, &m.diffuse_texture},
        {"Normal map", "normal_map", true, &normal_path, &m.normal_map}};
    for (const Slot& slot : slots) {
        ImGui::PushID(slot.id);
        auto [it, inserted] = slot.buffers->try_emplace(h.index);
        if (inserted && b) {
            const std::string& known = slot.normal ? b->normal_map : b->diffuse_texture;
            if (!known.empty()) {
                it->second = (std::filesystem::path(b->path).parent_path() / known).string();
            }
        }
        const MapImage& tex = *slot.texture;  // its size, without decoding a released map
        const std::string what =
            tex ? std::to_string(tex.width()) + "x" + std::to_string(tex.height()) : "none";
        ImGui::Text("%s: %s", slot.label, what.c_str());
        ImGui::SetNextItemWidth(200.0f);
        const bool enter =
            ImGui::InputText("##path", &it->second, ImGuiInputTextFlags_EnterReturnsTrue);
        remember(std::string("material.") + slot.id + ".path");
        ImGui::SameLine();
        const bool load = ImGui::Button("Load");
        remember(std::string("material.") + slot.id + ".load");
        ImGui::SameLine();
        if (ImGui::Button("Clear")) {
            *slot.texture = nullptr;
            changed = true;
        }
        remember(std::string("material.") + slot.id + ".clear");
        if ((enter || load) && !it->second.empty()) {
            auto img = load_map_image(it->second);
            if (!img) {
                say(img.error() + " (material unchanged)");
            } else if (img->channels() < 3) {
                say(it->second + ": " + std::to_string(img->channels()) +
                    " channel(s); a texture needs RGB (material unchanged)");
            } else {
                *slot.texture = std::move(img).value();
                if (files) {
                    edits.texture_paths.push_back({h, slot.normal, it->second});
                }
                say("material '" + m.name + "': " + slot.label + " from " + it->second);
                changed = true;
            }
        }
        ImGui::PopID();
    }
}

// The glTF material's inputs (metal/rough: the renderer resolves kd, ks and m again on the edit),
// the emissive colour and the occlusion strength.
bool Panel::Impl::gltf_inputs(MaterialDesc& m) {
    bool changed = false;
    // Only glTF materials have these (the paper's materials keep their compact editor).
    const bool gltf = m.pbr || m.occlusion_texture || m.emissive_texture ||
                      glm::any(glm::greaterThan(m.emissive, glm::vec3(0.0f)));
    if (!gltf) {
        return false;
    }
    if (m.pbr) {
        changed |= ImGui::SliderFloat("Metallic", &m.pbr->metallic, 0.0f, 1.0f, "%.2f");
        remember("material.metallic");
        changed |= ImGui::SliderFloat("Roughness", &m.pbr->roughness, 0.0f, 1.0f, "%.2f");
        remember("material.roughness");
    }
    changed |= ImGui::ColorEdit3("Emissive", &m.emissive.x, ImGuiColorEditFlags_Float);
    remember("material.emissive");
    if (m.occlusion_texture) {
        changed |= ImGui::SliderFloat("Occlusion", &m.occlusion_strength, 0.0f, 1.0f, "%.2f");
        remember("material.occlusion_strength");
    }
    return alpha_inputs(m) || changed;
}

// alphaMode, the material's alpha and (MASK) the cutoff. A new mode resolves a glTF material again
// (kd keeps the base texture's alpha only for MASK and BLEND).
bool Panel::Impl::alpha_inputs(MaterialDesc& m) {
    static const char* kModes[] = {"Opaque", "Mask", "Blend"};
    int mode = int(m.alpha_mode);
    bool changed = false;
    if (ImGui::Combo("Alpha mode", &mode, kModes, IM_ARRAYSIZE(kModes))) {
        m.alpha_mode = AlphaMode(mode);
        if (m.pbr) {
            m.resolved_from.reset();
        }
        changed = true;
    }
    remember("material.alpha_mode");
    if (m.alpha_mode != AlphaMode::Opaque) {
        ImGui::SameLine();
        ImGui::SetNextItemWidth(80.0f);
        changed |= ImGui::SliderFloat("Alpha", &m.alpha, 0.0f, 1.0f, "%.2f");
        remember("material.alpha");
    }
    if (m.alpha_mode == AlphaMode::Mask) {
        changed |= ImGui::SliderFloat("Cutoff", &m.alpha_cutoff, 0.0f, 1.0f, "%.2f");
        remember("material.alpha_cutoff");
    }
    return changed;
}

void Panel::Impl::capabilities(const Renderer& r, PanelEdits& edits) {
    const Capabilities& sup = r.supported();
    const Capabilities& act = r.active();
    ImGui::TextWrapped("%s - GL %s, %d texture units", sup.renderer.c_str(),
                       sup.version_string.c_str(), sup.max_texture_units);
    CapabilityMask mask = r.mask();
    bool changed = false;
    // First, with the caps below, so they stay in view however many features the list after
    // them grows to.
    if (ImGui::Button("No mask")) {
        changed = !mask.empty();
        mask = {};
    }
    remember("cap.reset");
    // One click to an old driver (tangent/mask.hpp's presets).
    ImGui::SameLine();
    ImGui::TextUnformatted("Emulate:");
    for (const MaskPreset& p : mask_presets()) {
        ImGui::SameLine();
        if (ImGui::SmallButton(p.label.c_str())) {
            mask = p.mask;
            changed = true;
        }
        remember("cap.preset." + p.name);
    }
    int version = 0;
    if (mask.max_gl_version) {
        for (int k = 1; k < IM_ARRAYSIZE(kVersions); ++k) {
            if (kVersions[k] == mask.max_gl_version->str()) {
                version = k;
            }
        }
    }
    if (ImGui::Combo("Max GL version", &version, kVersions, IM_ARRAYSIZE(kVersions))) {
        changed = true;
        mask.max_gl_version = version == 0 ? std::nullopt : parse_version_value(kVersions[version]);
    }
    remember("cap.max_gl");
    int units = mask.max_texture_units.value_or(0);
    if (ImGui::SliderInt("Max texture units", &units, 0, std::max(1, sup.max_texture_units),
                         units == 0 ? "no cap" : "%d")) {
        changed = true;
        mask.max_texture_units = units <= 0 ? std::nullopt : std::optional<int>(units);
    }
    remember("cap.units");
    int technique = technique_index(mask.technique);
    if (ImGui::Combo("Technique", &technique, kTechniques, IM_ARRAYSIZE(kTechniques))) {
        changed = true;
        mask.technique = technique_at(technique);
    }
    remember("cap.technique");
    ImGui::TextDisabled("feature: supported / active; tick to remove it (live fallback)");
    for (std::size_t i = 0; i < kFeatureCount; ++i) {
        const Feature f = Feature(i);
        const auto& exts = feature_extensions(f);
        bool removed = std::any_of(exts.begin(), exts.end(), [&](std::string_view e) {
            return std::find(mask.disabled_extensions.begin(), mask.disabled_extensions.end(), e) !=
                   mask.disabled_extensions.end();
        });
        const std::string label = "Remove " + std::string(exts.front());
        if (ImGui::Checkbox(label.c_str(), &removed)) {
            changed = true;
            auto& d = mask.disabled_extensions;
            if (removed) {
                d.emplace_back(exts.front());
            } else {
                d.erase(std::remove_if(d.begin(), d.end(),
                                       [&](const std::string& e) {
                                           return std::find(exts.begin(), exts.end(), e) !=
                                                  exts.end();
                                       }),
                        d.end());
            }
        }
        remember("cap." + std::string(feature_name(f)));
        ImGui::SameLine();
        ImGui::TextColored(
            act.has(f) ? ImVec4(0.5f, 0.9f, 0.5f, 1.0f) : ImVec4(0.9f, 0.5f, 0.4f, 1.0f), "%s / %s",
            sup.has(f) ? "yes" : "no", act.has(f) ? "active" : "off");
    }
    if (changed) {
        edits.mask = mask;
    }
    ImGui::Separator();
    for (std::size_t i = 0; i < r.material_count(); ++i) {
        const MaterialHandle h = r.material_at(i);
        ImGui::TextWrapped("%s: %s", r.material(h)->name.c_str(),
                           r.material_tier(h)->reason.c_str());
    }
}

void Panel::Impl::lights(PanelState& state) {
    ImGui::Checkbox("Animate", &state.animate_lights);
    remember("light.animate");
    ImGui::ColorEdit3("Ambient", &state.ambient.x);
    remember("light.ambient");
    if (state.clock_end > 0.0) {
        ImGui::Checkbox("Play", &state.playing);
        remember("anim.play");
        ImGui::SameLine();
        float t = float(state.clock);
        if (ImGui::SliderFloat("Time", &t, 0.0f, float(state.clock_end), "%.2f s")) {
            state.clock = t;  // scrubbing: the next frame poses the scene at t
        }
        remember("anim.time");
    }
    for (std::size_t i = 0; i < state.lights.size(); ++i) {
        PanelLight& l = state.lights[i];
        ImGui::PushID(int(i));
        ImGui::Separator();
        ImGui::Text("%s (%s)", l.name.c_str(), l.point ? "point" : "directional");
        bool edited = false;
        if (l.point) {
            edited |= ImGui::DragScalarN("Position", ImGuiDataType_Double, &l.position.x, 3, 0.05f);
            remember("light." + std::to_string(i) + ".position");
        }
        edited |= ImGui::ColorEdit3("Colour", &l.color.x, ImGuiColorEditFlags_Float);
        remember("light." + std::to_string(i) + ".color");
        edited |= ImGui::SliderFloat("Intensity", &l.intensity, 0.0f, 4.0f, "%.2f");
        remember("light." + std::to_string(i) + ".intensity");
        state.lights_edited |= edited;
        ImGui::PopID();
    }
}

// The environment: on/off, intensity, rotation, and a file (its error shown under the field, the
// environment unchanged).
void Panel::Impl::environment(const Renderer& r, PanelEdits& edits) {
    PanelEnvironment& env = edits.state.environment;
    ImGui::Separator();
    const auto prepared = r.environment(env.handle);
    ImGui::Text("Environment: %s", prepared             ? prepared->name.c_str()
                                   : env.handle.valid() ? "(being prepared)"
                                                        : "none");
    bool edited = ImGui::Checkbox("Environment on", &env.on);
    remember("env.on");
    edited |= ImGui::SliderFloat("Env intensity", &env.intensity, 0.0f, 4.0f, "%.2f");
    remember("env.intensity");
    edited |= ImGui::SliderFloat("Env rotation", &env.rotation, -3.14159f, 3.14159f, "%.2f rad");
    remember("env.rotation");
    ImGui::SetNextItemWidth(200.0f);
    const bool enter =
        ImGui::InputText("##envpath", &environment_path, ImGuiInputTextFlags_EnterReturnsTrue);
    remember("env.path");
    ImGui::SameLine();
    const bool load = ImGui::Button("Load##env");
    remember("env.load");
    if ((enter || load) && !environment_path.empty()) {
        auto cube = load_environment(environment_path);
        if (!cube) {
            env.error = cube.error();
            say(cube.error() + " (environment unchanged)");
        } else {
            env.error.clear();
            edits.environment_file =
                std::make_shared<const EnvironmentCube>(std::move(cube).value());
            edits.environment_path = environment_path;
        }
    }
    if (!env.error.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.4f, 0.35f, 1.0f));
        ImGui::TextWrapped("%s", env.error.c_str());
        ImGui::PopStyleColor();
    }
    edits.state.environment_edited |= edited;
}

// RendererDesc::lod_pixels, live: the bound, and what it changed in the last frame.
void Panel::Impl::levels_of_detail(const Renderer& r, const FrameStats& s, PanelEdits& edits) {
    float px = float(r.desc().lod_pixels);
    if (ImGui::SliderFloat("Levels of detail", &px, 0.0f, 4.0f, px > 0.0f ? "%.2f px" : "off")) {
        edits.lod_pixels = double(std::max(px, 0.0f));
    }
    remember("stats.lod_pixels");
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "perpixel items (and dot3 items whose lights and eye are far) draw the coarsest level "
            "of their mesh whose geometric error is at most this many pixels; off: full meshes. "
            "The first move above 0 builds every mesh's levels (about 3 us a triangle). Shading "
            "moves by more than the bound (README).");
    }
    ImGui::Text("triangles %zu, items at a coarser level %zu", s.triangles, s.lod_items);
}

// RendererDesc::compress_textures, live: the switch, and what the textures now hold.
void Panel::Impl::texture_compression(const Renderer& r, const FrameStats& s, PanelEdits& edits) {
    bool on = r.desc().compress_textures;
    if (ImGui::Checkbox("Compress textures (S3TC)", &on)) {
        edits.compress_textures = on;
    }
    remember("stats.compress_textures");
    if (ImGui::IsItemHovered()) {
        ImGui::SetTooltip(
            "colour maps uploaded as DXT1/DXT5 and perpixel's normal maps as RGTC2, compressed by "
            "the driver: an eighth or a quarter of the memory, a little less accuracy "
            "(tangent-accuracy's texture_compression rows); the fixed-function tiers' normal maps "
            "stay as they are. Every texture is uploaded again.");
    }
    ImGui::Text("textures %.1f MB%s", double(s.texture_bytes) / 1e6,
                on && !r.active().has(Feature::TextureCompressionS3tc)
                    ? " (driver lacks texture_compression_s3tc: uncompressed)"
                    : "");
}

void Panel::Impl::stats(const Renderer& r, const FrameStats& s, double frame_ms,
                        PanelEdits& edits) {
    ImGui::Text("frame %.2f ms (%.0f fps)", frame_ms, frame_ms > 0.0 ? 1000.0 / frame_ms : 0.0);
    ImGui::Text("CPU: render %.3f ms, of which light vectors %.3f ms", s.cpu_ms, s.cpu_update_ms);
    if (s.gpu_ms >= 0.0) {
        ImGui::Text("GPU: %.3f ms (timer query)", s.gpu_ms);
    } else {
        ImGui::TextDisabled("GPU: no timer queries on this driver");
    }
    ImGui::Text("passes %d: gouraud %d, dot3 %d, perpixel %d", s.passes, s.passes_per_tier[0],
                s.passes_per_tier[1], s.passes_per_tier[2]);
    ImGui::Text("vertices updated %zu (with H %zu)", s.vertices_updated, s.half_vectors_updated);
    ImGui::Text("pairs recomputed %zu, reused %zu", s.pairs_recomputed, s.pairs_reused);
    const Renderer::GlObjects o = r.live_gl_objects();
    ImGui::Text("GL objects: %d textures, %d programs", o.textures, o.programs);
    levels_of_detail(r, s, edits);
    texture_compression(r, s, edits);
    for (const Workaround& w : known_workarounds()) {
        const bool on = w.name != kWorkaroundImguiLostKeyPress || desc.latch_keys;
        ImGui::TextWrapped("workaround %.*s: %s", int(w.name.size()), w.name.data(),
                           on ? "on" : "off (disabled)");
        if (ImGui::IsItemHovered()) {
            ImGui::SetTooltip("%.*s", int(w.reason.size()), w.reason.data());
        }
    }
    remember("stats.workarounds");
    float top = 1.0f;
    for (float v : history) {
        top = std::max(top, v);
    }
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, "frame ms (max %.1f)", double(top));
    ImGui::PlotLines("##frametimes", history.data(), int(history.size()), int(history_next),
                     overlay, 0.0f, top * 1.1f, ImVec2(-1.0f, 90.0f));
    remember("stats.plot");
}

ViewInput Panel::view_input() const {
    return impl_->view;
}
bool Panel::wants_mouse() const {
    ContextGuard guard(impl_->ctx);
    return ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureMouse;
}
bool Panel::wants_keyboard() const {
    ContextGuard guard(impl_->ctx);
    return ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard;
}
std::optional<WidgetRect> Panel::widget(std::string_view id) const {
    const auto it = impl_->rects.find(id);
    if (it == impl_->rects.end()) {
        return std::nullopt;
    }
    return it->second;
}
std::vector<std::string> Panel::widget_ids() const {
    std::vector<std::string> ids;
    for (const auto& [id, r] : impl_->rects) {
        ids.push_back(id);
    }
    return ids;
}
std::vector<std::string> Panel::take_log() {
    std::vector<std::string> out;
    out.swap(impl_->log);
    return out;
}
const std::optional<FrameAccuracy>& Panel::accuracy() const {
    return impl_->accuracy.result();
}
AccuracyStats Panel::accuracy_stats() const {
    return impl_->accuracy.stats();
}
void Panel::set_tier_comparison(std::vector<TierPoint> points) {
    impl_->accuracy.set_comparison(std::move(points));
}
const std::vector<TierPoint>& Panel::tier_comparison() const {
    return impl_->accuracy.comparison();
}
const std::string& Panel::shown_error() const {
    return impl_->shown_error;
}

}  // namespace tangent
