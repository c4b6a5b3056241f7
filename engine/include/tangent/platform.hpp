#pragma once
// GL contexts for hosts that do not bring their own (tools, tests, the demo), and the capability
// probe. A host that owns its window and context only needs probe_capabilities(). No GL, EGL or
// GLFW header leaks from here.
#include <tangent/capabilities.hpp>
#include <tangent/image.hpp>
#include <tangent/result.hpp>

#include <memory>
#include <string>
#include <vector>

// GLFW's window type, declared only: hosts that bring GLFW pass theirs; no GLFW header here.
struct GLFWwindow;

namespace tangent {

struct HeadlessDesc {
    int width = 256;
    int height = 256;
    bool debug = true;  // ask for a debug context so KHR_debug reports errors
    GlProfile profile = GlProfile::Compatibility;
    GlVersion core_version{3, 3};  // the version asked for with GlProfile::Core (>= 3.2)
    // The renderer never uses stencil. With a stencil buffer, the depth-only clear it does is a
    // read-modify-write of every pixel on software drivers (llvmpipe packs Z24S8): 1.2-1.5 ms a
    // frame at 1280x720 here. Ask for 8 when the host draws with stencil itself (and render with
    // FrameClear::All where the frame's stencil is the renderer's to clear).
    int stencil_bits = 0;
    // An sRGB-capable default framebuffer (EGL_KHR_gl_colorspace), so that a frame with sRGB
    // output (FrameDesc::output) is encoded by GL, its passes blended in linear light; a frame with
    // linear output is written as it is either way. Without the extension: a linear one (Mesa's
    // are sRGB-capable either way).
    bool srgb_capable = true;
};

// An offscreen desktop-GL context through EGL (Mesa's surfaceless platform, a pbuffer as the
// default framebuffer), compatibility or core profile. Current on the creating thread after
// create().
class HeadlessContext {
  public:
    static Result<std::unique_ptr<HeadlessContext>> create(const HeadlessDesc& desc = {});
    ~HeadlessContext();
    HeadlessContext(const HeadlessContext&) = delete;
    HeadlessContext& operator=(const HeadlessContext&) = delete;

    void make_current();
    // Waits for all submitted GL work (glFinish): what a swap would wait for, for frame timing.
    void finish();
    int width() const;
    int height() const;
    // The default framebuffer as RGBA8, top row first, alpha forced to 255 (the dot3 tier uses
    // destination alpha as scratch). Waits for rendering to finish.
    Image8 read_pixels() const;

  private:
    struct Impl;
    explicit HeadlessContext(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

struct WindowDesc {
    int width = 1280;
    int height = 720;
    std::string title = "Tangent";
    bool visible = true;
    bool vsync = false;
    GlProfile profile = GlProfile::Compatibility;
    GlVersion core_version{3, 3};  // with GlProfile::Core (>= 3.2)
    int stencil_bits = 0;          // as HeadlessDesc::stencil_bits: 8 when the host draws with it
    bool srgb_capable = true;      // as HeadlessDesc::srgb_capable (GLFW_SRGB_CAPABLE)
};

// A GLFW window with a compatibility- or core-profile context, current after create().
class Window {
  public:
    static Result<std::unique_ptr<Window>> create(const WindowDesc& desc = {});
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    bool should_close() const;
    void request_close();
    void swap_buffers();
    void poll_events();
    int framebuffer_width() const;
    int framebuffer_height() const;
    Image8 read_pixels() const;         // back buffer, before swap_buffers()
    GLFWwindow* native_handle() const;  // for the ImGui backend or the host's own GLFW calls

  private:
    struct Impl;
    explicit Window(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

// True when a window can be opened (an X display is reachable).
bool display_available();

// The current draw framebuffer's bottom-left `width` x `height` pixels as RGBA8, top row first,
// alpha forced to 255. Waits for rendering to finish (glFinish). For hosts and the panel's
// accuracy tab; the contexts above have read_pixels().
Image8 read_framebuffer(int width, int height);

// Reads the current context's strings and limits once into a Capabilities (the supported set).
// Uses glGetStringi on GL >= 3.0, GL_EXTENSIONS before. Precondition: a context is current.
Capabilities probe_capabilities();

// Routes KHR_debug messages (where the extension is listed in `caps`) into the queue that
// drain_gl_errors() empties; without KHR_debug only glGetError is used. A callback the host had
// installed is never replaced: Tangent's chains to it (glGetPointerv(GL_DEBUG_CALLBACK_FUNCTION)
// and its user parameter), so the host receives every message it received before, in order.
// Turns GL_DEBUG_OUTPUT and GL_DEBUG_OUTPUT_SYNCHRONOUS on. Calling it twice changes nothing.
void enable_gl_debug_output(const Capabilities& caps);
// Puts the host's callback back (if Tangent's is still the one installed).
void disable_gl_debug_output(const Capabilities& caps);
// Every GL error since the last call: high-severity/error KHR_debug messages, then (with
// `read_gl_error`) glGetError codes. glGetError is the context's one error queue: reading it
// takes codes the host's own calls raised too. Hosts that check glGetError themselves pass false
// and read Tangent's KHR_debug messages only.
std::vector<std::string> drain_gl_errors(bool read_gl_error = true);

}  // namespace tangent
