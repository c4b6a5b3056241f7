#pragma once
// The panel's platform side: Dear ImGui's OpenGL2 backend (GL 1.1 fixed function and client
// arrays, so it draws on every tier) and its GLFW backend (window input). Lives in src/gl with the
// rest of the GL/GLFW code; src/ui builds widgets.
struct ImDrawData;

namespace tangent::detail {

// GLFW key codes, as ImGui's GLFW backend indexes io.KeysDown (checked against GLFW's header in
// imgui_gl.cpp).
inline constexpr int kGlfwKeyEscape = 256;
inline constexpr int kGlfwKeyF1 = 290;

// Input from a GLFWwindow (its callbacks installed, chaining any the host set).
bool imgui_glfw_init(void* glfw_window);
void imgui_glfw_shutdown();
void imgui_glfw_new_frame();

bool imgui_gl_init();
void imgui_gl_shutdown();
void imgui_gl_new_frame();
// Draws over the frame the renderer left; the viewport covers the display.
void imgui_gl_render(ImDrawData* data, int framebuffer_width, int framebuffer_height);

}  // namespace tangent::detail
