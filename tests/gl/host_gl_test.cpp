// The host's contract (DESIGN §13): Tangent as a guest in a host's context. Core profiles run
// perpixel on buffers and say why the fixed-function tiers are unavailable.
#include "budgets.hpp"
#include "headless_gl.hpp"

#include <tangent/environment.hpp>
#include <tangent/platform.hpp>
#include <tangent/three_spheres_draw.hpp>

#include <epoxy/gl.h>
#include <gtest/gtest.h>

#include <cmath>

#include <memory>

using tangent::Tier;

namespace {

constexpr int kW = 320, kH = 180;

// A 320x180 context of the given profile.
struct Gl : testutil::HeadlessGl {
    explicit Gl(tangent::GlProfile profile) : HeadlessGl(desc(profile)) {}
    static tangent::HeadlessDesc desc(tangent::GlProfile profile) {
        tangent::HeadlessDesc d{kW, kH, true};
        d.profile = profile;
        return d;
    }
};

using testutil::sphere_error;

}  // namespace

TEST(CoreProfileGLTest, PerpixelDrawsThePaperSceneOnBuffersWithinItsBudget) {
    Gl gl(tangent::GlProfile::Core);
    ASSERT_TRUE(gl.ctx);
    EXPECT_TRUE(gl.caps.core_profile) << gl.caps.version_string;
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    auto r = gl.renderer();
    const auto draw = tangent::add_three_spheres(*r, scene);
    for (auto h : draw.materials) {
        ASSERT_EQ(r->material_tier(h)->tier, Tier::PerPixel) << r->material_tier(h)->reason;
    }
    const tangent::FrameStats& st = r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
    EXPECT_EQ(st.passes, 3);
    const tangent::Image8 img = gl.ctx->read_pixels();
    const std::vector<std::string> errors = tangent::drain_gl_errors();
    EXPECT_TRUE(errors.empty()) << errors.front();
    const tangent::Image8 ref = tangent::render_reference(scene, kW, kH);
    for (int i = 0; i < 3; ++i) {
        EXPECT_LT(sphere_error(scene, img, ref, i),
                  budgets::for_material("perpixel", scene.spheres[i].name, 4))
            << scene.spheres[i].name;
    }
    EXPECT_EQ(r->live_gl_objects().vertex_arrays, 1);
    EXPECT_EQ(r->live_gl_objects().buffers, 2);
}

TEST(CoreProfileGLTest, FixedFunctionTiersAreUnavailableWithTheReasonAndNothingErrs) {
    Gl gl(tangent::GlProfile::Core);
    ASSERT_TRUE(gl.ctx);
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    for (const Tier forced : {Tier::Dot3, Tier::Gouraud}) {
        tangent::CapabilityMask m;
        m.technique = forced;
        auto r = gl.renderer(m);
        const auto draw = tangent::add_three_spheres(*r, scene);
        for (auto h : draw.materials) {
            const tangent::TierChoice* c = r->material_tier(h);
            EXPECT_FALSE(c->available);
            EXPECT_NE(c->reason.find("core profile: no fixed-function pipeline"), std::string::npos)
                << c->reason;
            EXPECT_NE(c->reason.find("not drawn"), std::string::npos) << c->reason;
        }
        const tangent::FrameStats& st = r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
        EXPECT_EQ(st.passes, 0);
        const std::vector<std::string> errors = tangent::drain_gl_errors();
        EXPECT_TRUE(errors.empty()) << errors.front();
    }
    // Without GLSL nothing is left on a core profile: the reason names both missing pipelines.
    tangent::CapabilityMask no_glsl;
    no_glsl.max_gl_version = tangent::GlVersion{1, 5};
    no_glsl.disabled_extensions = {"GL_ARB_shader_objects"};
    auto r = gl.renderer(no_glsl);
    const auto draw = tangent::add_three_spheres(*r, scene);
    const std::string& reason = r->material_tier(draw.materials[0])->reason;
    EXPECT_NE(reason.find("perpixel unavailable (no GLSL"), std::string::npos) << reason;
    EXPECT_NE(reason.find("dot3 unavailable (core profile"), std::string::npos) << reason;
    r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

TEST(CoreProfileGLTest, CoreAndCompatibilityPerpixelImagesAgree) {
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    tangent::Image8 images[2];
    for (const auto profile : {tangent::GlProfile::Compatibility, tangent::GlProfile::Core}) {
        Gl gl(profile);
        ASSERT_TRUE(gl.ctx);
        EXPECT_EQ(gl.caps.core_profile, profile == tangent::GlProfile::Core);
        tangent::CapabilityMask m;
        m.technique = Tier::PerPixel;
        auto r = gl.renderer(m);
        const auto draw = tangent::add_three_spheres(*r, scene);
        r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
        images[int(profile)] = gl.ctx->read_pixels();
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
    }
    // Same shader body, same maths: only the matrix product's rounding differs (the host's
    // MVP in double on the CPU against gl_ModelViewProjectionMatrix).
    EXPECT_LT(tangent::compare_images(images[0], images[1], 0.1).rmse, 0.005);
}

namespace {

// A host's GL objects and state, set before render() and read back after it.
struct HostGl {
    GLuint vbo = 0, vao = 0, program = 0;
    GLuint textures[3] = {};
    bool core = false;

    explicit HostGl(bool core_profile) : core(core_profile) {
        glGenBuffers(1, &vbo);
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        const float junk[64] = {};
        glBufferData(GL_ARRAY_BUFFER, sizeof junk, junk, GL_STATIC_DRAW);
        glGenVertexArrays(1, &vao);
        glGenTextures(3, textures);
        program = make_program();
    }
    ~HostGl() {
        glDeleteBuffers(1, &vbo);
        glDeleteVertexArrays(1, &vao);
        glDeleteTextures(3, textures);
        glDeleteProgram(program);
    }
    GLuint make_program() const {
        const char* vs = core ? "#version 150\nin vec4 p; void main() { gl_Position = p; }\n"
                              : "#version 110\nvoid main() { gl_Position = gl_Vertex; }\n";
        const char* fs = core ? "#version 150\nout vec4 c; void main() { c = vec4(1.0); }\n"
                              : "#version 110\nvoid main() { gl_FragColor = vec4(1.0); }\n";
        const GLuint p = glCreateProgram();
        for (auto [type, src] : {std::pair{GL_VERTEX_SHADER, vs}, {GL_FRAGMENT_SHADER, fs}}) {
            const GLuint sh = glCreateShader(type);
            glShaderSource(sh, 1, &src, nullptr);
            glCompileShader(sh);
            glAttachShader(p, sh);
            glDeleteShader(sh);
        }
        glLinkProgram(p);
        return p;
    }
    // Everything a host might have set; render() must put each of these back.
    void set() const {
        glBindVertexArray(vao);
        glBindBuffer(GL_ARRAY_BUFFER, vbo);
        glUseProgram(program);
        for (int u = 0; u < 3; ++u) {
            glActiveTexture(GLenum(GL_TEXTURE0 + u));
            glBindTexture(GL_TEXTURE_2D, textures[u]);
        }
        glActiveTexture(GL_TEXTURE2);
        glEnable(GL_BLEND);
        glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE, GL_ZERO, GL_ONE_MINUS_SRC_ALPHA);
        glDepthFunc(GL_LEQUAL);
        glDepthMask(GL_FALSE);
        glDisable(GL_DEPTH_TEST);
        glEnable(GL_CULL_FACE);
        glCullFace(GL_FRONT);
        glFrontFace(GL_CW);
        glColorMask(GL_TRUE, GL_FALSE, GL_TRUE, GL_FALSE);
        glViewport(7, 9, 100, 50);
        glEnable(GL_SCISSOR_TEST);
        glScissor(3, 4, 200, 100);
        glClearColor(0.25f, 0.5f, 0.75f, 0.5f);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
        glEnable(GL_FRAMEBUFFER_SRGB);  // a linear frame switches it off while it draws
        if (!core) {
            glActiveTexture(GL_TEXTURE0);  // texgen on unit 0, where the reflection pass sets it
            glEnable(GL_TEXTURE_GEN_S);
            glTexGeni(GL_S, GL_TEXTURE_GEN_MODE, GL_SPHERE_MAP);
            glTexGeni(GL_T, GL_TEXTURE_GEN_MODE, GL_OBJECT_LINEAR);
            glActiveTexture(GL_TEXTURE2);
            glEnable(GL_LIGHTING);
            glEnable(GL_TEXTURE_2D);  // on unit 2
            glMatrixMode(GL_PROJECTION);
            glLoadIdentity();
            glScalef(2.0f, 3.0f, 4.0f);
            glMatrixMode(GL_TEXTURE);  // unit 2's: the tiers load texture transforms there
            glLoadIdentity();
            glScalef(5.0f, 6.0f, 7.0f);
        }
    }
    static GLint get(GLenum name) {
        GLint v = 0;
        glGetIntegerv(name, &v);
        return v;
    }
    // What differs from set(), one line each.
    std::vector<std::string> differences() const {
        std::vector<std::string> out;
        auto expect = [&](const char* what, long long got, long long want) {
            if (got != want) {
                out.push_back(std::string(what) + ": " + std::to_string(got) +
                              " != " + std::to_string(want));
            }
        };
        expect("vertex array", get(GL_VERTEX_ARRAY_BINDING), vao);
        expect("array buffer", get(GL_ARRAY_BUFFER_BINDING), vbo);
        expect("program", get(GL_CURRENT_PROGRAM), program);
        expect("active texture", get(GL_ACTIVE_TEXTURE), GL_TEXTURE2);
        for (int u = 0; u < 3; ++u) {
            glActiveTexture(GLenum(GL_TEXTURE0 + u));
            expect("texture binding", get(GL_TEXTURE_BINDING_2D), textures[u]);
        }
        glActiveTexture(GL_TEXTURE2);
        expect("blend", glIsEnabled(GL_BLEND), GL_TRUE);
        expect("blend src rgb", get(GL_BLEND_SRC_RGB), GL_SRC_ALPHA);
        expect("blend dst rgb", get(GL_BLEND_DST_RGB), GL_ONE);
        expect("blend src alpha", get(GL_BLEND_SRC_ALPHA), GL_ZERO);
        expect("blend dst alpha", get(GL_BLEND_DST_ALPHA), GL_ONE_MINUS_SRC_ALPHA);
        expect("depth func", get(GL_DEPTH_FUNC), GL_LEQUAL);
        expect("depth mask", get(GL_DEPTH_WRITEMASK), GL_FALSE);
        expect("depth test", glIsEnabled(GL_DEPTH_TEST), GL_FALSE);
        expect("cull face", glIsEnabled(GL_CULL_FACE), GL_TRUE);
        expect("cull face mode", get(GL_CULL_FACE_MODE), GL_FRONT);
        expect("front face", get(GL_FRONT_FACE), GL_CW);
        GLboolean mask[4] = {};
        glGetBooleanv(GL_COLOR_WRITEMASK, mask);
        expect("colour mask", mask[0] * 8 + mask[1] * 4 + mask[2] * 2 + mask[3], 8 + 2);
        GLint rect[4] = {};
        glGetIntegerv(GL_VIEWPORT, rect);
        expect("viewport", rect[0] * 1000 + rect[1] + rect[2] * 100000 + rect[3] * 10000000ll,
               7 * 1000 + 9 + 100 * 100000 + 50 * 10000000ll);
        glGetIntegerv(GL_SCISSOR_BOX, rect);
        expect("scissor box", rect[0] + rect[1] * 10 + rect[2] * 100 + rect[3] * 100000,
               3 + 40 + 20000 + 10000000);
        expect("scissor test", glIsEnabled(GL_SCISSOR_TEST), GL_TRUE);
        GLfloat clear[4] = {};
        glGetFloatv(GL_COLOR_CLEAR_VALUE, clear);
        expect("clear colour x4", std::lround(clear[0] * 4 + clear[1] * 40 + clear[3] * 400),
               1 + 20 + 200);
        expect("unpack alignment", get(GL_UNPACK_ALIGNMENT), 2);
        expect("framebuffer sRGB", glIsEnabled(GL_FRAMEBUFFER_SRGB), GL_TRUE);
        if (!core) {
            glActiveTexture(GL_TEXTURE0);
            expect("texgen s on unit 0", glIsEnabled(GL_TEXTURE_GEN_S), GL_TRUE);
            expect("texgen t on unit 0", glIsEnabled(GL_TEXTURE_GEN_T), GL_FALSE);
            GLint mode = 0;
            glGetTexGeniv(GL_S, GL_TEXTURE_GEN_MODE, &mode);
            expect("texgen s mode", mode, GL_SPHERE_MAP);
            glGetTexGeniv(GL_T, GL_TEXTURE_GEN_MODE, &mode);
            expect("texgen t mode", mode, GL_OBJECT_LINEAR);
            glGetTexGeniv(GL_R, GL_TEXTURE_GEN_MODE, &mode);
            expect("texgen r mode", mode, GL_EYE_LINEAR);
            glActiveTexture(GL_TEXTURE2);
            expect("seamless cube maps", glIsEnabled(GL_TEXTURE_CUBE_MAP_SEAMLESS), GL_FALSE);
            expect("lighting", glIsEnabled(GL_LIGHTING), GL_TRUE);
            expect("texture 2d on unit 2", glIsEnabled(GL_TEXTURE_2D), GL_TRUE);
            expect("matrix mode", get(GL_MATRIX_MODE), GL_TEXTURE);
            GLfloat m[16] = {};
            glGetFloatv(GL_PROJECTION_MATRIX, m);
            expect("projection scale x10", std::lround(m[0] * 10 + m[5] * 100 + m[10] * 1000),
                   20 + 300 + 4000);
            glGetFloatv(GL_TEXTURE_MATRIX, m);  // unit 2 is active
            expect("texture matrix scale", std::lround(m[0] + m[5] * 10 + m[10] * 100),
                   5 + 60 + 700);
        }
        return out;
    }
};

tangent::FrameDesc full_frame(tangent::FrameDesc f) {
    f.viewport = tangent::Viewport{0, 0, kW, kH};
    return f;
}

std::vector<std::uint8_t> raw_pixels() {
    std::vector<std::uint8_t> px(std::size_t(kW) * kH * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, kW, kH, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
    return px;
}

}  // namespace

TEST(HostStateGLTest, RenderPutsBackTheHostsStateInEveryTierAndProfile) {
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    for (const auto profile : {tangent::GlProfile::Compatibility, tangent::GlProfile::Core}) {
        Gl gl(profile);
        ASSERT_TRUE(gl.ctx);
        HostGl host(gl.caps.core_profile);
        for (const Tier t : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
            if (gl.caps.core_profile && t != Tier::PerPixel) {
                continue;
            }
            tangent::CapabilityMask m;
            m.technique = t;
            auto r = gl.renderer(m);
            const auto draw = tangent::add_three_spheres(*r, scene);
            // With an environment: the reflection pass's texgen and cube-map state too.
            const tangent::EnvironmentHandle env = testutil::prepared_studio(*r, 8);
            ASSERT_TRUE(env.valid());
            host.set();
            // The host's VBO is bound: client arrays must still be read from memory, and the
            // host's viewport must not limit a frame that names its own.
            tangent::FrameDesc f = full_frame(tangent::three_sphere_frame(scene, draw, kW, kH));
            f.environment = env;
            EXPECT_GT(r->render(f).environment_items, 0u);
            const std::string what =
                std::string(tangent::tier_name(t)) + (gl.caps.core_profile ? " core" : " compat");
            for (const std::string& d : host.differences()) {
                ADD_FAILURE() << what << ": " << d;
            }
            const std::vector<std::string> errors = tangent::drain_gl_errors();
            EXPECT_TRUE(errors.empty()) << what << ": " << errors.front();
            glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
            const std::vector<std::uint8_t> px = raw_pixels();
            // The centre of the middle sphere is lit.
            const std::size_t c = (std::size_t(kH / 2) * kW + kW / 2) * 4;
            EXPECT_GT(px[c] + px[c + 1] + px[c + 2], 60) << what;
        }
    }
}

TEST(HostStateGLTest, BackBufferAlphaIsOneAfterEveryTier) {
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    Gl gl(tangent::GlProfile::Compatibility);
    ASSERT_TRUE(gl.ctx);
    for (const Tier t : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        for (const int units : {2, 8}) {
            tangent::CapabilityMask m;
            m.technique = t;
            m.max_texture_units = units;
            auto r = gl.renderer(m);
            const auto draw = tangent::add_three_spheres(*r, scene);
            r->render(tangent::three_sphere_frame(scene, draw, kW, kH));
            const std::vector<std::uint8_t> px = raw_pixels();
            int not_opaque = 0;
            for (std::size_t i = 3; i < px.size(); i += 4) {
                not_opaque += px[i] != 255 ? 1 : 0;
            }
            EXPECT_EQ(not_opaque, 0) << tangent::tier_name(t) << " on " << units << " units";
        }
    }
}

// FrameClear::All clears the host's stencil too (to 0, inside the frame's viewport, whatever the
// host's write mask); every other mode leaves it as the host wrote it. The host's stencil write
// mask and clear value are as they were after render().
TEST(HostStateGLTest, OnlyTheClearAllModeClearsTheStencilAndTheHostsStencilStateIsKept) {
    tangent::HeadlessDesc d = Gl::desc(tangent::GlProfile::Compatibility);
    d.stencil_bits = 8;
    testutil::HeadlessGl gl(d);
    ASSERT_TRUE(gl.ctx);
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    auto r = gl.renderer();
    const auto draw = tangent::add_three_spheres(*r, scene);
    for (const auto clear : {tangent::FrameClear::ColorAndDepth, tangent::FrameClear::Depth,
                             tangent::FrameClear::None, tangent::FrameClear::All}) {
        glClearStencil(7);
        glStencilMask(0xFF);
        glClear(GL_STENCIL_BUFFER_BIT);
        glStencilMask(0x0F);  // the host's own settings, which render() must not change
        glClearStencil(3);
        tangent::FrameDesc f = tangent::three_sphere_frame(scene, draw, kW, kH);
        f.clear = clear;
        r->render(f);
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
        std::uint8_t corner = 0, centre = 0;
        glPixelStorei(GL_PACK_ALIGNMENT, 1);
        glReadPixels(2, 2, 1, 1, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, &corner);
        glReadPixels(kW / 2, kH / 2, 1, 1, GL_STENCIL_INDEX, GL_UNSIGNED_BYTE, &centre);
        const bool all = clear == tangent::FrameClear::All;
        EXPECT_EQ(int(corner), all ? 0 : 7) << int(clear);
        EXPECT_EQ(int(centre), all ? 0 : 7) << int(clear);
        GLint mask = 0, value = 0;
        glGetIntegerv(GL_STENCIL_WRITEMASK, &mask);
        glGetIntegerv(GL_STENCIL_CLEAR_VALUE, &value);
        EXPECT_EQ(mask & 0xFF, 0x0F) << int(clear);
        EXPECT_EQ(value, 3) << int(clear);
    }
}

TEST(HostStateGLTest, ViewportAndClearModesLeaveTheHostsPixelsOutsideAlone) {
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    Gl gl(tangent::GlProfile::Compatibility);
    ASSERT_TRUE(gl.ctx);
    for (const Tier t : {Tier::PerPixel, Tier::Dot3}) {
        tangent::CapabilityMask m;
        m.technique = t;
        auto r = gl.renderer(m);
        const auto draw = tangent::add_three_spheres(*r, scene);
        for (const auto clear : {tangent::FrameClear::ColorAndDepth, tangent::FrameClear::Depth,
                                 tangent::FrameClear::None}) {
            // The host's own picture: pure green everywhere.
            glClearColor(0.0f, 1.0f, 0.0f, 1.0f);
            glClearDepth(1.0);
            glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
            tangent::FrameDesc f = tangent::three_sphere_frame(scene, draw, kW / 2, kH);
            f.width = kW;  // the framebuffer; the view is its right half
            f.viewport = tangent::Viewport{kW / 2, 0, kW / 2, kH};
            f.clear = clear;
            r->render(f);
            EXPECT_TRUE(tangent::drain_gl_errors().empty());
            const std::vector<std::uint8_t> px = raw_pixels();
            auto at = [&](int x, int y) { return &px[(std::size_t(y) * kW + x) * 4]; };
            const std::string what =
                std::string(tangent::tier_name(t)) + " clear " + std::to_string(int(clear));
            // Left half: the host's, whatever the clear mode.
            const std::uint8_t* left = at(kW / 4, kH / 2);
            EXPECT_EQ(left[0] + left[2], 0) << what;
            EXPECT_EQ(left[1], 255) << what;
            // Right half, a corner no sphere covers: cleared to Tangent's colour, or the host's.
            const std::uint8_t* corner = at(kW - 3, 2);
            if (clear == tangent::FrameClear::ColorAndDepth) {
                EXPECT_LT(corner[1], 100) << what;
            } else {
                EXPECT_EQ(corner[1], 255) << what;
            }
            // The middle sphere is drawn in the right half's centre, and alpha is 1 everywhere.
            const std::uint8_t* centre = at(kW / 2 + kW / 4, kH / 2);
            EXPECT_GT(centre[0], 40) << what;
            EXPECT_EQ(centre[3], 255) << what;
            EXPECT_EQ(left[3], 255) << what;
        }
    }
}

namespace {

struct HostLog {
    int messages = 0;
    std::string last;
};

void GLAPIENTRY host_callback(GLenum, GLenum, GLuint, GLenum, GLsizei length, const GLchar* msg,
                              const void* user) {
    auto* log = static_cast<HostLog*>(const_cast<void*>(user));
    ++log->messages;
    log->last.assign(msg, std::size_t(length));
}

}  // namespace

TEST(HostDebugGLTest, TangentChainsToTheHostsCallbackAndLeavesItsErrorsWhenAsked) {
    Gl gl(tangent::GlProfile::Compatibility);  // enable_gl_debug_output already called once
    ASSERT_TRUE(gl.ctx);
    tangent::disable_gl_debug_output(gl.caps);
    HostLog log;
    glEnable(GL_DEBUG_OUTPUT);
    glDebugMessageCallback(host_callback, &log);
    tangent::enable_gl_debug_output(gl.caps);
    tangent::enable_gl_debug_output(gl.caps);  // twice: still one chain, no loop
    glDebugMessageInsert(GL_DEBUG_SOURCE_APPLICATION, GL_DEBUG_TYPE_MARKER, 1,
                         GL_DEBUG_SEVERITY_NOTIFICATION, -1, "host marker");
    EXPECT_EQ(log.messages, 1);
    EXPECT_EQ(log.last, "host marker");
    // An error reaches both: the host's callback and Tangent's queue.
    glEnable(GLenum(0x1234));
    EXPECT_EQ(log.messages, 2);
    // Tangent's queue without glGetError: the host's own error code is still pending after.
    const std::vector<std::string> ours = tangent::drain_gl_errors(false);
    ASSERT_EQ(ours.size(), 1u);
    EXPECT_NE(ours[0].find("KHR_debug"), std::string::npos) << ours[0];
    EXPECT_EQ(glGetError(), GLenum(GL_INVALID_ENUM));
    // Switched off, the host's callback is the installed one again.
    tangent::disable_gl_debug_output(gl.caps);
    GLvoid* fn = nullptr;
    glGetPointerv(GL_DEBUG_CALLBACK_FUNCTION, &fn);
    EXPECT_EQ(reinterpret_cast<GLDEBUGPROC>(fn), host_callback);
}

TEST(HostDebugGLTest, RendererLinesGoToTheHostsLoggerWhenItHasOne) {
    Gl gl(tangent::GlProfile::Compatibility);
    ASSERT_TRUE(gl.ctx);
    std::vector<std::string> lines;
    tangent::RendererDesc d;
    d.mask.technique = Tier::Dot3;
    d.log = [&](std::string_view line) { lines.emplace_back(line); };
    auto r = tangent::Renderer::create(gl.caps, d);
    ASSERT_TRUE(r);
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    const auto draw = tangent::add_three_spheres(**r, scene);
    (*r)->render(tangent::three_sphere_frame(scene, draw, kW, kH));
    ASSERT_GE(lines.size(), 3u);
    EXPECT_EQ(lines[0], "material 'plain': dot3: forced by mask");
    bool exponent = false;
    for (const std::string& l : lines) {
        exponent = exponent || l.find("specular exponent") != std::string::npos;
    }
    EXPECT_TRUE(exponent);
    EXPECT_TRUE((*r)->take_log().empty());
}
