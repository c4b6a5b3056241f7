#include "host_state.hpp"

#include <algorithm>

namespace tangent {
namespace {

// Enables a tier sets or relies on being off, with the GL version that has them (asking an
// older driver about a newer enum is an error) and whether core profiles have them.
struct Known {
    GLenum cap;
    GlVersion since;
    bool core;
};
constexpr Known kEnables[] = {{GL_BLEND, {1, 0}, true},
                              {GL_DEPTH_TEST, {1, 0}, true},
                              {GL_CULL_FACE, {1, 0}, true},
                              {GL_SCISSOR_TEST, {1, 0}, true},
                              {GL_STENCIL_TEST, {1, 0}, true},
                              {GL_POLYGON_OFFSET_FILL, {1, 1}, true},
                              {GL_SAMPLE_ALPHA_TO_COVERAGE, {1, 3}, true},
                              {GL_LIGHTING, {1, 0}, false},
                              {GL_NORMALIZE, {1, 0}, false},
                              {GL_ALPHA_TEST, {1, 0}, false},
                              {GL_FOG, {1, 0}, false},
                              {GL_COLOR_MATERIAL, {1, 0}, false},
                              {GL_RESCALE_NORMAL, {1, 2}, false}};
constexpr Known kClientArrays[] = {{GL_VERTEX_ARRAY, {1, 1}, false},
                                   {GL_NORMAL_ARRAY, {1, 1}, false},
                                   {GL_COLOR_ARRAY, {1, 1}, false},
                                   {GL_SECONDARY_COLOR_ARRAY, {1, 4}, false},
                                   {GL_FOG_COORD_ARRAY, {1, 4}, false}};

constexpr GLenum kTexgen[4] = {GL_TEXTURE_GEN_S, GL_TEXTURE_GEN_T, GL_TEXTURE_GEN_R,
                               GL_TEXTURE_GEN_Q};
constexpr GLenum kTexgenCoord[3] = {GL_S, GL_T, GL_R};

GLint get_int(GLenum name) {
    GLint v = 0;
    glGetIntegerv(name, &v);
    return v;
}

void set_enabled(GLenum cap, bool on) {
    on ? glEnable(cap) : glDisable(cap);
}

void set_client_array(GLenum array, bool on) {
    on ? glEnableClientState(array) : glDisableClientState(array);
}

}  // namespace

void HostState::attrib_array(GLuint index, bool on) const {
    if (glsl_) {
        on ? glEnableVertexAttribArray(index) : glDisableVertexAttribArray(index);
    } else {
        on ? glEnableVertexAttribArrayARB(index) : glDisableVertexAttribArrayARB(index);
    }
}

void HostState::save(const Capabilities& d, int units) {
    compat_ = !d.core_profile;
    multitexture_ = d.has(Feature::Multitexture);
    cube_map_ = d.has(Feature::TextureCubeMap);
    buffers_ = d.gl_version >= GlVersion{1, 5} || d.extensions.has("GL_ARB_vertex_buffer_object");
    vertex_arrays_ =
        d.gl_version >= GlVersion{3, 0} || d.extensions.has("GL_ARB_vertex_array_object");
    glsl_ = d.gl_version >= GlVersion{2, 0};
    glsl_arb_ = !glsl_ && d.has(Feature::Glsl);
    blend_separate_ = d.gl_version >= GlVersion{1, 4};
    enables_.clear();
    for (const Known& k : kEnables) {
        if (d.gl_version >= k.since && (compat_ || k.core)) {
            enables_.push_back({k.cap, glIsEnabled(k.cap) == GL_TRUE});
        }
    }
    if (d.has(Feature::FramebufferSrgb)) {  // FrameDesc::output sets it
        enables_.push_back({GL_FRAMEBUFFER_SRGB, glIsEnabled(GL_FRAMEBUFFER_SRGB) == GL_TRUE});
    }
    if (d.has(Feature::SeamlessCubeMap)) {  // the environment's frames switch it on
        enables_.push_back(
            {GL_TEXTURE_CUBE_MAP_SEAMLESS, glIsEnabled(GL_TEXTURE_CUBE_MAP_SEAMLESS) == GL_TRUE});
    }
    if (compat_) {
        for (GLenum light = GL_LIGHT0; light < GL_LIGHT0 + 8; ++light) {
            enables_.push_back({light, glIsEnabled(light) == GL_TRUE});
        }
    }
    if (vertex_arrays_) {
        vertex_array_ = get_int(GL_VERTEX_ARRAY_BINDING);
        glBindVertexArray(0);  // what follows reads (and Tangent draws with) vertex array 0
    }
    if (buffers_) {
        array_buffer_ = get_int(GL_ARRAY_BUFFER_BINDING);
        element_buffer_ = get_int(GL_ELEMENT_ARRAY_BUFFER_BINDING);
    }
    attribs_ = glsl_ || glsl_arb_ ? std::min(16, get_int(GL_MAX_VERTEX_ATTRIBS)) : 0;
    for (int i = 0; i < attribs_; ++i) {
        GLint on = 0;
        glsl_ ? glGetVertexAttribiv(GLuint(i), GL_VERTEX_ATTRIB_ARRAY_ENABLED, &on)
              : glGetVertexAttribivARB(GLuint(i), GL_VERTEX_ATTRIB_ARRAY_ENABLED, &on);
        attrib_arrays_[std::size_t(i)] = on != 0;
    }
    client_arrays_.clear();
    for (const Known& k : kClientArrays) {
        if (compat_ && d.gl_version >= k.since) {
            client_arrays_.push_back({k.cap, glIsEnabled(k.cap) == GL_TRUE});
        }
    }
    if (glsl_) {
        program_ = get_int(GL_CURRENT_PROGRAM);
    } else if (glsl_arb_) {
        program_ = GLint(glGetHandleARB(GL_PROGRAM_OBJECT_ARB));
    }
    const int n = multitexture_ ? std::max(1, units) : 1;
    if (multitexture_) {
        active_texture_ = get_int(GL_ACTIVE_TEXTURE);
        if (compat_) {
            client_active_texture_ = get_int(GL_CLIENT_ACTIVE_TEXTURE);
        }
    }
    units_.assign(std::size_t(n), Unit{});
    for (int u = 0; u < n; ++u) {
        Unit& s = units_[std::size_t(u)];
        if (multitexture_) {
            glActiveTexture(GLenum(GL_TEXTURE0 + u));
        }
        s.texture_2d = get_int(GL_TEXTURE_BINDING_2D);
        s.cube_map = cube_map_ ? get_int(GL_TEXTURE_BINDING_CUBE_MAP) : 0;
        if (compat_) {
            if (multitexture_) {
                glClientActiveTexture(GLenum(GL_TEXTURE0 + u));
            }
            s.enabled_2d = glIsEnabled(GL_TEXTURE_2D) == GL_TRUE;
            s.enabled_cube = cube_map_ && glIsEnabled(GL_TEXTURE_CUBE_MAP) == GL_TRUE;
            s.coord_array = glIsEnabled(GL_TEXTURE_COORD_ARRAY) == GL_TRUE;
            glGetFloatv(GL_TEXTURE_MATRIX, s.texture_matrix);
            for (std::size_t c = 0; c < 4; ++c) {
                s.texgen[c] = glIsEnabled(kTexgen[c]) == GL_TRUE;
            }
            if (u == 0) {
                for (std::size_t c = 0; c < 3; ++c) {
                    glGetTexGeniv(kTexgenCoord[c], GL_TEXTURE_GEN_MODE, &s.texgen_mode[c]);
                }
            }
            static constexpr float kIdentity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
            s.texture_identity = std::equal(s.texture_matrix, s.texture_matrix + 16, kIdentity);
        }
    }
    if (blend_separate_) {
        blend_[0] = get_int(GL_BLEND_SRC_RGB);
        blend_[1] = get_int(GL_BLEND_DST_RGB);
        blend_[2] = get_int(GL_BLEND_SRC_ALPHA);
        blend_[3] = get_int(GL_BLEND_DST_ALPHA);
    } else {
        blend_[0] = blend_[2] = get_int(GL_BLEND_SRC);
        blend_[1] = blend_[3] = get_int(GL_BLEND_DST);
    }
    depth_func_ = get_int(GL_DEPTH_FUNC);
    glGetBooleanv(GL_DEPTH_WRITEMASK, &depth_mask_);
    glGetBooleanv(GL_COLOR_WRITEMASK, color_mask_);
    cull_face_ = get_int(GL_CULL_FACE_MODE);
    front_face_ = get_int(GL_FRONT_FACE);
    glGetIntegerv(GL_VIEWPORT, viewport_);
    glGetIntegerv(GL_SCISSOR_BOX, scissor_);
    glGetFloatv(GL_COLOR_CLEAR_VALUE, clear_color_);
    unpack_alignment_ = get_int(GL_UNPACK_ALIGNMENT);
    if (compat_) {
        matrix_mode_ = get_int(GL_MATRIX_MODE);
        shade_model_ = get_int(GL_SHADE_MODEL);
        glGetFloatv(GL_PROJECTION_MATRIX, projection_);
        glGetFloatv(GL_MODELVIEW_MATRIX, modelview_);
        glGetFloatv(GL_CURRENT_COLOR, color_);
    }
}

void HostState::neutral() const {
    if (buffers_) {
        glBindBuffer(GL_ARRAY_BUFFER, 0);  // client-array pointers are addresses, not offsets
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
    }
    for (int i = 0; i < attribs_; ++i) {
        if (attrib_arrays_[std::size_t(i)]) {
            attrib_array(GLuint(i), false);
        }
    }
    for (const Enable& a : client_arrays_) {
        if (a.on) {
            glDisableClientState(a.cap);
        }
    }
    if (glsl_) {
        glUseProgram(0);
    } else if (glsl_arb_) {
        glUseProgramObjectARB(0);
    }
    for (std::size_t u = 0; u < units_.size(); ++u) {
        const Unit& s = units_[u];
        if (!s.enabled_2d && !s.enabled_cube && !s.coord_array && s.texture_identity &&
            !s.any_texgen()) {
            continue;
        }
        if (multitexture_) {
            glActiveTexture(GLenum(GL_TEXTURE0 + u));
            glClientActiveTexture(GLenum(GL_TEXTURE0 + u));
        }
        if (!s.texture_identity) {
            glMatrixMode(GL_TEXTURE);
            glLoadIdentity();
            glMatrixMode(GL_MODELVIEW);
        }
        glDisable(GL_TEXTURE_2D);
        if (cube_map_) {
            glDisable(GL_TEXTURE_CUBE_MAP);
        }
        for (const GLenum gen : kTexgen) {
            glDisable(gen);  // a tier that generates coordinates switches them on for its pass
        }
        glDisableClientState(GL_TEXTURE_COORD_ARRAY);
    }
    if (multitexture_) {
        glActiveTexture(GL_TEXTURE0);
        if (compat_) {
            glClientActiveTexture(GL_TEXTURE0);
        }
    }
    for (const Enable& e : enables_) {
        if (e.on && e.cap != GL_DEPTH_TEST && e.cap != GL_CULL_FACE) {
            glDisable(e.cap);  // depth and culling are set per item
        }
    }
}

void HostState::restore() const {
    for (const Enable& e : enables_) {
        set_enabled(e.cap, e.on);
    }
    for (std::size_t u = units_.size(); u-- > 0;) {
        const Unit& s = units_[u];
        if (multitexture_) {
            glActiveTexture(GLenum(GL_TEXTURE0 + u));
        }
        glBindTexture(GL_TEXTURE_2D, GLuint(s.texture_2d));
        if (cube_map_) {
            glBindTexture(GL_TEXTURE_CUBE_MAP, GLuint(s.cube_map));
        }
        if (compat_) {
            if (multitexture_) {
                glClientActiveTexture(GLenum(GL_TEXTURE0 + u));
            }
            set_enabled(GL_TEXTURE_2D, s.enabled_2d);
            if (cube_map_) {
                set_enabled(GL_TEXTURE_CUBE_MAP, s.enabled_cube);
            }
            set_client_array(GL_TEXTURE_COORD_ARRAY, s.coord_array);
            for (std::size_t c = 0; c < 4; ++c) {
                set_enabled(kTexgen[c], s.texgen[c]);
            }
            if (u == 0) {
                for (std::size_t c = 0; c < 3; ++c) {
                    glTexGeni(kTexgenCoord[c], GL_TEXTURE_GEN_MODE, s.texgen_mode[c]);
                }
            }
            if (!s.texture_identity) {
                glMatrixMode(GL_TEXTURE);
                glLoadMatrixf(s.texture_matrix);
            }
        }
    }
    if (multitexture_) {
        glActiveTexture(GLenum(active_texture_));
        if (compat_) {
            glClientActiveTexture(GLenum(client_active_texture_));
        }
    }
    for (const Enable& a : client_arrays_) {
        set_client_array(a.cap, a.on);
    }
    for (int i = 0; i < attribs_; ++i) {
        attrib_array(GLuint(i), attrib_arrays_[std::size_t(i)]);
    }
    if (glsl_) {
        glUseProgram(GLuint(program_));
    } else if (glsl_arb_) {
        glUseProgramObjectARB(GLhandleARB(program_));
    }
    if (buffers_) {
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, GLuint(element_buffer_));  // vertex array 0's
        glBindBuffer(GL_ARRAY_BUFFER, GLuint(array_buffer_));
    }
    if (vertex_arrays_) {
        glBindVertexArray(GLuint(vertex_array_));
    }
    if (blend_separate_) {
        glBlendFuncSeparate(GLenum(blend_[0]), GLenum(blend_[1]), GLenum(blend_[2]),
                            GLenum(blend_[3]));
    } else {
        glBlendFunc(GLenum(blend_[0]), GLenum(blend_[1]));
    }
    glDepthFunc(GLenum(depth_func_));
    glDepthMask(depth_mask_);
    glColorMask(color_mask_[0], color_mask_[1], color_mask_[2], color_mask_[3]);
    glCullFace(GLenum(cull_face_));
    glFrontFace(GLenum(front_face_));
    glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
    glScissor(scissor_[0], scissor_[1], scissor_[2], scissor_[3]);
    glClearColor(clear_color_[0], clear_color_[1], clear_color_[2], clear_color_[3]);
    glPixelStorei(GL_UNPACK_ALIGNMENT, unpack_alignment_);
    if (compat_) {
        glShadeModel(GLenum(shade_model_));
        glColor4fv(color_);
        glMatrixMode(GL_PROJECTION);
        glLoadMatrixf(projection_);
        glMatrixMode(GL_MODELVIEW);
        glLoadMatrixf(modelview_);
        glMatrixMode(GLenum(matrix_mode_));
    }
}

}  // namespace tangent
