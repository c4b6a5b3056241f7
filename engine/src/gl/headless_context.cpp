#include <tangent/platform.hpp>

#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <cstdio>

namespace tangent {

struct HeadlessContext::Impl {
    EGLDisplay display = EGL_NO_DISPLAY;
    EGLContext context = EGL_NO_CONTEXT;
    EGLSurface surface = EGL_NO_SURFACE;
    int width = 0;
    int height = 0;
};

namespace {

std::string egl_error(const char* what) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s failed (EGL error 0x%04x)", what,
                  static_cast<unsigned>(eglGetError()));
    return buf;
}

// Surfaceless first (no GPU, no display needed); the default display as a fallback for drivers
// without EGL_MESA_platform_surfaceless.
EGLDisplay open_display() {
    const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    const ExtensionSet egl = ExtensionSet::from_string(client ? client : "");
    if (egl.has("EGL_MESA_platform_surfaceless") && egl.has("EGL_EXT_platform_base")) {
        EGLDisplay d =
            eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        if (d != EGL_NO_DISPLAY) {
            return d;
        }
    }
    return eglGetDisplay(EGL_DEFAULT_DISPLAY);
}

}  // namespace

HeadlessContext::HeadlessContext(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

HeadlessContext::~HeadlessContext() {
    if (impl_->display != EGL_NO_DISPLAY) {
        eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (impl_->surface != EGL_NO_SURFACE) {
            eglDestroySurface(impl_->display, impl_->surface);
        }
        if (impl_->context != EGL_NO_CONTEXT) {
            eglDestroyContext(impl_->display, impl_->context);
        }
        eglTerminate(impl_->display);
    }
}

Result<std::unique_ptr<HeadlessContext>> HeadlessContext::create(const HeadlessDesc& desc) {
    if (desc.width < 1 || desc.height < 1 || desc.width > 16384 || desc.height > 16384) {
        return Error{"headless context: size " + std::to_string(desc.width) + "x" +
                     std::to_string(desc.height) + " is out of range (1..16384)"};
    }
    if (desc.stencil_bits < 0 || desc.stencil_bits > 8) {
        return Error{"headless context: stencil_bits " + std::to_string(desc.stencil_bits) +
                     " is out of range (0..8)"};
    }
    auto impl = std::make_unique<Impl>();
    // The context owns the display from here on, so every early return cleans up.
    std::unique_ptr<HeadlessContext> ctx(new HeadlessContext(std::move(impl)));
    Impl& s = *ctx->impl_;
    s.width = desc.width;
    s.height = desc.height;
    s.display = open_display();
    if (s.display == EGL_NO_DISPLAY) {
        return Error{egl_error("eglGetDisplay")};
    }
    EGLint major = 0, minor = 0;
    if (!eglInitialize(s.display, &major, &minor)) {
        s.display = EGL_NO_DISPLAY;
        return Error{egl_error("eglInitialize")};
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
        return Error{egl_error("eglBindAPI(EGL_OPENGL_API)")};
    }
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE,
                                     EGL_PBUFFER_BIT,
                                     EGL_RENDERABLE_TYPE,
                                     EGL_OPENGL_BIT,
                                     EGL_RED_SIZE,
                                     8,
                                     EGL_GREEN_SIZE,
                                     8,
                                     EGL_BLUE_SIZE,
                                     8,
                                     EGL_ALPHA_SIZE,
                                     8,
                                     EGL_DEPTH_SIZE,
                                     24,
                                     EGL_STENCIL_SIZE,
                                     desc.stencil_bits,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint count = 0;
    if (!eglChooseConfig(s.display, config_attribs, &config, 1, &count) || count < 1) {
        return Error{
            "headless context: no EGL config with an RGBA8 pbuffer, depth 24 and desktop "
            "OpenGL"};
    }
    const char* display_extensions = eglQueryString(s.display, EGL_EXTENSIONS);
    const bool colorspace =
        desc.srgb_capable && ExtensionSet::from_string(display_extensions ? display_extensions : "")
                                 .has("EGL_KHR_gl_colorspace");
    const EGLint pbuffer_attribs[] = {EGL_WIDTH,
                                      desc.width,
                                      EGL_HEIGHT,
                                      desc.height,
                                      colorspace ? EGL_GL_COLORSPACE_KHR : EGL_NONE,
                                      EGL_GL_COLORSPACE_SRGB_KHR,
                                      EGL_NONE};
    s.surface = eglCreatePbufferSurface(s.display, config, pbuffer_attribs);
    if (s.surface == EGL_NO_SURFACE) {
        return Error{egl_error("eglCreatePbufferSurface")};
    }
    // Compatibility profile by default: the dot3 and gouraud tiers are fixed-function GL.
    const bool core = desc.profile == GlProfile::Core;
    if (core && desc.core_version < GlVersion{3, 2}) {
        return Error{"headless context: a core profile needs GL 3.2 or later, " +
                     desc.core_version.str() + " asked for"};
    }
    const EGLint ctx_attribs[] = {
        EGL_CONTEXT_OPENGL_PROFILE_MASK,
        core ? EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT : EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT,
        EGL_CONTEXT_MAJOR_VERSION,
        core ? desc.core_version.major : 1,
        EGL_CONTEXT_MINOR_VERSION,
        core ? desc.core_version.minor : 0,
        EGL_CONTEXT_OPENGL_DEBUG,
        desc.debug ? EGL_TRUE : EGL_FALSE,
        EGL_NONE};
    s.context = eglCreateContext(s.display, config, EGL_NO_CONTEXT, ctx_attribs);
    if (s.context == EGL_NO_CONTEXT) {
        return Error{egl_error(core ? "eglCreateContext (desktop GL, core profile)"
                                    : "eglCreateContext (desktop GL, compatibility profile)")};
    }
    if (!eglMakeCurrent(s.display, s.surface, s.surface, s.context)) {
        return Error{egl_error("eglMakeCurrent")};
    }
    glViewport(0, 0, desc.width, desc.height);
    return ctx;
}

void HeadlessContext::make_current() {
    eglMakeCurrent(impl_->display, impl_->surface, impl_->surface, impl_->context);
}

void HeadlessContext::finish() {
    glFinish();
}

int HeadlessContext::width() const {
    return impl_->width;
}
int HeadlessContext::height() const {
    return impl_->height;
}

Image8 HeadlessContext::read_pixels() const {
    return read_framebuffer(impl_->width, impl_->height);
}

}  // namespace tangent
