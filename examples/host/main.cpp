// A game's host, written against the installed package as a new user writes it: its own GLFW
// window and context (compatibility, or core with --core), its own ImGui with Tangent's panel
// inside it, its own vertex array and buffer bound, its own debug callback, and a level change
// every 50 frames. It exits 1 naming the first promise of the host contract (DESIGN §13) that
// does not hold: no GL error, the host's state as it left it, its callback still called, lit
// pixels, opaque alpha, GL objects back at the baseline after each level change.
#include <tangent/gltf.hpp>
#include <tangent/panel.hpp>
#include <tangent/platform.hpp>

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl2.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr int kW = 480, kH = 270;

void GLAPIENTRY on_debug(GLenum, GLenum, GLuint, GLenum, GLsizei, const GLchar*, const void* n) {
    ++*static_cast<int*>(const_cast<void*>(n));
}

void check(bool ok, const std::string& promise) {
    if (!ok) {
        throw std::runtime_error(promise);
    }
}

// The game: its window, context, GL objects, debug callback and ImGui.
struct Game {
    GLFWwindow* window = nullptr;
    bool core = false;
    GLuint vao = 0, vbo = 0;
    int debug_messages = 0;

    explicit Game(bool core_profile) : core(core_profile) {
        check(glfwInit(), "glfwInit");
        glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, GLFW_TRUE);
        if (core) {
            glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
            glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
            glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
            glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
        }
        window = glfwCreateWindow(kW, kH, "host", nullptr, nullptr);
        check(window != nullptr, "a window");
        glfwMakeContextCurrent(window);
        glEnable(GL_DEBUG_OUTPUT);
        glDebugMessageCallback(on_debug, &debug_messages);
        glGenVertexArrays(1, &vao);
        glGenBuffers(1, &vbo);
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        glBufferData(GL_ARRAY_BUFFER, 1024, nullptr, GL_STATIC_DRAW);
        ImGui::CreateContext();
        ImGui_ImplGlfw_InitForOpenGL(window, true);
        core ? ImGui_ImplOpenGL3_Init("#version 150") : ImGui_ImplOpenGL2_Init();
    }
    ~Game() {
        ImGui_ImplGlfw_Shutdown();
        core ? ImGui_ImplOpenGL3_Shutdown() : ImGui_ImplOpenGL2_Shutdown();
        ImGui::DestroyContext();
        glfwDestroyWindow(window);
        glfwTerminate();
    }
    // What the game's own drawing leaves bound when it hands the frame to Tangent.
    void set_state() const {
        glBindVertexArray(vao);
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        glEnable(GL_BLEND);
        glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
        glActiveTexture(GL_TEXTURE3);
        glViewport(1, 2, 30, 40);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 8);
    }
    void check_state() const {
        auto get = [](GLenum name) {
            GLint v[4] = {};
            glGetIntegerv(name, v);
            return v[0] + (name == GL_VIEWPORT ? v[1] * 10 + v[2] * 100 + v[3] * 1000 : 0);
        };
        check(get(GL_VERTEX_ARRAY_BINDING) == GLint(vao), "the host's vertex array kept");
        check(get(GL_ARRAY_BUFFER_BINDING) == GLint(vbo), "the host's buffer kept");
        check(glIsEnabled(GL_BLEND) && get(GL_BLEND_DST_RGB) == GL_ONE_MINUS_SRC_ALPHA,
              "the host's blend kept");
        check(get(GL_ACTIVE_TEXTURE) == GL_TEXTURE3, "the host's active texture kept");
        check(get(GL_VIEWPORT) == 1 + 20 + 3000 + 40000, "the host's viewport kept");
        check(get(GL_UNPACK_ALIGNMENT) == 8, "the host's unpack alignment kept");
    }
    // The game's UI with Tangent's panel inside, in one ImGui frame the game renders.
    tangent::PanelEdits ui(tangent::Panel& panel, const tangent::Renderer& r,
                           const tangent::PanelState& state, const tangent::FrameDesc& frame,
                           const tangent::FrameStats& stats, int f) const {
        glViewport(0, 0, kW, kH);
        core ? ImGui_ImplOpenGL3_NewFrame() : ImGui_ImplOpenGL2_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        ImGui::SetNextWindowPos(ImVec2(300, 10), ImGuiCond_Always);
        ImGui::Begin("Game");
        ImGui::Text("frame %d", f);
        ImGui::End();
        tangent::PanelEdits edits = panel.draw_widgets(r, state, frame, stats, 16.0, nullptr);
        ImGui::Render();
        core ? ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData())
             : ImGui_ImplOpenGL2_RenderDrawData(ImGui::GetDrawData());
        return edits;
    }
};

// Lit pixels in the back buffer; every pixel must be opaque.
int lit_pixels() {
    std::vector<unsigned char> px(std::size_t(kW) * kH * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, kW, kH, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    int lit = 0;
    for (std::size_t i = 0; i < px.size(); i += 4) {
        lit += px[i] + px[i + 1] + px[i + 2] > 120 ? 1 : 0;
        check(px[i + 3] == 255, "alpha 1 after the frame");
    }
    return lit;
}

tangent::GltfInstance load(const tangent::GltfScene& g, tangent::Renderer& r,
                           tangent::Scene& scene) {
    tangent::GltfInstance level = tangent::instantiate_gltf(g, r, scene);
    if (!level.has_camera) {
        scene.set_camera_override(tangent::frame_bounds(level.bounds, double(kW) / kH));
    }
    check(!level.meshes.empty(), "a level with meshes");
    return level;
}

void run(const tangent::GltfScene& gltf, bool core, int frames) {
    Game game(core);
    // Tangent as a guest: the game's logger, its debug callback chained, the panel in its ImGui.
    const tangent::Capabilities caps = tangent::probe_capabilities();
    tangent::enable_gl_debug_output(caps);
    tangent::RendererDesc desc;
    desc.log = [](std::string_view l) { std::printf("tangent: %.*s\n", int(l.size()), l.data()); };
    auto renderer = tangent::Renderer::create(caps, desc);
    check(bool(renderer), "a renderer");
    tangent::Renderer& r = **renderer;
    tangent::PanelDesc pd;
    pd.host_imgui = true;
    auto panel = tangent::Panel::create(pd);
    check(bool(panel), "a guest panel");
    tangent::PanelState state;
    tangent::Scene scene;
    const int baseline = r.live_gl_objects().total();
    tangent::GltfInstance level = load(gltf, r, scene);
    int fewest_lit = kW * kH;
    for (int f = 0; f < frames; ++f) {
        if (f > 0 && f % 50 == 0) {  // a level change: everything of the old level goes
            check(bool(tangent::remove_gltf(level, r, scene)), "the level removed");
            check(r.live_gl_objects().total() == baseline && r.material_count() == 0,
                  "GL objects and materials back to the baseline after a level change");
            level = load(gltf, r, scene);
        }
        glfwPollEvents();
        game.set_state();
        scene.update();
        const tangent::FrameDesc& frame = scene.frame(kW, kH);
        const tangent::FrameStats stats = r.render(frame);
        game.check_state();
        glDebugMessageInsert(GL_DEBUG_SOURCE_APPLICATION, GL_DEBUG_TYPE_MARKER, 1,
                             GL_DEBUG_SEVERITY_NOTIFICATION, -1, "host frame");
        const tangent::PanelEdits edits = game.ui(**panel, r, state, frame, stats, f);
        (*panel)->note(tangent::apply_panel_edits(edits, r, state, nullptr, &scene));
        fewest_lit = std::min(fewest_lit, lit_pixels());
        glfwSwapBuffers(game.window);
        const std::vector<std::string> errors = tangent::drain_gl_errors();
        check(errors.empty(), "no GL error (" + (errors.empty() ? "" : errors.front()) + ")");
    }
    check(game.debug_messages >= frames, "the host's debug callback still called");
    check(fewest_lit > 100, "lit pixels in every frame");
    std::printf(
        "host: %s profile, %d frames, %d level changes, %d host debug messages, tier %s, "
        "fewest lit pixels %d: ok\n",
        core ? "core" : "compatibility", frames, (frames - 1) / 50, game.debug_messages,
        std::string(tangent::tier_name(r.material_tier(r.material_at(0))->tier)).c_str(),
        fewest_lit);
    (void)tangent::remove_gltf(level, r, scene);
}

}  // namespace

int main(int argc, char** argv) {
    bool core = false;
    int frames = 200;
    for (int i = 2; i < argc; ++i) {
        core = core || !std::strcmp(argv[i], "--core");
        frames = !std::strcmp(argv[i], "--frames") && i + 1 < argc ? std::atoi(argv[++i]) : frames;
    }
    auto gltf = argc > 1 ? tangent::load_gltf(argv[1]) : tangent::Error{"usage: host SCENE.gltf"};
    try {
        check(bool(gltf), gltf ? "" : gltf.error());
        run(*gltf, core, frames);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "host: broken: %s\n", e.what());
        return 1;
    }
    return 0;
}
