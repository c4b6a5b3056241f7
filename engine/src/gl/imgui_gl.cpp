#include "gl/imgui_gl.hpp"

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl2.h>
#include <epoxy/gl.h>
#include <imgui.h>
// After epoxy: GLFW must not bring its own GL header.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace tangent::detail {

static_assert(kGlfwKeyEscape == GLFW_KEY_ESCAPE && kGlfwKeyF1 == GLFW_KEY_F1);

namespace {

// Workaround "imgui-186-lost-key-press": ImGui 1.86 keeps keys as state (io.KeysDown), so a key
// pressed and released within one glfwPollEvents (a slow frame, a scripted key) is never seen by
// IsKeyPressed. The latch counts GLFW's press events themselves; ImGui's key callback chains to it.
// Switch: PanelDesc::latch_keys = false. Triggered by WindowGLTest.AKeyPressedAndReleasedBetween-
// TwoPollsIsNotLost (and, under load, by the demo's Escape in
// DragWheelAndEscapeReachTheOrbitCamera).
struct KeyLatch {
    GLFWwindow* window = nullptr;
    GLFWkeyfun previous = nullptr;
    KeyPresses presses;
};
KeyLatch latch;  // one panel per process drives a window

void latch_key(GLFWwindow* w, int key, int scancode, int action, int mods) {
    if (w == latch.window && action == GLFW_PRESS) {
        latch.presses.escape += key == GLFW_KEY_ESCAPE ? 1 : 0;
        latch.presses.f1 += key == GLFW_KEY_F1 ? 1 : 0;
    }
    if (latch.previous) {
        latch.previous(w, key, scancode, action, mods);
    }
}

}  // namespace

bool imgui_glfw_init(void* glfw_window, bool latch_keys) {
    GLFWwindow* w = static_cast<GLFWwindow*>(glfw_window);
    if (latch_keys) {
        latch = {w, glfwSetKeyCallback(w, latch_key), {}};
    }
    if (!ImGui_ImplGlfw_InitForOpenGL(w, true)) {
        if (latch.window) {
            glfwSetKeyCallback(latch.window, latch.previous);
            latch = {};
        }
        return false;
    }
    return true;
}

void imgui_glfw_shutdown() {
    ImGui_ImplGlfw_Shutdown();  // puts back the callback it chained to (the latch, if any)
    if (latch.window) {
        glfwSetKeyCallback(latch.window, latch.previous);
        latch = {};
    }
}

KeyPresses imgui_glfw_take_key_presses() {
    const KeyPresses p = latch.presses;
    latch.presses = {};
    return p;
}

void imgui_glfw_new_frame() {
    ImGui_ImplGlfw_NewFrame();
}

bool imgui_gl_init() {
    return ImGui_ImplOpenGL2_Init();
}

void imgui_gl_shutdown() {
    ImGui_ImplOpenGL2_Shutdown();
}

void imgui_gl_new_frame() {
    ImGui_ImplOpenGL2_NewFrame();
}

void imgui_gl_render(ImDrawData* data, int framebuffer_width, int framebuffer_height) {
    // The renderer leaves texture unit 0 active and no program bound (tiers.cpp); the backend
    // saves and restores the rest of the fixed-function state it touches.
    glViewport(0, 0, framebuffer_width, framebuffer_height);
    ImGui_ImplOpenGL2_RenderDrawData(data);
}

}  // namespace tangent::detail
