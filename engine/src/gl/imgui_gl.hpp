#pragma once
// The panel's drawing: Dear ImGui's OpenGL2 backend (GL 1.1 fixed function and client arrays, so
// it draws on every tier). Lives in src/gl with the rest of the GL calls; src/ui builds widgets.
struct ImDrawData;

namespace tangent::detail {

bool imgui_gl_init();
void imgui_gl_shutdown();
void imgui_gl_new_frame();
// Draws over the frame the renderer left; the viewport covers the display.
void imgui_gl_render(ImDrawData* data, int framebuffer_width, int framebuffer_height);

}  // namespace tangent::detail
