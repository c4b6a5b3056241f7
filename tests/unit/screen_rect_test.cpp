// tangent::screen_rect: the pixels an item's bounds can cover, for the alpha the renderer restores.
#include <tangent/frame_prep.hpp>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <limits>

namespace {

using tangent::Viewport;

tangent::CameraDesc looking_down_z(double distance) {
    tangent::CameraDesc c;
    c.view = glm::lookAt(glm::dvec3(0.0, 0.0, distance), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    c.projection = glm::perspective(glm::radians(90.0), 1.0, 0.1, 100.0);
    return c;
}

tangent::Aabb unit_box() {
    return {glm::dvec3(-1.0), glm::dvec3(1.0), true};
}

}  // namespace

// A box in the middle of a 90-degree view at distance 5 has its near face (z = 1, 4 away) spanning
// NDC [-1/4, 1/4]: on 200 pixels, 75..125, rounded out by a pixel.
TEST(ScreenRectTest, ACentredBoxCoversItsProjectionAndAPixelMore) {
    const Viewport v{0, 0, 200, 200};
    const Viewport r = tangent::screen_rect(unit_box(), glm::dmat4(1.0), looking_down_z(5.0), v);
    EXPECT_EQ(r.x, 74);
    EXPECT_EQ(r.y, 74);
    EXPECT_EQ(r.width, 52);
    EXPECT_EQ(r.height, 52);
    // Moved right by its world matrix, and inside a viewport that starts at x = 100.
    const glm::dmat4 right = glm::translate(glm::dmat4(1.0), glm::dvec3(2.0, 0.0, 0.0));
    const Viewport half{100, 0, 200, 200};
    const Viewport moved = tangent::screen_rect(unit_box(), right, looking_down_z(5.0), half);
    EXPECT_GT(moved.x, r.x + 100);
    EXPECT_LE(moved.x + moved.width, half.x + half.width);
    EXPECT_EQ(moved.height, r.height);
}

TEST(ScreenRectTest, OffScreenIsEmptyAndPartlyOnScreenIsClipped) {
    const Viewport v{0, 0, 200, 200};
    const glm::dmat4 far_left = glm::translate(glm::dmat4(1.0), glm::dvec3(-30.0, 0.0, 0.0));
    const Viewport gone = tangent::screen_rect(unit_box(), far_left, looking_down_z(5.0), v);
    EXPECT_TRUE(gone.width == 0 || gone.height == 0);
    const glm::dmat4 edge = glm::translate(glm::dmat4(1.0), glm::dvec3(-4.5, 0.0, 0.0));
    const Viewport clipped = tangent::screen_rect(unit_box(), edge, looking_down_z(5.0), v);
    EXPECT_EQ(clipped.x, 0);
    EXPECT_GT(clipped.width, 0);
    EXPECT_LT(clipped.width, 100);
}

// Whatever cannot be projected safely gets the whole viewport: a corner behind the eye, invalid
// bounds, a NaN in the world matrix.
TEST(ScreenRectTest, WhatCannotBeToldGetsTheWholeViewport) {
    const Viewport v{10, 20, 300, 100};
    auto whole = [&](const Viewport& r) {
        return r.x == v.x && r.y == v.y && r.width == v.width && r.height == v.height;
    };
    EXPECT_TRUE(whole(tangent::screen_rect(unit_box(), glm::dmat4(1.0), looking_down_z(0.5), v)));
    EXPECT_TRUE(
        whole(tangent::screen_rect(tangent::Aabb{}, glm::dmat4(1.0), looking_down_z(5), v)));
    glm::dmat4 bad(1.0);
    bad[3][0] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(whole(tangent::screen_rect(unit_box(), bad, looking_down_z(5.0), v)));
}

TEST(ScreenRectTest, UnionHoldsBothAndIgnoresEmpty) {
    const Viewport a{10, 10, 20, 20}, b{50, 5, 10, 10}, empty{0, 0, 0, 0};
    const Viewport u = tangent::rect_union(a, b);
    EXPECT_EQ(u.x, 10);
    EXPECT_EQ(u.y, 5);
    EXPECT_EQ(u.width, 50);
    EXPECT_EQ(u.height, 25);
    const Viewport same = tangent::rect_union(empty, a);
    EXPECT_EQ(same.x, a.x);
    EXPECT_EQ(same.width, a.width);
    EXPECT_EQ(tangent::rect_union(a, empty).height, a.height);
}
