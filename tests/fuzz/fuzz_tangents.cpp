// libFuzzer target: tangent-frame generation and mesh preparation on arbitrary geometry (floats and
// indices straight from the bytes: NaN, inf, degenerate and out-of-range all welcome). Every frame
// that comes out must be finite and unit, whatever went in.
#include <tangent/frame_prep.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 4) {
        return 0;
    }
    const std::size_t nv = std::min<std::size_t>(data[0] % 64 + 1, (size - 4) / 32 + 1);
    tangent::Mesh m;
    auto f = [&](std::size_t i) {
        float v = 0.0f;
        if (4 + 4 * (i + 1) <= size) {
            std::memcpy(&v, data + 4 + 4 * i, 4);
        }
        return v;
    };
    for (std::size_t v = 0; v < nv; ++v) {
        m.positions.emplace_back(f(8 * v), f(8 * v + 1), f(8 * v + 2));
        m.normals.emplace_back(f(8 * v + 3), f(8 * v + 4), f(8 * v + 5));
        m.uvs.emplace_back(f(8 * v + 6), f(8 * v + 7));
    }
    for (std::size_t i = 1; i < 4 && i < size; ++i) {
        for (std::size_t k = i; k < size; k += 7) {
            m.indices.push_back(data[k] % (nv + 2));  // some out of range
        }
    }
    const auto p = tangent::prepare_mesh(m, "fuzz");
    for (std::size_t v = 0; v < p->mesh.vertex_count(); ++v) {
        const glm::vec4 t = p->mesh.tangents[v];
        const glm::vec3 n = p->mesh.normals[v];
        if (!std::isfinite(t.x + t.y + t.z + n.x + n.y + n.z) ||
            std::abs(glm::length(glm::vec3(t)) - 1.0f) > 1e-3f ||
            std::abs(glm::length(n) - 1.0f) > 1e-3f || (t.w != 1.0f && t.w != -1.0f)) {
            std::abort();  // a frame that is not finite and unit is a finding
        }
    }
    return 0;
}
