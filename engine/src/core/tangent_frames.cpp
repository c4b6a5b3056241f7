#include <tangent/tangent_frames.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

namespace tangent {
namespace {

bool finite3(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Relative tolerances: geometry at any scale (1e-20 .. 1e20) is judged against its own size.
constexpr double kDegenerateRel = 1e-12;

glm::dvec3 dvec(glm::vec3 v) {
    return glm::dvec3(v);
}

// Unit normal, or +Z where the input is not usable.
glm::vec3 safe_normal(glm::vec3 n) {
    if (!finite3(n)) {
        return {0, 0, 1};
    }
    const glm::dvec3 d = dvec(n);
    const double len = glm::length(d);
    if (!(len > 1e-30) || !std::isfinite(len)) {
        return {0, 0, 1};
    }
    return glm::vec3(d / len);
}

// t made perpendicular to n and unit, or false when t is (numerically) parallel to n. Two
// Gram-Schmidt passes: when t is almost along n the first leaves a residue of about
// |t| (1 - |n|^2) along n, far above float rounding of the result.
bool perpendicular_unit(glm::vec3 n, glm::dvec3 t, double min_rel, glm::vec3& out) {
    const glm::dvec3 nd = glm::normalize(dvec(n));
    const double tlen = glm::length(t);
    glm::dvec3 tp = t - nd * glm::dot(nd, t);
    tp -= nd * glm::dot(nd, tp);
    const double len = glm::length(tp);
    if (!(len > min_rel * tlen) || !(len > 0.0) || !std::isfinite(len)) {
        return false;
    }
    out = glm::vec3(tp / len);
    return true;
}

struct Corner {
    std::uint32_t triangle;
    std::uint8_t slot;   // 0..2 inside the triangle
    glm::dvec3 tangent;  // angle-weighted projected direction, zero when degenerate
    int orientation;     // +1, -1, or 0 for a degenerate-UV triangle
};

// A stable key for a triangle that ignores the rotation of its corners, so sums can be taken in an
// order independent of face order.
std::array<std::uint32_t, 3> triangle_key(const std::vector<std::uint32_t>& idx, std::uint32_t t) {
    std::array<std::uint32_t, 3> k = {idx[3 * t], idx[3 * t + 1], idx[3 * t + 2]};
    std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
    return k;
}

}  // namespace

glm::vec3 any_perpendicular(glm::vec3 n) {
    n = safe_normal(n);
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    return glm::normalize(glm::vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x));
}

float sanitize_handedness(float w) {
    return (std::isfinite(w) && w < 0.0f) ? -1.0f : 1.0f;
}

namespace {

// One triangle's dP/du and its UV orientation (+1 unmirrored, -1 mirrored, 0 degenerate).
struct TriangleFrame {
    bool positions_ok = false;
    glm::dvec3 dpdu{0.0};
    int orientation = 0;
};

TriangleFrame triangle_frame(const Mesh& m, const std::uint32_t vi[3], const glm::dvec3 p[3],
                             bool have_uvs) {
    TriangleFrame f;
    const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const double scale2 = glm::dot(e1, e1) + glm::dot(e2, e2);
    const double area2 = glm::length(glm::cross(e1, e2));
    f.positions_ok = std::isfinite(area2) && area2 > kDegenerateRel * scale2 && scale2 > 0.0;
    if (!have_uvs || !f.positions_ok) {
        return f;
    }
    const glm::dvec2 uv0(m.uvs[vi[0]]), uv1(m.uvs[vi[1]]), uv2(m.uvs[vi[2]]);
    const glm::dvec2 d1 = uv1 - uv0, d2 = uv2 - uv0;
    const double det = d1.x * d2.y - d2.x * d1.y;
    const double uv_scale = glm::dot(d1, d1) + glm::dot(d2, d2);
    if (!(std::isfinite(det) && std::abs(det) > kDegenerateRel * uv_scale && uv_scale > 0.0)) {
        return f;
    }
    f.dpdu = (e1 * d2.y - e2 * d1.y) / det;
    const glm::dvec3 dpdv = (e2 * d1.x - e1 * d2.x) / det;
    // w says whether B = cross(N, T) points along -dP/dv (glTF's v runs down the image). Judged
    // against the vertex normals, so it holds whatever the winding; where they cancel, the winding
    // decides (counter-clockwise, v down: det < 0 is unmirrored).
    const glm::dvec3 navg =
        dvec(m.normals[vi[0]]) + dvec(m.normals[vi[1]]) + dvec(m.normals[vi[2]]);
    const double side = glm::dot(glm::cross(navg, f.dpdu), -dpdv);
    f.orientation =
        side != 0.0 && std::isfinite(side) ? (side > 0.0 ? 1 : -1) : (det < 0.0 ? 1 : -1);
    return f;
}

// Each corner's contribution: dP/du projected off its vertex normal, weighted by the corner angle.
void add_corners(const Mesh& m, std::uint32_t t, const std::uint32_t vi[3], const glm::dvec3 p[3],
                 const TriangleFrame& f, std::vector<std::vector<Corner>>& corners) {
    for (int k = 0; k < 3; ++k) {
        Corner c{t, std::uint8_t(k), glm::dvec3(0.0), f.orientation};
        if (f.orientation != 0) {
            const glm::dvec3 n = dvec(m.normals[vi[k]]);
            glm::dvec3 tp = f.dpdu - n * glm::dot(n, f.dpdu);
            const double len = glm::length(tp);
            const glm::dvec3 a = p[(k + 1) % 3] - p[k], b = p[(k + 2) % 3] - p[k];
            const double la = glm::length(a), lb = glm::length(b);
            if (len > 0.0 && std::isfinite(len) && la > 0.0 && lb > 0.0) {
                const double angle = std::acos(std::clamp(glm::dot(a, b) / (la * lb), -1.0, 1.0));
                c.tangent = tp / len * angle;
            }
        }
        corners[vi[k]].push_back(c);
    }
}

// A vertex used by both mirrored and unmirrored corners is split: the copy takes these corners.
struct Split {
    std::uint32_t vertex;
    glm::vec4 tangent;
    std::vector<std::pair<std::uint32_t, std::uint8_t>> corners;
};

// The tangent of vertex v from its corners (sorted so the sum does not depend on face order).
glm::vec4 resolve_vertex(const Mesh& m, std::uint32_t v, std::vector<Corner>& cs,
                         TangentReport& rep, std::vector<Split>& splits) {
    std::sort(cs.begin(), cs.end(), [&](const Corner& a, const Corner& b) {
        return triangle_key(m.indices, a.triangle) < triangle_key(m.indices, b.triangle);
    });
    glm::dvec3 sum[2] = {glm::dvec3(0.0), glm::dvec3(0.0)};  // [0] = +1, [1] = -1
    int count[2] = {0, 0};
    for (const Corner& c : cs) {
        if (c.orientation != 0) {
            const int g = c.orientation > 0 ? 0 : 1;
            sum[g] += c.tangent;
            ++count[g];
        }
    }
    const glm::vec3 n = m.normals[v];
    auto finish = [&](int g) {
        glm::vec3 t;
        if (!(glm::length(sum[g]) > 1e-12) || !perpendicular_unit(n, sum[g], 1e-9, t)) {
            // Opposing contributions cancelled, or nothing usable: any frame around N.
            ++rep.fallback_frames;
            t = any_perpendicular(n);
        }
        return glm::vec4(t, g == 0 ? 1.0f : -1.0f);
    };
    if (count[0] == 0 && count[1] == 0) {
        rep.fallback_frames += cs.empty() ? 0 : 1;
        return glm::vec4(any_perpendicular(n), 1.0f);
    }
    // Degenerate corners follow the majority (ties go to +1).
    const int major = count[1] > count[0] ? 1 : 0;
    if (count[0] == 0 || count[1] == 0) {
        return finish(major);
    }
    Split s{v, finish(1), {}};
    for (const Corner& c : cs) {
        if (c.orientation < 0 || (c.orientation == 0 && major == 1)) {
            s.corners.emplace_back(c.triangle, c.slot);
        }
    }
    splits.push_back(std::move(s));
    return finish(0);
}

void apply_splits(Mesh& m, bool have_uvs, std::vector<Split>& splits, TangentReport& rep) {
    if (have_uvs) {
        m.uvs.reserve(m.positions.size() + splits.size());
    }
    for (Split& s : splits) {
        const std::uint32_t nvtx = std::uint32_t(m.positions.size());
        m.positions.push_back(m.positions[s.vertex]);
        m.normals.push_back(m.normals[s.vertex]);
        if (have_uvs) {
            m.uvs.push_back(m.uvs[s.vertex]);
        }
        if (m.uvs1.size() == nvtx) {
            m.uvs1.push_back(m.uvs1[s.vertex]);
        }
        if (m.colors.size() == nvtx) {
            m.colors.push_back(m.colors[s.vertex]);
        }
        m.tangents.push_back(s.tangent);
        for (auto [t, slot] : s.corners) {
            m.indices[3 * t + slot] = nvtx;
        }
        ++rep.split_vertices;
        rep.split_sources.push_back(s.vertex);
    }
}

}  // namespace

TangentReport generate_tangents(Mesh& m) {
    TangentReport rep;
    const std::size_t nv = m.positions.size();
    m.normals.resize(nv, glm::vec3(0, 0, 1));
    for (glm::vec3& n : m.normals) {
        n = safe_normal(n);
    }
    const bool have_uvs = m.uvs.size() == nv;
    const std::uint32_t nt = std::uint32_t(m.indices.size() / 3);
    rep.triangles = nt;
    std::vector<std::vector<Corner>> corners(nv);
    for (std::uint32_t t = 0; t < nt; ++t) {
        const std::uint32_t vi[3] = {m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2]};
        if (vi[0] >= nv || vi[1] >= nv || vi[2] >= nv) {
            ++rep.out_of_range_indices;
            continue;
        }
        const glm::dvec3 p[3] = {dvec(m.positions[vi[0]]), dvec(m.positions[vi[1]]),
                                 dvec(m.positions[vi[2]])};
        const TriangleFrame f = triangle_frame(m, vi, p, have_uvs);
        if (!f.positions_ok) {
            ++rep.degenerate_position_triangles;
        } else if (f.orientation == 0) {
            ++rep.degenerate_uv_triangles;
        }
        add_corners(m, t, vi, p, f, corners);
    }
    std::vector<glm::vec4> tangents(nv);
    std::vector<Split> splits;
    for (std::uint32_t v = 0; v < nv; ++v) {
        tangents[v] = resolve_vertex(m, v, corners[v], rep, splits);
    }
    m.tangents = std::move(tangents);
    apply_splits(m, have_uvs, splits, rep);
    return rep;
}

std::size_t generate_smooth_normals(Mesh& m) {
    const std::size_t nv = m.positions.size();
    std::vector<glm::dvec3> acc(nv, glm::dvec3(0.0));
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const std::uint32_t i0 = m.indices[t], i1 = m.indices[t + 1], i2 = m.indices[t + 2];
        if (i0 >= nv || i1 >= nv || i2 >= nv) {
            continue;
        }
        const glm::dvec3 p0 = dvec(m.positions[i0]);
        const glm::dvec3 c = glm::cross(dvec(m.positions[i1]) - p0, dvec(m.positions[i2]) - p0);
        if (std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z)) {
            acc[i0] += c;
            acc[i1] += c;
            acc[i2] += c;
        }
    }
    m.normals.resize(nv);
    std::size_t fallbacks = 0;
    for (std::size_t v = 0; v < nv; ++v) {
        const double len = glm::length(acc[v]);
        if (len > 0.0 && std::isfinite(len)) {
            m.normals[v] = glm::vec3(acc[v] / len);
        } else {
            m.normals[v] = {0, 0, 1};
            ++fallbacks;
        }
    }
    return fallbacks;
}

void generate_flat_normals(Mesh& m) {
    Mesh out;
    const std::size_t nv = m.positions.size();
    const bool have_uvs = m.uvs.size() == nv;
    for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        const std::uint32_t idx[3] = {m.indices[t], m.indices[t + 1], m.indices[t + 2]};
        if (idx[0] >= nv || idx[1] >= nv || idx[2] >= nv) {
            continue;
        }
        const glm::dvec3 p0 = dvec(m.positions[idx[0]]);
        const glm::dvec3 c =
            glm::cross(dvec(m.positions[idx[1]]) - p0, dvec(m.positions[idx[2]]) - p0);
        const double len = glm::length(c);
        const glm::vec3 n =
            (len > 0.0 && std::isfinite(len)) ? glm::vec3(c / len) : glm::vec3(0, 0, 1);
        for (std::uint32_t i : idx) {
            out.indices.push_back(std::uint32_t(out.positions.size()));
            out.positions.push_back(m.positions[i]);
            out.normals.push_back(n);
            if (have_uvs) {
                out.uvs.push_back(m.uvs[i]);
            }
            if (m.uvs1.size() == nv) {
                out.uvs1.push_back(m.uvs1[i]);
            }
            if (m.colors.size() == nv) {
                out.colors.push_back(m.colors[i]);
            }
        }
    }
    m = std::move(out);
}

std::size_t sanitize_frames(Mesh& m) {
    const std::size_t nv = m.positions.size();
    m.normals.resize(nv, glm::vec3(0, 0, 1));
    m.tangents.resize(nv, glm::vec4(0.0f));
    std::size_t repaired = 0;
    for (std::size_t v = 0; v < nv; ++v) {
        bool fixed = false;
        const glm::vec3 n = safe_normal(m.normals[v]);
        fixed |= !finite3(m.normals[v]) || std::abs(glm::length(m.normals[v]) - 1.0f) > 1e-3f;
        m.normals[v] = n;
        glm::vec4& t = m.tangents[v];
        const float w = sanitize_handedness(t.w);
        fixed |= w != t.w;
        const glm::vec3 txyz(t);
        glm::vec3 unit;
        // Parallel to N (or zero): the projection keeps almost nothing of the input.
        if (finite3(txyz) && perpendicular_unit(n, dvec(txyz), 1e-6, unit)) {
            fixed |= glm::length(glm::dvec3(unit) - glm::normalize(dvec(txyz))) > 1e-3;
            t = glm::vec4(unit, w);
        } else {
            t = glm::vec4(any_perpendicular(n), w);
            fixed = true;
        }
        repaired += fixed ? 1 : 0;
    }
    return repaired;
}

TangentBasis make_tangent_basis(glm::dvec3 t, glm::dvec3 b, glm::dvec3 n) {
    TangentBasis basis;
    basis.to_object = glm::dmat3(t, b, n);
    const double det = glm::determinant(basis.to_object);
    const double scale = glm::length(t) * glm::length(b) * glm::length(n);
    if (!std::isfinite(det) || !(std::abs(det) > 1e-12 * scale)) {
        const glm::vec3 nn = safe_normal(glm::vec3(n));
        const glm::dvec3 tt = dvec(any_perpendicular(nn));
        basis.to_object = glm::dmat3(tt, glm::cross(dvec(nn), tt), dvec(nn));
    }
    basis.to_tangent = glm::inverse(basis.to_object);
    return basis;
}

}  // namespace tangent
