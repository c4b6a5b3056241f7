// glTF node animations (tangent/animation.hpp): the spec's interpolations, clamping, the shorter
// arc for rotations, and the channel rules bad files break.
#include <tangent/animation.hpp>

#include <gtest/gtest.h>
#include <glm/gtc/quaternion.hpp>

#include <cmath>

using tangent::AnimationChannel;
using tangent::AnimationPath;
using tangent::Interpolation;

namespace {

AnimationChannel translation(Interpolation mode, std::vector<float> times,
                             std::vector<float> values) {
    AnimationChannel c;
    c.node = 0;
    c.path = AnimationPath::Translation;
    c.interpolation = mode;
    c.times = std::move(times);
    c.values = std::move(values);
    return c;
}

}  // namespace

TEST(AnimationTest, StepLinearAndClampingFollowTheSpec) {
    const auto lin = translation(Interpolation::Linear, {1, 3}, {0, 0, 0, 4, 2, -2});
    EXPECT_EQ(tangent::sample_vector(lin, 0.0), glm::dvec3(0.0));  // before the first key
    EXPECT_EQ(tangent::sample_vector(lin, 2.0), glm::dvec3(2, 1, -1));
    EXPECT_EQ(tangent::sample_vector(lin, 9.0), glm::dvec3(4, 2, -2));  // after the last
    const auto step = translation(Interpolation::Step, {1, 3}, {0, 0, 0, 4, 2, -2});
    EXPECT_EQ(tangent::sample_vector(step, 2.9), glm::dvec3(0.0));
    EXPECT_EQ(tangent::sample_vector(step, 3.0), glm::dvec3(4, 2, -2));
}

// CUBICSPLINE keys are (in-tangent, value, out-tangent); tangents scale by the interval. Zero
// tangents give the smoothstep between the values; a tangent of 1 unit/s over a 2 s interval with
// equal values bulges by dt/4 * (s - 2 s^2 + s^3) at s = 1/2.
TEST(AnimationTest, CubicSplineIsTheSpecsHermite) {
    const auto flat = translation(Interpolation::CubicSpline, {0, 1},
                                  {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, 0, 0});
    EXPECT_NEAR(tangent::sample_vector(flat, 0.25).x, 2.0 * (3 * 0.0625 - 2 * 0.015625), 1e-9);
    const auto bulge = translation(Interpolation::CubicSpline, {0, 2},
                                   {0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
    EXPECT_NEAR(tangent::sample_vector(bulge, 1.0).x, 2.0 * (0.125 - 0.5 + 0.5), 1e-9);
}

// LINEAR rotations slerp along the shorter arc: keys q and -q' (the same rotation as q') must
// not spin the long way round.
TEST(AnimationTest, RotationsSlerpTheShorterWay) {
    AnimationChannel c;
    c.node = 0;
    c.path = AnimationPath::Rotation;
    const glm::dquat a = glm::angleAxis(0.0, glm::dvec3(0, 1, 0));
    const glm::dquat b = -glm::angleAxis(glm::radians(90.0), glm::dvec3(0, 1, 0));
    c.times = {0, 1};
    c.values = {float(a.x), float(a.y), float(a.z), float(a.w),
                float(b.x), float(b.y), float(b.z), float(b.w)};
    const glm::dquat mid = tangent::sample_rotation(c, 0.5);
    EXPECT_NEAR(glm::length(mid), 1.0, 1e-9);
    EXPECT_NEAR(glm::degrees(glm::angle(mid)), 45.0, 1e-3);
    const glm::dvec3 x = mid * glm::dvec3(1, 0, 0);
    EXPECT_NEAR(x.z, -std::sin(glm::radians(45.0)), 1e-6);  // +45 about Y, not -135
}

TEST(AnimationTest, PoseTouchesOnlyTheAnimatedNodes) {
    tangent::Animation a;
    auto c = translation(Interpolation::Linear, {0, 1}, {0, 0, 0, 2, 0, 0});
    c.node = 2;
    a.channels.push_back(c);
    EXPECT_EQ(a.duration(), 1.0);
    std::vector<tangent::Trs> base(4), pose;
    base[1].translation = {5, 5, 5};
    std::vector<bool> touched;
    tangent::pose_at(a, 0.5, base, pose, touched);
    EXPECT_EQ(touched, (std::vector<bool>{false, false, true, false}));
    EXPECT_EQ(pose[2].translation, glm::dvec3(1, 0, 0));
    EXPECT_EQ(pose[1].translation, glm::dvec3(5, 5, 5));
}

TEST(AnimationTest, BrokenChannelsAreOneErrorNamingWhatIsWrong) {
    const struct {
        AnimationChannel c;
        const char* says;
    } cases[] = {
        {translation(Interpolation::Linear, {0, 0}, {0, 0, 0, 1, 1, 1}), "input time 1"},
        {translation(Interpolation::Linear, {1, 0.5}, {0, 0, 0, 1, 1, 1}), "input time 1"},
        {translation(Interpolation::Linear, {0, std::nanf("")}, {0, 0, 0, 1, 1, 1}),
         "input time 1"},
        {translation(Interpolation::Linear, {0, 1}, {0, 0, 0, 1}), "4 output values"},
        {translation(Interpolation::CubicSpline, {0, 1}, {0, 0, 0, 1, 1, 1}), "expected 18"},
        {translation(Interpolation::Linear, {}, {}), "no keyframes"},
        {translation(Interpolation::Linear, {0, 1}, {0, 0, 0, 1, std::nanf(""), 1}), "NaN"},
    };
    for (const auto& k : cases) {
        auto st = tangent::validate_channel(k.c, 1, "a.gltf: animation 0 channel 0");
        ASSERT_FALSE(st) << k.says;
        EXPECT_NE(st.error().find(k.says), std::string::npos) << st.error();
        EXPECT_EQ(st.error().rfind("a.gltf: animation 0 channel 0: ", 0), 0u) << st.error();
    }
    auto far = translation(Interpolation::Linear, {0, 1}, {0, 0, 0, 1, 1, 1});
    far.node = 7;
    auto st = tangent::validate_channel(far, 3, "x");
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().find("target node 7 out of range (3 nodes)"), std::string::npos);
}
