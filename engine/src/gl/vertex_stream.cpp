#include "vertex_stream.hpp"

namespace tangent {

void VertexStream::draw_triangles(std::span<const Attribute> attributes,
                                  std::span<const std::uint32_t> indices) {
    if (!vao_) {
        glGenVertexArrays(1, &vao_);
        glGenBuffers(1, &vertices_);
        glGenBuffers(1, &indices_);
    }
    glBindVertexArray(vao_);
    glBindBuffer(GL_ARRAY_BUFFER, vertices_);
    GLsizeiptr total = 0;
    for (const Attribute& a : attributes) {
        total += GLsizeiptr(a.data.size_bytes());
    }
    glBufferData(GL_ARRAY_BUFFER, total, nullptr, GL_STREAM_DRAW);  // orphan last draw's data
    GLintptr offset = 0;
    for (const Attribute& a : attributes) {
        if (a.data.empty()) {
            glDisableVertexAttribArray(a.location);
            continue;
        }
        glBufferSubData(GL_ARRAY_BUFFER, offset, GLsizeiptr(a.data.size_bytes()), a.data.data());
        glVertexAttribPointer(a.location, a.components, GL_FLOAT, GL_FALSE, 0,
                              reinterpret_cast<const void*>(offset));
        glEnableVertexAttribArray(a.location);
        offset += GLintptr(a.data.size_bytes());
    }
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, indices_);  // vertex array object state
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size_bytes()), indices.data(),
                 GL_STREAM_DRAW);
    glDrawElements(GL_TRIANGLES, GLsizei(indices.size()), GL_UNSIGNED_INT, nullptr);
}

void VertexStream::release() {
    if (vao_) {
        glDeleteVertexArrays(1, &vao_);
        glDeleteBuffers(1, &vertices_);
        glDeleteBuffers(1, &indices_);
        vao_ = vertices_ = indices_ = 0;
    }
}

}  // namespace tangent
