#pragma once
// Node animations as glTF defines them (translation, rotation, scale; STEP, LINEAR, CUBICSPLINE),
// evaluated on the CPU and applied to the scene graph. Pure CPU (core): what moves is only the
// animated nodes, so effects on demand hold (only their (node, light) pairs are recomputed).
#include <tangent/result.hpp>
#include <tangent/scene.hpp>

#include <glm/glm.hpp>

#include <span>
#include <string>
#include <vector>

namespace tangent {

enum class AnimationPath : std::uint8_t { Translation, Rotation, Scale };
enum class Interpolation : std::uint8_t { Step, Linear, CubicSpline };

struct AnimationChannel {
    int node = -1;  // the target, an index into the owner's node list
    AnimationPath path = AnimationPath::Translation;
    Interpolation interpolation = Interpolation::Linear;
    std::vector<float> times;  // seconds, strictly increasing
    // 3 floats per key (4 for rotation, x y z w); CUBICSPLINE: in-tangent, value, out-tangent.
    std::vector<float> values;
};

struct Animation {
    std::string name;
    std::vector<AnimationChannel> channels;
    double duration() const;  // the last key time over all channels (0 without keys)
};

// One error naming `what` when the channel breaks glTF's rules: no keys, times not finite or not
// strictly increasing, a value count that does not match the times, a target outside
// [0, node_count). Ok otherwise.
Status validate_channel(const AnimationChannel& c, std::size_t node_count, const std::string& what);

// The channel's value at time t (clamped to its first and last keys): xyz for translation and
// scale, a unit quaternion (x, y, z, w as glm::dquat) for rotation, slerped along the shorter
// arc for LINEAR (the glTF spec's rule) and normalized after a CUBICSPLINE Hermite step.
glm::dvec3 sample_vector(const AnimationChannel& c, double t);
glm::dquat sample_rotation(const AnimationChannel& c, double t);

// `base` with every channel of `a` applied at time t; `touched[i]` set for the nodes it animates.
// base.size() is the node count; channels outside it were refused by validate_channel.
void pose_at(const Animation& a, double t, std::span<const Trs> base, std::vector<Trs>& pose,
             std::vector<bool>& touched);

}  // namespace tangent
