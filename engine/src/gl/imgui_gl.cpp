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

bool imgui_glfw_init(void* glfw_window) {
    return ImGui_ImplGlfw_InitForOpenGL(static_cast<GLFWwindow*>(glfw_window), true);
}

void imgui_glfw_shutdown() {
    ImGui_ImplGlfw_Shutdown();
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
