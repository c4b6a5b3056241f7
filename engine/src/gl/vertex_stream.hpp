#pragma once
// Vertex data for contexts without client arrays (core profiles): one vertex array object, one
// array buffer and one element buffer, refilled (orphaned, then written) for every draw. What
// client arrays cost the driver, in buffer objects. The static buffers of the scale work (DESIGN
// §12) build on this: a mesh whose data did not change would skip the refill.
#include <epoxy/gl.h>

#include <cstdint>
#include <span>

namespace tangent {

class VertexStream {
  public:
    struct Attribute {
        GLuint location = 0;
        int components = 3;
        std::span<const float> data;  // empty: the attribute array is off (its constant value)
    };
    // Binds the stream's vertex array object and buffers, fills them and draws the triangles.
    // Leaves the vertex array object bound (the renderer restores the host's after the frame).
    void draw_triangles(std::span<const Attribute> attributes,
                        std::span<const std::uint32_t> indices);
    void release();
    int buffers() const { return vao_ ? 2 : 0; }
    int vertex_arrays() const { return vao_ ? 1 : 0; }

  private:
    GLuint vao_ = 0;
    GLuint vertices_ = 0;
    GLuint indices_ = 0;
};

}  // namespace tangent
