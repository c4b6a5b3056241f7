// The three tiers' drawing. Each expects render()'s set-up: modelview = view x model, projection,
// GL_VERTEX_ARRAY bound to the mesh's positions, depth test on, culling as the material asks.
#include "renderer_impl.hpp"

#include <tangent/lighting.hpp>

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>

namespace tangent {
namespace {

constexpr int kMaxLights = 8;  // fixed-function lights and the perpixel shader's array
constexpr GLuint kTangentAttribute = 6;

glm::vec4 premul(glm::vec3 c, float k) {
    return {c * k, 1.0f};
}

}  // namespace

// ---- gouraud: GL 1.1 fixed-function per-vertex lighting ----------------------------------------

int Renderer::Impl::draw_gouraud(const PreparedItem& it, MaterialEntry& m, const FrameDesc& f,
                                 bool diffuse, bool specular) {
    const Mesh& mesh = *it.mesh;
    const MaterialDesc& d = m.desc;
    glEnable(GL_LIGHTING);
    glEnable(GL_NORMALIZE);  // the modelview may scale
    glShadeModel(GL_SMOOTH);
    const glm::vec4 black(0, 0, 0, 1);
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, glm::value_ptr(black));
    glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, d.double_sided ? GL_TRUE : GL_FALSE);
    if (active.gl_version >= GlVersion{1, 2}) {
        // Specular after the texture, so the diffuse texture does not tint highlights.
        glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR);
    }
    // Light positions are given in eye space, computed in double.
    glPushMatrix();
    glLoadIdentity();
    const int n = std::min<int>(int(it.lights.size()), kMaxLights);
    if (int(it.lights.size()) > kMaxLights) {
        note("gouraud: " + std::to_string(it.lights.size()) + " lights, only the first 8 are used");
    }
    for (int i = 0; i < kMaxLights; ++i) {
        const GLenum light = GLenum(GL_LIGHT0 + i);
        if (i >= n) {
            glDisable(light);
            continue;
        }
        const LightDesc& l = f.lights[it.lights[i]];
        glm::dvec4 pos = l.kind == LightKind::Point ? f.camera.view * glm::dvec4(l.position, 1.0)
                                                    : f.camera.view * glm::dvec4(l.direction, 0.0);
        const glm::vec4 p(pos);
        const glm::vec4 c = premul(l.color, l.intensity);
        glEnable(light);
        glLightfv(light, GL_POSITION, glm::value_ptr(p));
        glLightfv(light, GL_AMBIENT, glm::value_ptr(black));
        glLightfv(light, GL_DIFFUSE, glm::value_ptr(diffuse ? c : black));
        glLightfv(light, GL_SPECULAR, glm::value_ptr(specular ? c : black));
        glLightf(light, GL_CONSTANT_ATTENUATION, 1.0f);
        glLightf(light, GL_LINEAR_ATTENUATION, 0.0f);
        glLightf(light, GL_QUADRATIC_ATTENUATION, 0.0f);
    }
    glPopMatrix();
    const GLenum face = d.double_sided ? GL_FRONT_AND_BACK : GL_FRONT;
    glMaterialfv(face, GL_AMBIENT, glm::value_ptr(black));
    glMaterialfv(face, GL_EMISSION, glm::value_ptr(black));
    glMaterialfv(face, GL_DIFFUSE, glm::value_ptr(glm::vec4(d.diffuse, 1.0f)));
    glMaterialfv(face, GL_SPECULAR, glm::value_ptr(specular ? glm::vec4(d.specular, 1.0f) : black));
    float shininess = float(sanitize_shininess(d.shininess));
    if (shininess > 128.0f) {
        note("material '" + d.name + "': GL_SHININESS " +
             std::to_string(int(std::lround(shininess))) + " clamped to 128 on the gouraud tier");
        shininess = 128.0f;
    }
    glMaterialf(face, GL_SHININESS, shininess);
    glEnableClientState(GL_NORMAL_ARRAY);
    glNormalPointer(GL_FLOAT, 0, mesh.normals.data());
    const bool textured = diffuse && d.diffuse_texture && mesh.uvs.size() == mesh.positions.size();
    if (textured) {
        if (!m.diffuse_tex) {
            m.diffuse_tex = upload_color_texture(*d.diffuse_texture);
        }
        glEnable(GL_TEXTURE_2D);
        glBindTexture(GL_TEXTURE_2D, m.diffuse_tex);
        glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(2, GL_FLOAT, 0, mesh.uvs.data());
    }
    glDrawElements(GL_TRIANGLES, GLsizei(mesh.indices.size()), GL_UNSIGNED_INT,
                   mesh.indices.data());
    if (textured) {
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
        glDisable(GL_TEXTURE_2D);
    }
    glDisableClientState(GL_NORMAL_ARRAY);
    glDisable(GL_LIGHTING);
    glDisable(GL_NORMALIZE);
    return 1;
}

// ---- dot3: the paper's method -------------------------------------------------------------------
//
// Per light, with N from the normal map on unit 0 and the normalization cube map on unit 1 fed the
// CPU's tangent-space L (or H) as 3-component texture coordinates, GL_DOT3_RGB(A) gives N.L (N.H)
// per pixel. Passes, after one that lays down depth and black:
//  - diffuse, 4+ units: one pass, unit 2 the diffuse texture, unit 3 x the vertex colour (material
//    diffuse x light colour x self-shadow), added with ONE, ONE;
//  - diffuse, 2-3 units: N.L into destination alpha (DOT3_RGBA), then the textured, coloured
//  surface
//    added with DST_ALPHA, ONE;
//  - specular: N.H into destination alpha, squared on each spare unit (MODULATE(PREVIOUS,
//    PREVIOUS)), multiplied by itself in further alpha passes (ZERO, SRC_ALPHA), then the specular
//    colour added with DST_ALPHA, ONE. The exponent becomes 2^squarings x passes (dot3_exponent).
// Self-shadowing: the vertex colour carries clamp(8 Lz / |L|, 0, 1), Lz being the tangent-space
// (geometric-normal) component, so a bump never lights a surface that faces away from the light.

namespace {

void combine_rgb(Renderer::Impl& s, GLenum mode, GLenum src0, GLenum src1, bool dot3 = false) {
    s.count(Feature::TextureEnvCombine);
    if (dot3) {
        s.count(Feature::TextureEnvDot3);
    }
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_COMBINE);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_RGB, GLint(mode));
    glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_RGB, GLint(src0));
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_RGB, GL_SRC_COLOR);
    glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE1_RGB, GLint(src1));
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_RGB, GL_SRC_COLOR);
    glTexEnvi(GL_TEXTURE_ENV, GL_RGB_SCALE, 1);
}

void combine_alpha(Renderer::Impl& s, GLenum mode, GLenum src0, GLenum src1) {
    s.count(Feature::TextureEnvCombine);
    glTexEnvi(GL_TEXTURE_ENV, GL_COMBINE_ALPHA, GLint(mode));
    glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE0_ALPHA, GLint(src0));
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND0_ALPHA, GL_SRC_ALPHA);
    glTexEnvi(GL_TEXTURE_ENV, GL_SOURCE1_ALPHA, GLint(src1));
    glTexEnvi(GL_TEXTURE_ENV, GL_OPERAND1_ALPHA, GL_SRC_ALPHA);
    glTexEnvi(GL_TEXTURE_ENV, GL_ALPHA_SCALE, 1);
}

}  // namespace

int Renderer::Impl::draw_dot3(const PreparedItem& it, MaterialEntry& m, const FrameDesc& f,
                              bool diffuse, bool specular) {
    const Mesh& mesh = *it.mesh;
    const MaterialDesc& d = m.desc;
    const int units = active.max_texture_units;
    const std::size_t nv = mesh.positions.size();

    const GLuint normal =
        d.normal_map
            ? (m.normal_tex ? m.normal_tex : (m.normal_tex = upload_normal_map(*d.normal_map)))
            : ensure_flat_normal();
    const bool textured = d.diffuse_texture && mesh.uvs.size() == nv;
    if (textured && !m.diffuse_tex) {
        m.diffuse_tex = upload_color_texture(*d.diffuse_texture);
    }
    const GLuint albedo = textured ? m.diffuse_tex : ensure_white();
    const GLuint cube = ensure_cube_map();
    const GLuint white = ensure_white();
    const bool have_uvs = mesh.uvs.size() == nv;

    // Binds unit `u` to a 2D texture with UVs, or the cube map with a 3-component vector array.
    auto bind_2d = [&](int u, GLuint tex) {
        active_texture(u);
        glEnable(GL_TEXTURE_2D);
        glBindTexture(GL_TEXTURE_2D, tex);
        client_active_texture(u);
        if (have_uvs) {
            glEnableClientState(GL_TEXTURE_COORD_ARRAY);
            glTexCoordPointer(2, GL_FLOAT, 0, mesh.uvs.data());
        }
    };
    auto bind_cube = [&](int u, const float* vectors) {
        active_texture(u);
        count(Feature::TextureCubeMap);
        glEnable(GL_TEXTURE_CUBE_MAP);
        glBindTexture(GL_TEXTURE_CUBE_MAP, cube);
        client_active_texture(u);
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(3, GL_FLOAT, 0, vectors);
    };
    auto unbind_all = [&](int used) {
        for (int u = used - 1; u >= 0; --u) {
            active_texture(u);
            glDisable(GL_TEXTURE_2D);
            count(Feature::TextureCubeMap);
            glDisable(GL_TEXTURE_CUBE_MAP);
            glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
            client_active_texture(u);
            glDisableClientState(GL_TEXTURE_COORD_ARRAY);
        }
    };
    auto draw = [&] {
        glDrawElements(GL_TRIANGLES, GLsizei(mesh.indices.size()), GL_UNSIGNED_INT,
                       mesh.indices.data());
    };
    // Per-vertex colour: `c` x light colour x self-shadow from the pair's L.
    auto vertex_colors = [&](const PairVectors& p, const LightDesc& l, glm::vec3 c) {
        colors.resize(3 * nv);
        const glm::vec3 k = c * l.color * l.intensity;
        for (std::size_t v = 0; v < nv; ++v) {
            const float x = p.l[3 * v], y = p.l[3 * v + 1], z = p.l[3 * v + 2];
            const float len = std::sqrt(x * x + y * y + z * z);
            const float ss = len > 0.0f ? std::clamp(8.0f * z / len, 0.0f, 1.0f) : 0.0f;
            colors[3 * v] = k.x * ss;
            colors[3 * v + 1] = k.y * ss;
            colors[3 * v + 2] = k.z * ss;
        }
        glEnableClientState(GL_COLOR_ARRAY);
        glColorPointer(3, GL_FLOAT, 0, colors.data());
    };

    int passes = 0;
    // Depth and black.
    glDisable(GL_BLEND);
    glColor4f(0.0f, 0.0f, 0.0f, 0.0f);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    draw();
    ++passes;
    glDepthFunc(GL_EQUAL);
    glDepthMask(GL_FALSE);

    const Dot3Exponent ex =
        dot3_exponent(sanitize_shininess(d.shininess), units, desc.max_specular_passes);
    if (specular) {
        // Said when it changes, per material (live tweaks would otherwise fill the once-only set).
        std::string line = "material '" + d.name + "': dot3 specular exponent " +
                           std::to_string(int(std::lround(d.shininess))) + " approximated as " +
                           std::to_string(int(ex.effective())) + " (" +
                           std::to_string(ex.squarings) + " squarings x " +
                           std::to_string(ex.passes) + " passes on " + std::to_string(units) +
                           " units)";
        if (line != m.last_exponent_note) {
            log.push_back(line);
            m.last_exponent_note = std::move(line);
        }
    }
    for (std::size_t k = 0; k < it.lights.size() && k < it.vectors.size(); ++k) {
        const PairVectors& p = *it.vectors[k];
        const LightDesc& l = f.lights[it.lights[k]];
        if (diffuse && units >= 4) {
            bind_2d(0, normal);
            combine_rgb(*this, GL_REPLACE, GL_TEXTURE, GL_TEXTURE);
            bind_cube(1, p.l.data());
            combine_rgb(*this, GL_DOT3_RGB, GL_PREVIOUS, GL_TEXTURE, true);
            bind_2d(2, albedo);
            combine_rgb(*this, GL_MODULATE, GL_PREVIOUS, GL_TEXTURE);
            bind_2d(3, white);
            combine_rgb(*this, GL_MODULATE, GL_PREVIOUS, GL_PRIMARY_COLOR);
            vertex_colors(p, l, d.diffuse);
            glEnable(GL_BLEND);
            glBlendFunc(GL_ONE, GL_ONE);
            glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);
            draw();
            glDisableClientState(GL_COLOR_ARRAY);
            unbind_all(4);
            ++passes;
        } else if (diffuse) {
            bind_2d(0, normal);
            combine_rgb(*this, GL_REPLACE, GL_TEXTURE, GL_TEXTURE);
            bind_cube(1, p.l.data());
            combine_rgb(*this, GL_DOT3_RGBA, GL_PREVIOUS, GL_TEXTURE, true);
            glDisable(GL_BLEND);
            glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
            draw();
            unbind_all(2);
            ++passes;
            bind_2d(0, albedo);
            glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
            vertex_colors(p, l, d.diffuse);
            glEnable(GL_BLEND);
            glBlendFunc(GL_DST_ALPHA, GL_ONE);
            glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);
            draw();
            glDisableClientState(GL_COLOR_ARRAY);
            unbind_all(1);
            ++passes;
        }
        if (specular) {
            const int used = 2 + ex.squarings;
            bind_2d(0, normal);
            combine_rgb(*this, GL_REPLACE, GL_TEXTURE, GL_TEXTURE);
            bind_cube(1, p.h.data());
            combine_rgb(*this, GL_DOT3_RGBA, GL_PREVIOUS, GL_TEXTURE, true);
            for (int u = 2; u < used; ++u) {
                bind_2d(u, white);
                combine_rgb(*this, GL_MODULATE, GL_PREVIOUS, GL_PREVIOUS);
                combine_alpha(*this, GL_MODULATE, GL_PREVIOUS, GL_PREVIOUS);
            }
            glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
            for (int k = 0; k < ex.passes; ++k) {
                if (k == 0) {
                    glDisable(GL_BLEND);
                } else {
                    glEnable(GL_BLEND);
                    glBlendFunc(GL_ZERO, GL_SRC_ALPHA);  // dst.a *= (N.H)^(2^squarings)
                }
                draw();
                ++passes;
            }
            unbind_all(used);
            vertex_colors(p, l, d.specular);
            glEnable(GL_BLEND);
            glBlendFunc(GL_DST_ALPHA, GL_ONE);
            glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_FALSE);
            draw();
            glDisableClientState(GL_COLOR_ARRAY);
            ++passes;
        }
    }
    active_texture(0);
    client_active_texture(0);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDisable(GL_BLEND);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
    return passes;
}

// ---- perpixel: GLSL 1.10 ------------------------------------------------------------------------

namespace {

// Shader variant bits: a program holds only the code its material and passes use.
constexpr unsigned kDiffuse = 1, kSpecular = 2, kDiffuseTex = 4, kNormalMap = 8, kDoubleSided = 16;

const char* kVertexShader = R"(
attribute vec4 a_tangent;
varying vec3 v_pos;
varying vec3 v_n;
varying vec3 v_t;
varying float v_w;
varying vec2 v_uv;
void main() {
    v_pos = gl_Vertex.xyz;
    v_n = gl_Normal;
    v_t = a_tangent.xyz;
    v_w = a_tangent.w < 0.0 ? -1.0 : 1.0;
    v_uv = gl_MultiTexCoord0.xy;
    gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
)";

// Eq. 3 per pixel with the conventions of tangent/lighting.hpp, in the object's baked space.
const char* kFragmentShader = R"(
uniform int u_light_count;
uniform vec4 u_light[8];       // xyz, w = 1 point / 0 direction towards the light
uniform vec3 u_light_color[8];
uniform vec3 u_eye;
uniform vec3 u_diffuse;
uniform vec3 u_specular;
uniform float u_shininess;
uniform float u_normal_scale;
uniform sampler2D u_diffuse_tex;
uniform sampler2D u_normal_tex;
varying vec3 v_pos;
varying vec3 v_n;
varying vec3 v_t;
varying float v_w;
varying vec2 v_uv;
void main() {
    vec3 ng = normalize(v_n);
    vec3 n = ng;
#ifdef NORMAL_MAP
    vec3 t = v_t - ng * dot(ng, v_t);
    t = dot(t, t) > 0.0 ? normalize(t) : vec3(1.0, 0.0, 0.0);
    vec3 b = cross(ng, t) * v_w;
    vec3 c = texture2D(u_normal_tex, v_uv).xyz * 255.0;
    vec3 tn = max((c - 128.0) / 127.0, -1.0);
    tn.xy *= u_normal_scale;
    float tl = length(tn);
    tn = tl > 1e-6 ? tn / tl : vec3(0.0, 0.0, 1.0);
    n = normalize(t * tn.x + b * tn.y + ng * tn.z);
#endif
#ifdef DOUBLE_SIDED
    if (!gl_FrontFacing) {
        n = -n;
        ng = -ng;
    }
#endif
    vec3 albedo = u_diffuse;
#ifdef DIFFUSE_TEX
    albedo *= texture2D(u_diffuse_tex, v_uv).rgb;
#endif
    vec3 v = u_eye - v_pos;
    float vl = length(v);
    vec3 col = vec3(0.0);
    for (int i = 0; i < 8; ++i) {
        if (i >= u_light_count) {
            break;
        }
        vec3 l = u_light[i].w > 0.5 ? u_light[i].xyz - v_pos : u_light[i].xyz;
        float ll = length(l);
        if (ll <= 0.0) {
            continue;
        }
        l /= ll;
        if (dot(ng, l) <= 0.0) {
            continue;
        }
        float ndl = dot(n, l);
        if (ndl <= 0.0) {
            continue;
        }
#ifdef DIFFUSE
        col += min(ndl, 1.0) * albedo * u_light_color[i];
#endif
#ifdef SPECULAR
        if (vl > 0.0) {
            vec3 h = l + v / vl;
            float hl = length(h);
            if (hl > 1e-6) {
                float ndh = clamp(dot(n, h / hl), 0.0, 1.0);
                if (ndh > 0.0) {
                    float s = u_shininess == 0.0 ? 1.0 : pow(ndh, u_shininess);
                    col += s * u_specular * u_light_color[i];
                }
            }
        }
#endif
    }
    gl_FragColor = vec4(col, 1.0);
}
)";

}  // namespace

GLuint Renderer::Impl::glsl_create_shader(GLenum type) {
    count(Feature::Glsl);
    return glsl_core() ? glCreateShader(type) : glCreateShaderObjectARB(type);
}

void Renderer::Impl::glsl_delete(GLuint object, bool program) {
    count(Feature::Glsl);
    if (!glsl_core()) {
        glDeleteObjectARB(object);
    } else if (program) {
        glDeleteProgram(object);
    } else {
        glDeleteShader(object);
    }
}

void Renderer::Impl::glsl_use(GLuint program) {
    count(Feature::Glsl);
    glsl_core() ? glUseProgram(program) : glUseProgramObjectARB(program);
}

GLint Renderer::Impl::glsl_uniform(GLuint program, const char* name) {
    count(Feature::Glsl);
    return glsl_core() ? glGetUniformLocation(program, name)
                       : glGetUniformLocationARB(program, name);
}

GLuint Renderer::Impl::ensure_program(unsigned key, std::string& error) {
    if (auto it = programs.find(key); it != programs.end()) {
        return it->second;
    }
    if (failed_programs.count(key)) {
        error = "previously failed";
        return 0;
    }
    const bool core = glsl_core();
    std::string defines = "#version 110\n";
    if (key & kDiffuse)
        defines += "#define DIFFUSE\n";
    if (key & kSpecular)
        defines += "#define SPECULAR\n";
    if (key & kDiffuseTex)
        defines += "#define DIFFUSE_TEX\n";
    if (key & kNormalMap)
        defines += "#define NORMAL_MAP\n";
    if (key & kDoubleSided)
        defines += "#define DOUBLE_SIDED\n";
    auto info_log = [&](GLuint object, bool program) {
        char buf[2048] = {};
        count(Feature::Glsl);
        if (!core) {
            glGetInfoLogARB(object, sizeof buf, nullptr, buf);
        } else if (program) {
            glGetProgramInfoLog(object, sizeof buf, nullptr, buf);
        } else {
            glGetShaderInfoLog(object, sizeof buf, nullptr, buf);
        }
        return std::string(buf);
    };
    auto compile = [&](GLenum type, const char* body) -> GLuint {
        const GLuint sh = glsl_create_shader(type);
        const char* parts[2] = {defines.c_str(), body};
        GLint ok = 0;
        count(Feature::Glsl);
        if (core) {
            glShaderSource(sh, 2, parts, nullptr);
            glCompileShader(sh);
            glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
        } else {
            glShaderSourceARB(sh, 2, parts, nullptr);
            glCompileShaderARB(sh);
            glGetObjectParameterivARB(sh, GL_OBJECT_COMPILE_STATUS_ARB, &ok);
        }
        if (!ok) {
            error = std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                    " shader: " + info_log(sh, false);
            glsl_delete(sh, false);
            return 0;
        }
        return sh;
    };
    const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
    const GLuint fs = vs ? compile(GL_FRAGMENT_SHADER, kFragmentShader) : 0;
    GLuint prog = 0;
    if (vs && fs) {
        GLint ok = 0;
        count(Feature::Glsl);
        if (core) {
            prog = glCreateProgram();
            glAttachShader(prog, vs);
            glAttachShader(prog, fs);
            glBindAttribLocation(prog, kTangentAttribute, "a_tangent");
            glLinkProgram(prog);
            glGetProgramiv(prog, GL_LINK_STATUS, &ok);
        } else {
            prog = glCreateProgramObjectARB();
            glAttachObjectARB(prog, vs);
            glAttachObjectARB(prog, fs);
            glBindAttribLocationARB(prog, kTangentAttribute, "a_tangent");
            glLinkProgramARB(prog);
            glGetObjectParameterivARB(prog, GL_OBJECT_LINK_STATUS_ARB, &ok);
        }
        if (!ok) {
            error = "link: " + info_log(prog, true);
            glsl_delete(prog, true);
            prog = 0;
        }
    }
    if (vs)
        glsl_delete(vs, false);
    if (fs)
        glsl_delete(fs, false);
    if (!prog) {
        failed_programs.insert(key);
        return 0;
    }
    programs[key] = prog;
    return prog;
}

int Renderer::Impl::draw_perpixel(const PreparedItem& it, MaterialEntry& m, const FrameDesc& f,
                                  glm::dvec3 eye_world, bool diffuse, bool specular) {
    const Mesh& mesh = *it.mesh;
    const ObjectFrame& of = it.frame;
    const MaterialDesc& d = m.desc;
    const std::size_t nv = mesh.positions.size();
    const bool have_uvs = mesh.uvs.size() == nv;
    const bool tex = diffuse && d.diffuse_texture && have_uvs;
    const bool nmap = d.normal_map && have_uvs;
    const unsigned key = (diffuse ? kDiffuse : 0u) | (specular ? kSpecular : 0u) |
                         (tex ? kDiffuseTex : 0u) | (nmap ? kNormalMap : 0u) |
                         (d.double_sided ? kDoubleSided : 0u);
    std::string error;
    const GLuint prog = ensure_program(key, error);
    if (!prog) {
        note("material '" + d.name + "': perpixel shader failed (" + error + ")");
        m.perpixel_failed = true;
        return 0;
    }
    const bool core = glsl_core();
    glsl_use(prog);
    auto loc = [&](const char* name) { return glsl_uniform(prog, name); };
    auto u1i = [&](const char* name, GLint v) {
        const GLint l = loc(name);
        count(Feature::Glsl);
        core ? glUniform1i(l, v) : glUniform1iARB(l, v);
    };
    auto u1f = [&](const char* name, GLfloat v) {
        const GLint l = loc(name);
        count(Feature::Glsl);
        core ? glUniform1f(l, v) : glUniform1fARB(l, v);
    };
    auto u3fv = [&](const char* name, GLsizei n, const GLfloat* v) {
        const GLint l = loc(name);
        count(Feature::Glsl);
        core ? glUniform3fv(l, n, v) : glUniform3fvARB(l, n, v);
    };
    auto u4fv = [&](const char* name, GLsizei n, const GLfloat* v) {
        const GLint l = loc(name);
        count(Feature::Glsl);
        core ? glUniform4fv(l, n, v) : glUniform4fvARB(l, n, v);
    };
    const int n = std::min<int>(int(it.lights.size()), kMaxLights);
    if (int(it.lights.size()) > kMaxLights) {
        note("perpixel: " + std::to_string(it.lights.size()) +
             " lights, only the first 8 are used");
    }
    glm::vec4 lights[kMaxLights];
    glm::vec3 colors_[kMaxLights];
    for (int i = 0; i < n; ++i) {
        const LightDesc& l = f.lights[it.lights[i]];
        lights[i] = l.kind == LightKind::Point
                        ? glm::vec4(glm::vec3(world_point_to_baked(of, l.position)), 1.0f)
                        : glm::vec4(glm::vec3(world_direction_to_baked(of, l.direction)), 0.0f);
        colors_[i] = l.color * l.intensity;
    }
    u1i("u_light_count", n);
    if (n > 0) {
        u4fv("u_light", n, glm::value_ptr(lights[0]));
        u3fv("u_light_color", n, glm::value_ptr(colors_[0]));
    }
    const glm::vec3 eye(world_point_to_baked(of, eye_world));
    u3fv("u_eye", 1, glm::value_ptr(eye));
    u3fv("u_diffuse", 1, glm::value_ptr(d.diffuse));
    u3fv("u_specular", 1, glm::value_ptr(d.specular));
    u1f("u_shininess", float(sanitize_shininess(d.shininess)));
    u1f("u_normal_scale", d.normal_scale);

    // Upload first: an upload binds to the active unit and would replace a binding made before it.
    if (tex && !m.diffuse_tex) {
        m.diffuse_tex = upload_color_texture(*d.diffuse_texture);
    }
    if (nmap && !m.normal_tex) {
        m.normal_tex = upload_normal_map(*d.normal_map);
    }
    int next_unit = 0;
    if (tex) {
        glBindTexture(GL_TEXTURE_2D, m.diffuse_tex);
        u1i("u_diffuse_tex", 0);
        next_unit = 1;
    }
    if (nmap) {
        const int unit = next_unit;
        if (unit > 0) {
            active_texture(unit);
        }
        glBindTexture(GL_TEXTURE_2D, m.normal_tex);
        if (unit > 0) {
            active_texture(0);
        }
        u1i("u_normal_tex", unit);
    }
    glEnableClientState(GL_NORMAL_ARRAY);
    glNormalPointer(GL_FLOAT, 0, mesh.normals.data());
    if (have_uvs) {
        glEnableClientState(GL_TEXTURE_COORD_ARRAY);
        glTexCoordPointer(2, GL_FLOAT, 0, mesh.uvs.data());
    }
    count(Feature::Glsl);
    if (core) {
        glEnableVertexAttribArray(kTangentAttribute);
        glVertexAttribPointer(kTangentAttribute, 4, GL_FLOAT, GL_FALSE, 0, mesh.tangents.data());
    } else {
        glEnableVertexAttribArrayARB(kTangentAttribute);
        glVertexAttribPointerARB(kTangentAttribute, 4, GL_FLOAT, GL_FALSE, 0, mesh.tangents.data());
    }
    glDrawElements(GL_TRIANGLES, GLsizei(mesh.indices.size()), GL_UNSIGNED_INT,
                   mesh.indices.data());
    count(Feature::Glsl);
    core ? glDisableVertexAttribArray(kTangentAttribute)
         : glDisableVertexAttribArrayARB(kTangentAttribute);
    if (have_uvs) {
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    glDisableClientState(GL_NORMAL_ARRAY);
    glsl_use(0);
    return 1;
}

}  // namespace tangent
