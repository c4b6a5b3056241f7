#pragma once
// The live panel (Dear ImGui, drawn with its OpenGL2 backend on compatibility contexts, so it runs
// on every tier down to GL 1.1, and its OpenGL3 backend on core profiles): pass toggles, materials
// (pick, edit, force a tier, save, hot reload), capabilities (remove extensions, cap the GL version
// or texture units: live fallback), lights, and stats.
//
// The host owns the window and the context. Standalone, the panel has its own ImGui context:
// windowed hosts hand the GLFW window over and ImGui's GLFW backend reads the input; headless
// hosts (tests, scripted runs) feed PanelInput each frame. As a guest (PanelDesc::host_imgui) it
// draws into the host's ImGui. Either way every call leaves the ImGui context that was current
// current again, constructor and destructor included. No ImGui header leaks from here.
#include <tangent/accuracy.hpp>
#include <tangent/frame.hpp>
#include <tangent/material_library.hpp>
#include <tangent/platform.hpp>
#include <tangent/renderer.hpp>
#include <tangent/result.hpp>
#include <tangent/scene.hpp>

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tangent {

struct PanelLight {
    std::string name;
    bool point = true;
    glm::dvec3 position{0.0};  // point lights, world space
    glm::vec3 color{1.0f};
    float intensity = 1.0f;
};

// The environment as the Lights tab shows it. Given a Scene, apply_panel_edits writes it into the
// scene (Scene::set_environment) and reads it back, as it does the lights; without one the host
// puts it in its FrameDesc (environment = on ? handle : none, with the intensity and rotation).
struct PanelEnvironment {
    EnvironmentHandle handle;  // what "on" names
    bool on = true;
    float intensity = 1.0f;
    float rotation = 0.0f;  // radians about +Y
    std::string error;      // the last file's failure, shown in the tab ("" after a success)
    // The environment the panel's last file replaced, removed from the renderer once the file's
    // own is prepared (frames draw the old one until then); only ones the panel loaded itself.
    EnvironmentHandle loaded, retired;
};

// What the host and the panel share. The panel returns it edited in PanelEdits::state; the host
// keeps it and reads it for its next FrameDesc.
struct PanelState {
    bool visible = true;  // F1 toggles it in a window
    bool diffuse = true;  // global pass toggles (FrameDesc::diffuse / specular)
    bool specular = true;
    bool animate_lights = true;
    glm::vec3 ambient{0.0f};  // FrameDesc::ambient (the Lights tab edits it)
    // The scene clock of a glTF animation (seconds): the Lights tab plays, pauses and scrubs it
    // when clock_end > 0 (the host sets it to the animation's duration).
    bool playing = false;
    double clock = 0.0;
    double clock_end = 0.0;
    std::vector<PanelLight> lights;
    bool lights_edited = false;  // set by the panel when it changed `lights`
    PanelEnvironment environment;
    bool environment_edited = false;  // set by the panel when it changed `environment`
    std::size_t selected = 0;         // index of the material being edited (Renderer::material_at)
    bool quit = false;  // set when Escape is pressed in the window outside a text field
};

// What the panel's widgets changed in one frame, as a value for the host to apply.
struct PanelEdits {
    PanelState state;  // the shared state as edited: pass toggles, lights, selection, visibility
    std::vector<std::pair<MaterialHandle, MaterialDesc>> materials;  // Renderer::update_material
    std::vector<std::pair<MaterialHandle, std::optional<Tier>>> forced_tiers;
    std::optional<CapabilityMask> mask;     // Renderer::set_mask
    std::optional<double> lod_pixels;       // Renderer::set_lod_pixels (the Stats tab)
    std::optional<bool> compress_textures;  // Renderer::set_compress_textures (the Stats tab)
    struct TexturePath {
        MaterialHandle material;
        bool normal_map = false;
        std::string path;
    };
    std::vector<TexturePath> texture_paths;  // MaterialLibrary::set_texture_path (for Save)
    std::vector<MaterialHandle> save;        // MaterialLibrary::save
    bool save_all = false;
    // An environment file the Lights tab loaded (tangent/texture_io.hpp's load_environment), and
    // its path: apply_panel_edits adds it to the renderer and turns it on.
    std::shared_ptr<const EnvironmentCube> environment_file;
    std::string environment_path;
    // "Compare tiers" was pressed: the host calls compare_tiers() before its next frame and hands
    // the points to Panel::set_tier_comparison.
    bool compare_tiers = false;
    bool empty() const;  // no renderer or file edit (the state may still differ)
};

// Applies `edits` in order (state, mask, levels of detail, forced tiers, materials, texture paths,
// saves); returns one line per change or failure worth saying. `files` may be null (file edits are
// dropped).
// With a `scene`, edited lights are written to its light nodes (colour, intensity, world
// position) and `state.lights` is then read back from it, so the panel always shows the scene's
// lights without the host copying them either way; so are the Passes toggles and the ambient
// (Scene::set_passes, set_ambient), which Scene::frame puts into every frame.
std::vector<std::string> apply_panel_edits(const PanelEdits& edits, Renderer& renderer,
                                           PanelState& state, MaterialLibrary* files,
                                           Scene* scene = nullptr);
// One configuration of the tier comparison: the same view drawn under `mask`.
struct TierPoint {
    std::string label;  // "perpixel", "dot3 2 units", ...
    CapabilityMask mask;
    double rmse = 0.0;  // the whole view against the CPU reference
    double psnr_db = 0.0;
    double frame_ms = 0.0;  // median of three frames, render() to glFinish
    bool pareto = false;    // no other point is both faster and more accurate
};
// Draws `frame` in every tier the driver allows under the renderer's mask (and dot3 at 2 and 3
// units as well as all of them), each measured against one CPU reference of the view at
// `width` wide (the frame's aspect); puts the mask back. Renders into the current framebuffer:
// call it before the next frame's render().
std::vector<TierPoint> compare_tiers(Renderer& renderer, const FrameDesc& frame,
                                     int width = kAccuracyWidth);
// The frame with the renderer's meshes and materials it draws, copied (tangent/accuracy.hpp).
std::shared_ptr<FrameSnapshot> snapshot_frame(const Renderer& renderer, const FrameDesc& frame);

// What the Accuracy tab has done: references started and finished (none on a steady frame).
struct AccuracyStats {
    std::size_t references_started = 0;
    std::size_t references_finished = 0;
    double last_reference_ms = 0.0;
};

// The scene's lights as the panel lists them: one per node with a light, in light_nodes() order.
std::vector<PanelLight> panel_lights(const Scene& scene);

// The keys a text field and a list need, for hosts that feed input themselves.
enum class PanelKey : std::uint8_t {
    Enter,
    Backspace,
    A,  // with ctrl: select all
    Delete,
    Tab,
    Left,
    Right,
    Up,
    Down,
    Home,
    End,
    Escape,
    C,  // with ctrl: copy, paste, cut, undo, redo
    V,
    X,
    Z,
    Y,
};
inline constexpr std::size_t kPanelKeyCount = 17;
struct PanelKeyEvent {
    PanelKey key = PanelKey::Enter;
    bool down = true;  // pressed (true) or released
};
struct PanelButtonEvent {
    int button = 0;  // 0 left, 1 right, 2 middle
    bool down = true;
};

// Input for a host without the GLFW backend, in framebuffer pixels (top-left origin).
struct PanelInput {
    glm::dvec2 mouse{-1.0, -1.0};
    std::array<bool, 3> buttons{};  // left, right, middle
    double wheel = 0.0;             // steps this frame, positive away from the user
    std::string text;               // characters typed this frame
    bool enter = false;
    bool backspace = false;
    bool ctrl = false;
    bool shift = false;
    bool key_a = false;  // with ctrl: select all
    // Presses and releases in the order they happened since the last feed (the host's event
    // callbacks). Each reaches ImGui in its own frame, so a key or a click that goes down and up
    // within one poll is seen as a press and then a release, never lost. The state fields above
    // (buttons, enter, backspace, key_a) still say "held" for hosts that poll.
    std::vector<PanelKeyEvent> key_events;
    std::vector<PanelButtonEvent> button_events;
};

// What the pointer did in the view (not over the panel) this frame, for the host's camera.
struct ViewInput {
    glm::dvec2 drag{0.0};  // left-button drag, pixels
    double wheel = 0.0;
    bool clicked = false;  // pressed and released without moving
    glm::dvec2 click{0.0};
};

struct PanelDesc {
    GLFWwindow* glfw_window = nullptr;  // the host's window (Window::native_handle() or its own);
                                        // null: headless (feed())
    // The host owns ImGui (its context, fonts, backends, GLFW callbacks): the panel creates no
    // context and installs nothing, and draws its window into the host's frame with
    // draw_widgets() (or draw()), between the host's ImGui::NewFrame() and ImGui::Render(). Input
    // then comes from the host's ImGui (feed() is not used). Excludes glfw_window.
    bool host_imgui = false;
    int plot_frames = 240;  // frame-time history length
    // Workaround "imgui-186-lost-key-press": Escape and F1 are taken from GLFW's press events, so
    // a press and release within one poll are not lost (ImGui 1.86 only sees key state). False:
    // ImGui's own key state decides, as before.
    bool latch_keys = true;
};

struct WidgetRect {
    glm::dvec2 min{0.0};
    glm::dvec2 max{0.0};
    glm::dvec2 centre() const { return (min + max) * 0.5; }
};

class Panel {
  public:
    // Needs the host's GL context current.
    static Result<std::unique_ptr<Panel>> create(const PanelDesc& desc = {});
    ~Panel();
    Panel(const Panel&) = delete;
    Panel& operator=(const Panel&) = delete;

    // Headless input for the next frame().
    void feed(const PanelInput& input);

    // Once per frame, after Renderer::render and before the swap or read-back: builds and draws
    // the panel (when visible) from what the renderer, `state` and `files` hold now, and returns
    // what the user changed. Nothing is applied here: the host applies the edits before its next
    // frame (apply_panel_edits), so data flows one way. `drawn` is the frame just rendered (for
    // picking); `files` may be null (no Save).
    PanelEdits draw(const Renderer& renderer, const PanelState& state, const FrameDesc& drawn,
                    const FrameStats& stats, double frame_ms, const MaterialLibrary* files);
    // A guest panel (PanelDesc::host_imgui): the panel's window in the host's current ImGui frame.
    // Same edits as draw(); the host renders its ImGui draw data as it always does.
    PanelEdits draw_widgets(const Renderer& renderer, const PanelState& state,
                            const FrameDesc& drawn, const FrameStats& stats, double frame_ms,
                            const MaterialLibrary* files);
    // The earlier form: polls `files`, draws, and applies the edits at once.
    [[deprecated(
        "call draw(), then apply_panel_edits() before the next frame; poll the files "
        "in the host")]] void
    frame(Renderer& renderer, PanelState& state, const FrameDesc& drawn, const FrameStats& stats,
          double frame_ms, MaterialLibrary* files);
    // The Accuracy tab's last measurement (nullopt before the first, or while the tab was never
    // open), its work counters, and the comparison it plots.
    const std::optional<FrameAccuracy>& accuracy() const;
    AccuracyStats accuracy_stats() const;
    void set_tier_comparison(std::vector<TierPoint> points);
    const std::vector<TierPoint>& tier_comparison() const;
    // Lines for the panel's status line and log (e.g. what apply_panel_edits or a reload said).
    void note(std::vector<std::string> lines);

    ViewInput view_input() const;
    bool wants_mouse() const;
    bool wants_keyboard() const;
    // Where a widget was drawn last frame, by its id (e.g. "pass.specular",
    // "cap.texture_env_dot3", "material.save"; "window" is the panel itself); nullopt when it was
    // not drawn or was clipped. For tests, scripted input and hosts that keep the view beside it.
    std::optional<WidgetRect> widget(std::string_view id) const;
    std::vector<std::string> widget_ids() const;
    // Lines the panel said (mask changes, saves, reloads, errors); each taken once.
    std::vector<std::string> take_log();
    // The error shown for the selected material's file, "" when none.
    const std::string& shown_error() const;

  private:
    struct Impl;  // engine/src/ui/panel.cpp
    explicit Panel(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

}  // namespace tangent
