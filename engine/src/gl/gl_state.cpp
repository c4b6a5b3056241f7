#include "gl_state.hpp"

namespace tangent {

void GlState::sync() {
    if (known_) {
        return;
    }
    glDisable(GL_BLEND);
    glBlendFunc(GL_ONE, GL_ZERO);
    glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    *this = GlState{};
    known_ = true;
}

void GlState::blend(GLenum src, GLenum dst) {
    sync();
    if (!blend_) {
        glEnable(GL_BLEND);
        blend_ = true;
    }
    if (src != src_ || dst != dst_) {
        glBlendFunc(src, dst);
        src_ = src;
        dst_ = dst;
    }
}

void GlState::no_blend() {
    sync();
    if (blend_) {
        glDisable(GL_BLEND);
        blend_ = false;
    }
}

void GlState::color_mask(bool rgb, bool alpha) {
    sync();
    if (rgb != rgb_ || alpha != alpha_) {
        const GLboolean c = rgb ? GL_TRUE : GL_FALSE;
        glColorMask(c, c, c, alpha ? GL_TRUE : GL_FALSE);
        rgb_ = rgb;
        alpha_ = alpha;
    }
}

void GlState::depth(GLenum func, bool write) {
    sync();
    if (func != depth_func_) {
        glDepthFunc(func);
        depth_func_ = func;
    }
    if (write != depth_write_) {
        glDepthMask(write ? GL_TRUE : GL_FALSE);
        depth_write_ = write;
    }
}

void GlState::reset() {
    no_blend();
    color_mask(true, true);
    depth(GL_LESS, true);
}

}  // namespace tangent
