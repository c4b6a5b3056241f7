#include "subdivide.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace tangent {

namespace {

template <class T>
void append_midpoint(std::vector<T>& v, std::uint32_t a, std::uint32_t b) {
    if (!v.empty()) {
        v.push_back((v[a] + v[b]) * 0.5f);
    }
}

// One level: the midpoint vertex of each edge, made once.
Mesh split_once(const Mesh& in) {
    Mesh m = in;
    m.lods.clear();
    m.indices.clear();
    std::unordered_map<std::uint64_t, std::uint32_t> midpoints;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
        const std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
        const auto [it, fresh] = midpoints.try_emplace(key, std::uint32_t(m.positions.size()));
        if (fresh) {
            append_midpoint(m.positions, a, b);
            append_midpoint(m.uvs, a, b);
            append_midpoint(m.uvs1, a, b);
            append_midpoint(m.colors, a, b);
            if (!m.normals.empty()) {
                const glm::vec3 n = m.normals[a] + m.normals[b];
                const float l = glm::length(n);
                m.normals.push_back(l > 1e-20f ? n / l : m.normals[a]);
            }
            if (!m.tangents.empty()) {
                const glm::vec3 t = glm::vec3(m.tangents[a]) + glm::vec3(m.tangents[b]);
                const float l = glm::length(t);
                m.tangents.emplace_back(l > 1e-20f ? t / l : glm::vec3(m.tangents[a]),
                                        m.tangents[a].w);
            }
        }
        return it->second;
    };
    m.indices.reserve(in.indices.size() * 4);
    for (std::size_t t = 0; t + 2 < in.indices.size(); t += 3) {
        const std::uint32_t a = in.indices[t], b = in.indices[t + 1], c = in.indices[t + 2];
        const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        for (const std::uint32_t i : {a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca}) {
            m.indices.push_back(i);
        }
    }
    return m;
}

}  // namespace

Mesh subdivide_mesh(const Mesh& m, int levels) {
    Mesh out = m;
    out.lods.clear();
    for (int k = 0; k < levels; ++k) {
        out = split_once(out);
    }
    return out;
}

double half_vector_spread(double edge, double light_distance, double eye_distance) {
    const double floor = 1e-9;
    const double s =
        0.5 * (edge / std::max(light_distance, floor) + edge / std::max(eye_distance, floor));
    return std::min(s, 3.14159265358979323846);
}

int subdivision_levels(double spread, std::size_t triangles) {
    int levels = 0;
    while (spread > kMaxHalfVectorSpread && levels < kMaxSubdivisionLevels &&
           triangles * 4 <= kMaxSubdividedTriangles) {
        spread *= 0.5;
        triangles *= 4;
        ++levels;
    }
    return levels;
}

double longest_edge(const Mesh& m) {
    double longest = 0.0;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        for (int e = 0; e < 3; ++e) {
            const std::uint32_t a = m.indices[t + std::size_t(e)];
            const std::uint32_t b = m.indices[t + std::size_t((e + 1) % 3)];
            if (a < m.positions.size() && b < m.positions.size()) {
                longest = std::max(longest, double(glm::length(m.positions[a] - m.positions[b])));
            }
        }
    }
    return longest;
}

}  // namespace tangent
