#include <tangent/platform.hpp>

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdlib>
#include <string>

namespace tangent {

namespace {
std::string g_glfw_error;
void on_glfw_error(int code, const char* description) {
    g_glfw_error = "GLFW error " + std::to_string(code) + ": " + (description ? description : "");
}
}  // namespace

struct Window::Impl {
    GLFWwindow* window = nullptr;
};

Window::Window(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Window::~Window() {
    if (impl_->window) {
        glfwDestroyWindow(impl_->window);
    }
    glfwTerminate();
}

bool display_available() {
    const char* d = std::getenv("DISPLAY");
    const char* w = std::getenv("WAYLAND_DISPLAY");
    return (d && *d) || (w && *w);
}

Result<std::unique_ptr<Window>> Window::create(const WindowDesc& desc) {
    if (desc.stencil_bits < 0 || desc.stencil_bits > 8) {
        return Error{"window: stencil_bits " + std::to_string(desc.stencil_bits) +
                     " is out of range (0..8)"};
    }
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit()) {
        return Error{"window: glfwInit failed: " + g_glfw_error};
    }
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
    if (desc.profile == GlProfile::Core) {
        if (desc.core_version < GlVersion{3, 2}) {
            glfwTerminate();
            return Error{"window: a core profile needs GL 3.2 or later, " +
                         desc.core_version.str() + " asked for"};
        }
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, desc.core_version.major);
        glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, desc.core_version.minor);
        glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    } else {
        glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_ANY_PROFILE);  // legacy/compatibility
    }
    glfwWindowHint(GLFW_VISIBLE, desc.visible ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_DEPTH_BITS, 24);
    glfwWindowHint(GLFW_STENCIL_BITS, desc.stencil_bits);
    glfwWindowHint(GLFW_SRGB_CAPABLE, desc.srgb_capable ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, GLFW_TRUE);
    GLFWwindow* w = glfwCreateWindow(desc.width, desc.height, desc.title.c_str(), nullptr, nullptr);
    if (!w) {
        std::string msg = "window: glfwCreateWindow failed: " + g_glfw_error;
        glfwTerminate();
        return Error{msg};
    }
    glfwMakeContextCurrent(w);
    glfwSwapInterval(desc.vsync ? 1 : 0);
    auto impl = std::make_unique<Impl>();
    impl->window = w;
    return std::unique_ptr<Window>(new Window(std::move(impl)));
}

bool Window::should_close() const {
    return glfwWindowShouldClose(impl_->window) != 0;
}
void Window::request_close() {
    glfwSetWindowShouldClose(impl_->window, GLFW_TRUE);
}
void Window::swap_buffers() {
    glfwSwapBuffers(impl_->window);
}
void Window::poll_events() {
    glfwPollEvents();
}
int Window::framebuffer_width() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(impl_->window, &w, &h);
    return w;
}
int Window::framebuffer_height() const {
    int w = 0, h = 0;
    glfwGetFramebufferSize(impl_->window, &w, &h);
    return h;
}
Image8 Window::read_pixels() const {
    glReadBuffer(GL_BACK);
    return read_framebuffer(framebuffer_width(), framebuffer_height());
}
GLFWwindow* Window::native_handle() const {
    return impl_->window;
}

}  // namespace tangent
