#include <tangent/animation.hpp>

#include <algorithm>
#include <cmath>

namespace tangent {

namespace {

int components(const AnimationChannel& c) {
    return c.path == AnimationPath::Rotation ? 4 : 3;
}

// Key k's value (CUBICSPLINE: the middle of its three), `part` 0 in-tangent, 1 value, 2 out.
glm::dvec4 key(const AnimationChannel& c, std::size_t k, int part = 1) {
    const int n = components(c);
    const std::size_t stride =
        std::size_t(n) * (c.interpolation == Interpolation::CubicSpline ? 3 : 1);
    const std::size_t at =
        k * stride + (c.interpolation == Interpolation::CubicSpline ? std::size_t(part * n) : 0);
    glm::dvec4 v(0.0);
    for (int i = 0; i < n; ++i) {
        v[i] = c.values[at + std::size_t(i)];
    }
    return v;
}

// The interval of t: keys k and k + 1 with s in [0, 1) between them; k = last and s = 0 past the
// end.
struct Span {
    std::size_t k = 0;
    double s = 0.0;
    double dt = 0.0;
};

Span span_of(const AnimationChannel& c, double t) {
    const std::size_t n = c.times.size();
    if (n < 2 || !(t > c.times.front())) {
        return {};
    }
    if (t >= c.times.back()) {
        return {n - 1, 0.0, 0.0};
    }
    const auto it = std::upper_bound(c.times.begin(), c.times.end(), float(t));
    const std::size_t k = std::size_t(it - c.times.begin()) - 1;
    const double dt = double(c.times[k + 1]) - c.times[k];
    return {k, std::clamp((t - c.times[k]) / dt, 0.0, 1.0), dt};
}

glm::dvec4 sample(const AnimationChannel& c, double t) {
    const Span sp = span_of(c, t);
    if (sp.dt == 0.0 || c.interpolation == Interpolation::Step) {
        return key(c, sp.k);
    }
    const glm::dvec4 a = key(c, sp.k), b = key(c, sp.k + 1);
    if (c.interpolation == Interpolation::Linear) {
        return glm::mix(a, b, sp.s);
    }
    const double s = sp.s, s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * a + sp.dt * (s3 - 2 * s2 + s) * key(c, sp.k, 2) +
           (-2 * s3 + 3 * s2) * b + sp.dt * (s3 - s2) * key(c, sp.k + 1, 0);
}

glm::dquat quat(glm::dvec4 v) {
    const glm::dquat q(v.w, v.x, v.y, v.z);
    const double l = glm::length(q);
    return l > 1e-12 ? q / l : glm::dquat(1.0, 0.0, 0.0, 0.0);
}

}  // namespace

double Animation::duration() const {
    double d = 0.0;
    for (const AnimationChannel& c : channels) {
        if (!c.times.empty()) {
            d = std::max(d, double(c.times.back()));
        }
    }
    return d;
}

Status validate_channel(const AnimationChannel& c, std::size_t node_count,
                        const std::string& what) {
    if (c.node < 0 || std::size_t(c.node) >= node_count) {
        return Error{what + ": target node " + std::to_string(c.node) + " out of range (" +
                     std::to_string(node_count) + " nodes)"};
    }
    if (c.times.empty()) {
        return Error{what + ": no keyframes"};
    }
    for (std::size_t k = 0; k < c.times.size(); ++k) {
        if (!std::isfinite(c.times[k]) || (k > 0 && !(c.times[k] > c.times[k - 1]))) {
            return Error{what + ": input time " + std::to_string(k) + " (" +
                         std::to_string(c.times[k]) + ") is not finite and after the one before"};
        }
    }
    const std::size_t want = c.times.size() * std::size_t(components(c)) *
                             (c.interpolation == Interpolation::CubicSpline ? 3 : 1);
    if (c.values.size() != want) {
        return Error{what + ": " + std::to_string(c.values.size()) + " output values for " +
                     std::to_string(c.times.size()) + " keyframes (expected " +
                     std::to_string(want) + ")"};
    }
    for (float v : c.values) {
        if (!std::isfinite(v)) {
            return Error{what + ": an output value is NaN or infinite"};
        }
    }
    return Ok{};
}

glm::dvec3 sample_vector(const AnimationChannel& c, double t) {
    return glm::dvec3(sample(c, t));
}

glm::dquat sample_rotation(const AnimationChannel& c, double t) {
    const Span sp = span_of(c, t);
    if (c.interpolation != Interpolation::Linear || sp.dt == 0.0) {
        return quat(sample(c, t));  // STEP, a key, or CUBICSPLINE normalized
    }
    glm::dquat a = quat(key(c, sp.k)), b = quat(key(c, sp.k + 1));
    if (glm::dot(a, b) < 0.0) {
        b = -b;  // the shorter arc
    }
    return glm::normalize(glm::slerp(a, b, sp.s));
}

void pose_at(const Animation& a, double t, std::span<const Trs> base, std::vector<Trs>& pose,
             std::vector<bool>& touched) {
    pose.assign(base.begin(), base.end());
    touched.assign(base.size(), false);
    for (const AnimationChannel& c : a.channels) {
        if (c.node < 0 || std::size_t(c.node) >= base.size()) {
            continue;
        }
        Trs& p = pose[std::size_t(c.node)];
        switch (c.path) {
            case AnimationPath::Translation:
                p.translation = sample_vector(c, t);
                break;
            case AnimationPath::Rotation:
                p.rotation = sample_rotation(c, t);
                break;
            case AnimationPath::Scale:
                p.scale = sample_vector(c, t);
                break;
        }
        touched[std::size_t(c.node)] = true;
    }
}

}  // namespace tangent
