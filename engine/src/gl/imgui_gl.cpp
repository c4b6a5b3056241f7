#include "gl/imgui_gl.hpp"

#include <backends/imgui_impl_opengl2.h>
#include <epoxy/gl.h>
#include <imgui.h>

namespace tangent::detail {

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
