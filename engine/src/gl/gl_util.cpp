// The capability probe, GL error reporting and framebuffer read-back.
#include <tangent/platform.hpp>

#include <epoxy/gl.h>

#include <algorithm>
#include <cstdio>
#include <mutex>

namespace tangent {
namespace {

std::string gl_string(GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? reinterpret_cast<const char*>(s) : "";
}

std::mutex g_debug_mutex;
std::vector<std::string> g_debug_messages;
// The callback that was installed before ours (the host's) and its user parameter: every message
// is handed on to it, so the host's logger keeps receiving what it received before.
GLDEBUGPROC g_host_callback = nullptr;
const void* g_host_user = nullptr;

void GLAPIENTRY on_debug_message(GLenum source, GLenum type, GLuint id, GLenum severity,
                                 GLsizei length, const GLchar* message, const void* user) {
    if (g_host_callback) {
        g_host_callback(source, type, id, severity, length, message, g_host_user);
    }
    (void)user;
    if (type != GL_DEBUG_TYPE_ERROR && severity != GL_DEBUG_SEVERITY_HIGH) {
        return;  // performance hints and notifications are not errors
    }
    std::lock_guard lock(g_debug_mutex);
    if (g_debug_messages.size() < 256) {
        g_debug_messages.push_back("KHR_debug " + std::to_string(id) + ": " +
                                   std::string(message, static_cast<std::size_t>(length)));
    }
}

const char* gl_error_name(GLenum e) {
    switch (e) {
        case GL_INVALID_ENUM:
            return "GL_INVALID_ENUM";
        case GL_INVALID_VALUE:
            return "GL_INVALID_VALUE";
        case GL_INVALID_OPERATION:
            return "GL_INVALID_OPERATION";
        case GL_STACK_OVERFLOW:
            return "GL_STACK_OVERFLOW";
        case GL_STACK_UNDERFLOW:
            return "GL_STACK_UNDERFLOW";
        case GL_OUT_OF_MEMORY:
            return "GL_OUT_OF_MEMORY";
        case GL_INVALID_FRAMEBUFFER_OPERATION:
            return "GL_INVALID_FRAMEBUFFER_OPERATION";
        default:
            return "GL error";
    }
}

bool core_profile_context(GlVersion v, const ExtensionSet& extensions) {
    if (v >= GlVersion{3, 2}) {
        GLint profile = 0;
        glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
        return (profile & GL_CONTEXT_CORE_PROFILE_BIT) != 0;
    }
    return v == GlVersion{3, 1} && !extensions.has("GL_ARB_compatibility");
}

int compat_alpha_bits() {
    GLint alpha = 0;
    glGetIntegerv(GL_ALPHA_BITS, &alpha);
    return alpha;
}

// GL_ALPHA_BITS is gone from core profiles; the default framebuffer's back buffer says it there.
int default_framebuffer_alpha_bits() {
    GLint fbo = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &fbo);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    GLint alpha = 0;
    glGetFramebufferAttachmentParameteriv(GL_DRAW_FRAMEBUFFER, GL_BACK_LEFT,
                                          GL_FRAMEBUFFER_ATTACHMENT_ALPHA_SIZE, &alpha);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(fbo));
    while (glGetError() != GL_NO_ERROR) {
        // A pbuffer without a back buffer reports GL_INVALID_ENUM here; alpha stays unknown (0).
    }
    return alpha;
}

}  // namespace

Capabilities probe_capabilities() {
    const std::string version = gl_string(GL_VERSION);
    const GlVersion v = parse_gl_version(version).value_or(GlVersion{});
    ExtensionSet extensions;
    if (v >= GlVersion{3, 0}) {
        GLint n = 0;
        glGetIntegerv(GL_NUM_EXTENSIONS, &n);
        std::vector<std::string> names;
        names.reserve(static_cast<std::size_t>(n));
        for (GLint i = 0; i < n; ++i) {
            const GLubyte* s = glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i));
            if (s) {
                names.emplace_back(reinterpret_cast<const char*>(s));
            }
        }
        extensions = ExtensionSet::from_list(std::move(names));
    } else {
        extensions = ExtensionSet::from_string(gl_string(GL_EXTENSIONS));
    }
    // GL_SHADING_LANGUAGE_VERSION is an invalid enum before GL 2.0 without the ARB language ext.
    std::string glsl;
    if (v >= GlVersion{2, 0} || extensions.has("GL_ARB_shading_language_100")) {
        glsl = gl_string(GL_SHADING_LANGUAGE_VERSION);
    }
    const bool core = core_profile_context(v, extensions);
    // Core contexts have no fixed-function units: their limit is the shaders' image units.
    GLint units = 1;
    if (core) {
        glGetIntegerv(GL_MAX_TEXTURE_IMAGE_UNITS, &units);
    } else if (v >= GlVersion{1, 3} || extensions.has("GL_ARB_multitexture")) {
        glGetIntegerv(GL_MAX_TEXTURE_UNITS, &units);
    }
    Capabilities caps = capabilities_from_strings(gl_string(GL_VENDOR), gl_string(GL_RENDERER),
                                                  version, glsl, extensions, units);
    caps.core_profile = core;
    caps.alpha_bits = core ? default_framebuffer_alpha_bits() : compat_alpha_bits();
    return caps;
}

void enable_gl_debug_output(const Capabilities& caps) {
    if (!caps.extensions.has("GL_KHR_debug")) {
        return;
    }
    GLvoid* fn = nullptr;
    GLvoid* user = nullptr;
    glGetPointerv(GL_DEBUG_CALLBACK_FUNCTION, &fn);
    glGetPointerv(GL_DEBUG_CALLBACK_USER_PARAM, &user);
    if (reinterpret_cast<GLDEBUGPROC>(fn) == on_debug_message) {
        return;  // already ours (called twice); the host's stays chained
    }
    {
        std::lock_guard lock(g_debug_mutex);
        g_host_callback = reinterpret_cast<GLDEBUGPROC>(fn);
        g_host_user = user;
    }
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
    glDebugMessageCallback(on_debug_message, nullptr);
}

void disable_gl_debug_output(const Capabilities& caps) {
    if (!caps.extensions.has("GL_KHR_debug")) {
        return;
    }
    GLvoid* fn = nullptr;
    glGetPointerv(GL_DEBUG_CALLBACK_FUNCTION, &fn);
    if (reinterpret_cast<GLDEBUGPROC>(fn) != on_debug_message) {
        return;  // not ours: someone installed theirs since
    }
    std::lock_guard lock(g_debug_mutex);
    glDebugMessageCallback(g_host_callback, g_host_user);
    g_host_callback = nullptr;
    g_host_user = nullptr;
}

std::vector<std::string> drain_gl_errors(bool read_gl_error) {
    std::vector<std::string> out;
    {
        std::lock_guard lock(g_debug_mutex);
        out.swap(g_debug_messages);
    }
    for (int i = 0; read_gl_error && i < 32;
         ++i) {  // bounded: a lost context can return errors forever
        const GLenum e = glGetError();
        if (e == GL_NO_ERROR) {
            break;
        }
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s (0x%04x)", gl_error_name(e), e);
        out.emplace_back(buf);
    }
    return out;
}

Image8 read_framebuffer(int width, int height) {
    Image8 img;
    img.width = width;
    img.height = height;
    img.channels = 4;
    img.pixels.resize(std::size_t(width) * height * 4);
    glFinish();
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    std::vector<std::uint8_t> rows(img.pixels.size());
    glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
    // GL's origin is bottom-left; images are stored top row first.
    const std::size_t stride = std::size_t(width) * 4;
    for (int y = 0; y < height; ++y) {
        std::copy_n(rows.data() + std::size_t(height - 1 - y) * stride, stride,
                    img.pixels.data() + std::size_t(y) * stride);
    }
    // Destination alpha is the dot3 tier's scratch (N.L, (N.H)^m): pictures are opaque.
    for (std::size_t i = 3; i < img.pixels.size(); i += 4) {
        img.pixels[i] = 255;
    }
    return img;
}

}  // namespace tangent
