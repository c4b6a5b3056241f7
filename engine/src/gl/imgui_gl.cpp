#include "gl/imgui_gl.hpp"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl2.h>
#include <backends/imgui_impl_opengl3.h>
#include <epoxy/gl.h>
#include <imgui.h>

#include <string_view>
// After epoxy: GLFW must not bring its own GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace tangent::detail {

static_assert(kGlfwKeyEscape == GLFW_KEY_ESCAPE && kGlfwKeyF1 == GLFW_KEY_F1);

namespace {

// The GLFW callbacks are ours, not the backend's (it is initialised without installing any):
// ImGui's GLFW callbacks act on the *current* ImGui context, and the panel leaves the host's
// context current between its calls, so each callback makes the panel's context current around
// the backend's handler and then chains to the callback that was installed before (the host's).
//
// Workaround "imgui-186-lost-key-press": ImGui 1.86 keeps keys as state (io.KeysDown), so a key
// pressed and released within one glfwPollEvents (a slow frame, a scripted key) is never seen by
// IsKeyPressed. The latch counts GLFW's press events themselves in the key callback.
// Switch: PanelDesc::latch_keys = false. Triggered by WindowGLTest.AKeyPressedAndReleasedBetween-
// TwoPollsIsNotLost (and, under load, by the demo's Escape in
// DragWheelAndEscapeReachTheOrbitCamera).
struct GlfwHook {
    GLFWwindow* window = nullptr;
    ImGuiContext* ctx = nullptr;
    bool latch = false;
    KeyPresses presses;
    GLFWwindowfocusfun focus = nullptr;
    GLFWcursorenterfun enter = nullptr;
    GLFWmousebuttonfun button = nullptr;
    GLFWscrollfun scroll = nullptr;
    GLFWkeyfun key = nullptr;
    GLFWcharfun chr = nullptr;
};
GlfwHook hook;  // one panel per process drives a window

// Runs `handler` under the panel's context when the event is for its window, then the previous
// callback (whatever the window).
template <class Handler, class Previous, class... Args>
void dispatch(GLFWwindow* w, Handler handler, Previous previous, Args... args) {
    if (w == hook.window && hook.ctx) {
        ImGuiContext* current = ImGui::GetCurrentContext();
        ImGui::SetCurrentContext(hook.ctx);
        handler(w, args...);
        ImGui::SetCurrentContext(current);
    }
    if (previous) {
        previous(w, args...);
    }
}

void on_focus(GLFWwindow* w, int focused) {
    dispatch(w, ImGui_ImplGlfw_WindowFocusCallback, hook.focus, focused);
}
void on_enter(GLFWwindow* w, int entered) {
    dispatch(w, ImGui_ImplGlfw_CursorEnterCallback, hook.enter, entered);
}
void on_button(GLFWwindow* w, int button, int action, int mods) {
    dispatch(w, ImGui_ImplGlfw_MouseButtonCallback, hook.button, button, action, mods);
}
void on_scroll(GLFWwindow* w, double x, double y) {
    dispatch(w, ImGui_ImplGlfw_ScrollCallback, hook.scroll, x, y);
}
void on_key(GLFWwindow* w, int key, int scancode, int action, int mods) {
    if (w == hook.window && hook.latch && action == GLFW_PRESS) {
        hook.presses.escape += key == GLFW_KEY_ESCAPE ? 1 : 0;
        hook.presses.f1 += key == GLFW_KEY_F1 ? 1 : 0;
    }
    dispatch(w, ImGui_ImplGlfw_KeyCallback, hook.key, key, scancode, action, mods);
}
void on_char(GLFWwindow* w, unsigned int c) {
    dispatch(w, ImGui_ImplGlfw_CharCallback, hook.chr, c);
}

}  // namespace

bool imgui_glfw_init(void* glfw_window, bool latch_keys) {
    GLFWwindow* w = static_cast<GLFWwindow*>(glfw_window);
    if (hook.window || !ImGui_ImplGlfw_InitForOpenGL(w, false)) {
        return false;
    }
    hook = {w,          ImGui::GetCurrentContext(),
            latch_keys, {},
            nullptr,    nullptr,
            nullptr,    nullptr,
            nullptr,    nullptr};
    hook.focus = glfwSetWindowFocusCallback(w, on_focus);
    hook.enter = glfwSetCursorEnterCallback(w, on_enter);
    hook.button = glfwSetMouseButtonCallback(w, on_button);
    hook.scroll = glfwSetScrollCallback(w, on_scroll);
    hook.key = glfwSetKeyCallback(w, on_key);
    hook.chr = glfwSetCharCallback(w, on_char);
    return true;
}

void imgui_glfw_shutdown() {
    ImGui_ImplGlfw_Shutdown();
    if (hook.window) {
        // Puts back what was installed before, unless someone installed theirs over ours since.
        GLFWwindow* w = hook.window;
        auto put_back = [](auto set, GLFWwindow* win, auto ours, auto previous) {
            const auto now = set(win, previous);
            if (now != ours) {
                set(win, now);
            }
        };
        put_back(glfwSetWindowFocusCallback, w, on_focus, hook.focus);
        put_back(glfwSetCursorEnterCallback, w, on_enter, hook.enter);
        put_back(glfwSetMouseButtonCallback, w, on_button, hook.button);
        put_back(glfwSetScrollCallback, w, on_scroll, hook.scroll);
        put_back(glfwSetKeyCallback, w, on_key, hook.key);
        put_back(glfwSetCharCallback, w, on_char, hook.chr);
        hook = {};
    }
}

KeyPresses imgui_glfw_take_key_presses() {
    const KeyPresses p = hook.presses;
    hook.presses = {};
    return p;
}

void imgui_glfw_new_frame() {
    ImGui_ImplGlfw_NewFrame();
}

namespace {

// Per panel context: which backend draws it (set by imgui_gl_init under that context).
bool uses_opengl3() {
    return ImGui::GetIO().BackendRendererName &&
           std::string_view(ImGui::GetIO().BackendRendererName).find("opengl3") !=
               std::string_view::npos;
}

bool core_profile_current() {
    if (epoxy_gl_version() < 32) {
        return false;
    }
    GLint profile = 0;
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    return (profile & GL_CONTEXT_CORE_PROFILE_BIT) != 0;
}

}  // namespace

unsigned imgui_texture(unsigned texture, int width, int height, const unsigned char* rgba) {
    GLint bound = 0, alignment = 4;
    glGetIntegerv(GL_TEXTURE_BINDING_2D, &bound);
    glGetIntegerv(GL_UNPACK_ALIGNMENT, &alignment);
    GLuint t = texture;
    if (!t) {
        glGenTextures(1, &t);
    }
    glBindTexture(GL_TEXTURE_2D, t);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
    glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
    glBindTexture(GL_TEXTURE_2D, GLuint(bound));
    return t;
}

void imgui_texture_delete(unsigned texture) {
    const GLuint t = texture;
    if (t) {
        glDeleteTextures(1, &t);
    }
}

bool imgui_gl_init() {
    // Core profiles have no fixed function: ImGui's OpenGL3 backend (GLSL 1.50) draws there.
    return core_profile_current() ? ImGui_ImplOpenGL3_Init("#version 150")
                                  : ImGui_ImplOpenGL2_Init();
}

void imgui_gl_shutdown() {
    uses_opengl3() ? ImGui_ImplOpenGL3_Shutdown() : ImGui_ImplOpenGL2_Shutdown();
}

void imgui_gl_new_frame() {
    uses_opengl3() ? ImGui_ImplOpenGL3_NewFrame() : ImGui_ImplOpenGL2_NewFrame();
}

void imgui_gl_render(ImDrawData* data, int framebuffer_width, int framebuffer_height) {
    // Both backends save and restore the state they touch; the viewport is ours to set.
    GLint viewport[4] = {};
    glGetIntegerv(GL_VIEWPORT, viewport);
    glViewport(0, 0, framebuffer_width, framebuffer_height);
    if (uses_opengl3()) {
        // Blends alpha as ONE, ONE_MINUS_SRC_ALPHA: an opaque back buffer stays opaque.
        ImGui_ImplOpenGL3_RenderDrawData(data);
    } else {
        ImGui_ImplOpenGL2_RenderDrawData(data);
        // The OpenGL2 backend blends alpha like colour (SRC_ALPHA, ONE_MINUS_SRC_ALPHA), which
        // leaves a < 1 under the panel: the back buffer is made opaque again.
        GLboolean mask[4] = {};
        GLfloat clear[4] = {};
        glGetBooleanv(GL_COLOR_WRITEMASK, mask);
        glGetFloatv(GL_COLOR_CLEAR_VALUE, clear);
        const GLboolean scissor = glIsEnabled(GL_SCISSOR_TEST);
        glDisable(GL_SCISSOR_TEST);
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
        glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        glColorMask(mask[0], mask[1], mask[2], mask[3]);
        glClearColor(clear[0], clear[1], clear[2], clear[3]);
        if (scissor) {
            glEnable(GL_SCISSOR_TEST);
        }
    }
    glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
}

}  // namespace tangent::detail
