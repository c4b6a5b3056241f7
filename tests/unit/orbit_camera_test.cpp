// The orbit camera and view picking (pure CPU).
#include <tangent/frame_prep.hpp>
#include <tangent/frame_reference.hpp>
#include <tangent/mesh.hpp>
#include <tangent/orbit_camera.hpp>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>

using namespace tangent;

TEST(OrbitCameraTest, FromCameraReproducesTheView) {
    CameraDesc c;
    c.view = glm::lookAt(glm::dvec3(1.0, 2.0, 9.0), glm::dvec3(0.0, 0.5, 0.0), glm::dvec3(0, 1, 0));
    c.projection = glm::perspective(0.7, 16.0 / 9.0, 0.1, 100.0);
    const OrbitCamera o = OrbitCamera::from_camera(c, 5.0);
    EXPECT_NEAR(o.fov_y, 0.7, 1e-12);
    EXPECT_NEAR(o.distance, 5.0, 1e-12);
    const glm::dvec3 eye(glm::inverse(c.view)[3]);
    EXPECT_NEAR(glm::length(o.eye() - eye), 0.0, 1e-9);
    const CameraDesc back = o.camera(16.0 / 9.0);
    for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
            EXPECT_NEAR(back.view[i][j], c.view[i][j], 1e-9) << i << "," << j;
        }
    }
}

TEST(OrbitCameraTest, DragTurnsAroundTheTargetAndStopsShortOfThePoles) {
    OrbitCamera o;
    o.target = {1.0, 0.0, 0.0};
    o.distance = 4.0;
    // A drag of the viewport's full height turns by pi: from +Z to -Z.
    o.rotate(720.0, 0.0, 720);
    EXPECT_NEAR(o.eye().z, -4.0, 1e-9);
    EXPECT_NEAR(glm::length(o.eye() - o.target), 4.0, 1e-9);
    o.rotate(0.0, 1e6, 720);
    EXPECT_LT(o.pitch, 3.14159265358979 / 2.0);
    EXPECT_TRUE(std::isfinite(glm::length(o.camera(1.0).view[0])));
    o.rotate(NAN, INFINITY, 720);  // ignored
    EXPECT_TRUE(std::isfinite(o.yaw) && std::isfinite(o.pitch));
}

TEST(OrbitCameraTest, WheelZoomsWithinLimits) {
    OrbitCamera o;
    o.distance = 10.0;
    o.zoom(1.0);
    EXPECT_NEAR(o.distance, 9.0, 1e-12);
    o.zoom(-2.0);
    EXPECT_NEAR(o.distance, 10.0 / 0.9, 1e-9);
    o.zoom(1e9);
    EXPECT_EQ(o.distance, o.min_distance);
    o.zoom(-1e9);
    EXPECT_EQ(o.distance, o.max_distance);
    o.zoom(NAN);
    EXPECT_EQ(o.distance, o.max_distance);
}

TEST(PickTest, ThePixelsRayFindsTheNearestItem) {
    auto mesh = prepare_mesh(make_uv_sphere(1.0f, 24, 12));
    MaterialDesc a, b;
    std::vector<DrawItem> items(2);
    items[0].mesh = {0, 1};
    items[0].material = {0, 1};
    items[0].world = glm::translate(glm::dmat4(1.0), glm::dvec3(-2.0, 0.0, 0.0));
    items[1].mesh = {0, 1};
    items[1].material = {1, 1};
    items[1].world = glm::translate(glm::dmat4(1.0), glm::dvec3(2.0, 0.0, 0.0));
    FrameDesc f;
    f.width = 200;
    f.height = 100;
    f.camera.view = glm::lookAt(glm::dvec3(0, 0, 10), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    f.camera.projection = glm::perspective(0.6, 2.0, 0.1, 100.0);
    f.items = items;
    auto meshes = [&](MeshHandle) { return mesh.get(); };
    auto materials = [&](MaterialHandle h) { return h.index == 0 ? &a : &b; };
    // Project each sphere's centre and pick there.
    for (std::size_t i = 0; i < 2; ++i) {
        const glm::dvec4 c =
            f.camera.projection * f.camera.view * items[i].world * glm::dvec4(0.0, 0.0, 0.0, 1.0);
        const double x = (c.x / c.w * 0.5 + 0.5) * f.width;
        const double y = (0.5 - c.y / c.w * 0.5) * f.height;
        const auto hit = pick_item(f, meshes, materials, x, y);
        ASSERT_TRUE(hit) << i;
        EXPECT_EQ(hit->item, i);
        EXPECT_EQ(hit->material.index, items[i].material.index);
        // Along the ray from the near plane (0.1 in front of the eye, ~0.102 along this ray) to
        // the sphere's front; 24 segments flatten it by up to 1 - cos(pi / 24) = 0.0086.
        const double expected =
            glm::length(glm::dvec3(items[i].world[3]) - glm::dvec3(0, 0, 10)) - 1.0 - 0.102;
        EXPECT_NEAR(hit->distance, expected, 0.02);
    }
    EXPECT_FALSE(pick_item(f, meshes, materials, 100.0, 5.0)) << "background";
    EXPECT_FALSE(pick_item(f, meshes, materials, -1.0, 50.0));
    EXPECT_FALSE(pick_item(f, meshes, materials, 1e9, 50.0));
}
