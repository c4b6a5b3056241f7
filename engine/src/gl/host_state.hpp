#pragma once
// The host's GL state around Renderer::render() (DESIGN §13, the contract in renderer.hpp): what
// render() changes is read first and put back on return, so a host that owns the context finds
// its buffers, vertex array, program, texture bindings, enables, blend, depth, cull, viewport,
// scissor and pixel-store state as it left them. Only entry points the *driver* has are used
// (the supported set, never the mask: the mask emulates less, the driver still has it).
#include <tangent/capabilities.hpp>

#include <epoxy/gl.h>

#include <array>
#include <vector>

namespace tangent {

class HostState {
  public:
    // Reads the state. `units`: how many texture units the tiers may touch.
    void save(const Capabilities& driver, int units);
    // Sets what every tier starts from (vertex array 0, buffers 0, no program, unit 0, the
    // enables below off), so a host's leftovers cannot leak into Tangent's draws.
    void neutral() const;
    void restore() const;

  private:
    void attrib_array(GLuint index, bool on) const;
    struct Enable {
        GLenum cap;
        bool on;
    };
    struct Unit {
        GLint texture_2d = 0;
        GLint cube_map = 0;
        bool enabled_2d = false;  // fixed-function texturing (compatibility)
        bool enabled_cube = false;
        bool coord_array = false;  // client state of the unit
        // The unit's texture matrix (compatibility): the fixed-function tiers load KHR_texture
        // transforms there and assume identity elsewhere.
        float texture_matrix[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        bool texture_identity = true;
        // Texture coordinate generation (compatibility): S, T, R, Q switched on, and unit 0's
        // modes for S, T and R (the environment's reflection pass sets GL_REFLECTION_MAP there).
        std::array<bool, 4> texgen{};
        std::array<GLint, 3> texgen_mode{GL_EYE_LINEAR, GL_EYE_LINEAR, GL_EYE_LINEAR};
        bool any_texgen() const { return texgen[0] || texgen[1] || texgen[2] || texgen[3]; }
    };
    bool compat_ = true;
    bool multitexture_ = false, cube_map_ = false, buffers_ = false, vertex_arrays_ = false;
    bool glsl_ = false, glsl_arb_ = false, blend_separate_ = false;
    std::vector<Enable> enables_;
    std::vector<Enable> client_arrays_;  // compatibility: vertex, normal, colour arrays
    std::vector<Unit> units_;
    GLint active_texture_ = GL_TEXTURE0, client_active_texture_ = GL_TEXTURE0;
    GLint array_buffer_ = 0, element_buffer_ = 0, vertex_array_ = 0, program_ = 0;
    std::array<bool, 16> attrib_arrays_{};  // generic attribute arrays enabled on vertex array 0
    int attribs_ = 0;
    GLint blend_[4] = {GL_ONE, GL_ZERO, GL_ONE, GL_ZERO};  // src rgb, dst rgb, src a, dst a
    GLint depth_func_ = GL_LESS;
    GLboolean depth_mask_ = GL_TRUE;
    GLboolean color_mask_[4] = {GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE};
    GLint cull_face_ = GL_BACK, front_face_ = GL_CCW;
    GLint viewport_[4] = {}, scissor_[4] = {};
    GLfloat clear_color_[4] = {};
    GLint unpack_alignment_ = 4;
    GLint matrix_mode_ = GL_MODELVIEW, shade_model_ = GL_SMOOTH;
    GLfloat projection_[16] = {}, modelview_[16] = {};
    GLfloat color_[4] = {1.0f, 1.0f, 1.0f, 1.0f};
};

}  // namespace tangent
