#pragma once
// The GL state the tiers' passes change, set through one place (DOOM 3's GL_State idea): a pass
// says what it needs, what is already so is not sent again, and the renderer puts the defaults
// back once per item (reset()), so no pass restores state by hand.
#include <epoxy/gl.h>

namespace tangent {

class GlState {
  public:
    // Blending on with this function, or off.
    void blend(GLenum src, GLenum dst);
    void no_blend();
    void color_mask(bool rgb, bool alpha);
    void depth(GLenum func, bool write);
    // Back to the defaults every tier starts from: no blend, all colour channels, LESS with writes.
    void reset();
    // Forget what is known (the host or another library may have changed it): the next call sends.
    void invalidate() { known_ = false; }

  private:
    void sync();
    bool known_ = false;
    bool blend_ = false;
    GLenum src_ = GL_ONE, dst_ = GL_ZERO;
    bool rgb_ = true, alpha_ = true;
    GLenum depth_func_ = GL_LESS;
    bool depth_write_ = true;
};

}  // namespace tangent
