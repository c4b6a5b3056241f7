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

// Input from a GLFWwindow (its callbacks installed, chaining any the host set). With `latch_keys`
// the Escape and F1 presses are also counted as GLFW delivers them (workaround
// "imgui-186-lost-key-press", engine/src/gl/imgui_gl.cpp).
bool imgui_glfw_init(void* glfw_window, bool latch_keys);
void imgui_glfw_shutdown();
void imgui_glfw_new_frame();
// Escape and F1 presses counted since the last call (zero without the latch).
struct KeyPresses {
    int escape = 0;
    int f1 = 0;
};
KeyPresses imgui_glfw_take_key_presses();

// An RGBA8 texture for ImGui::Image (created when `texture` is 0, else replaced); its id.
unsigned imgui_texture(unsigned texture, int width, int height, const unsigned char* rgba);
void imgui_texture_delete(unsigned texture);

bool imgui_gl_init();
void imgui_gl_shutdown();
void imgui_gl_new_frame();
// Draws over the frame the renderer left; the viewport covers the display.
void imgui_gl_render(ImDrawData* data, int framebuffer_width, int framebuffer_height);

}  // namespace tangent::detail
