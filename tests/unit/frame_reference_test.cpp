// The CPU reference's ray casts: Embree's BVH against the brute-force oracle on the cases that
// matter (culling, mirrored items, double-sided, MASK holes, BLEND layers), and a real asset's
// triangle count in reach.
#include <tangent/frame_reference.hpp>
#include <tangent/mesh.hpp>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <map>

namespace {

using namespace tangent;

struct World {
    std::map<std::uint32_t, std::shared_ptr<const PreparedMesh>> meshes;
    std::map<std::uint32_t, MaterialDesc> materials;
    std::vector<LightDesc> lights;
    std::vector<DrawItem> items;
    FrameDesc frame;

    void add(std::uint32_t mesh, std::uint32_t material, glm::dmat4 world) {
        DrawItem item;
        item.mesh = {mesh, 1};
        item.material = {material, 1};
        item.world = world;
        items.push_back(item);
    }
    void finish(int w, int h, glm::dvec3 eye = {0.5, 0.4, 6}, glm::dvec3 at = glm::dvec3(0.0),
                double fov_y = 0.8) {
        LightDesc l;
        l.position = {2.0, 3.0, 5.0};
        lights = {l};
        frame.width = w;
        frame.height = h;
        frame.camera.view = glm::lookAt(eye, at, glm::dvec3(0, 1, 0));
        frame.camera.projection = glm::perspective(fov_y, double(w) / h, 0.1, 100.0);
        frame.lights = lights;
        frame.items = items;
        frame.ambient = glm::vec3(0.1f);
    }
    Result<Image8> reference(bool brute_force, std::vector<std::int32_t>* hits) const {
        FrameReferenceDesc d;
        d.brute_force = brute_force;
        d.hit_items = hits;
        return render_frame_reference(
            frame,
            [&](MeshHandle h) {
                auto it = meshes.find(h.index);
                return it == meshes.end() ? nullptr : it->second.get();
            },
            [&](MaterialHandle h) {
                auto it = materials.find(h.index);
                return it == materials.end() ? nullptr : &it->second;
            },
            d);
    }
};

std::shared_ptr<const Image8> holes() {
    auto img = std::make_shared<Image8>();
    img->width = img->height = 8;
    img->channels = 4;
    for (int i = 0; i < 64; ++i) {
        const bool hole = ((i % 8) / 2 + (i / 8) / 2) % 2 == 0;
        img->pixels.insert(img->pixels.end(), {200, 180, 90, std::uint8_t(hole ? 0 : 255)});
    }
    return img;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// Spheres (one mirrored by a negative scale), a double-sided plane seen from behind, a MASK plane
// with holes and a BLEND pane in front: Embree's image and per-pixel items are the brute force's.
TEST(FrameReferenceTest, EmbreeHitsWhatTheBruteForceHits) {
    World w;
    w.meshes[0] = prepare_mesh(make_uv_sphere(1.0f, 32, 16));
    w.meshes[1] = prepare_mesh(make_plane(2.0f, 6));
    MaterialDesc plain, two_sided, mask, blend;
    plain.diffuse = {0.9f, 0.4f, 0.3f};
    plain.specular = glm::vec3(0.4f);
    two_sided.double_sided = true;
    mask.alpha_mode = AlphaMode::Mask;
    mask.diffuse_texture = holes();
    blend.alpha_mode = AlphaMode::Blend;
    blend.alpha = 0.5f;
    blend.diffuse = {0.2f, 0.4f, 0.9f};
    w.materials = {{0, plain}, {1, two_sided}, {2, mask}, {3, blend}};
    w.add(0, 0, glm::translate(glm::dmat4(1.0), glm::dvec3(-1.5, 0, -1)));
    w.add(
        0, 0,
        glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(1.5, 0, -1)), glm::dvec3(-1, 1, 1)));
    // Facing away from the eye: drawn only because it is double-sided.
    w.add(1, 1,
          glm::rotate(glm::translate(glm::dmat4(1.0), glm::dvec3(0, -1.6, -2)), 3.1,
                      glm::dvec3(0, 1, 0)));
    w.add(1, 2, glm::translate(glm::dmat4(1.0), glm::dvec3(0, 0.8, 0.5)));
    w.add(
        1, 3,
        glm::scale(glm::translate(glm::dmat4(1.0), glm::dvec3(-0.6, -0.4, 1.5)), glm::dvec3(0.6)));
    w.finish(200, 120);
    std::vector<std::int32_t> brute_items, bvh_items;
    const auto brute = w.reference(true, &brute_items);
    const auto bvh = w.reference(false, &bvh_items);
    ASSERT_TRUE(brute) << brute.error();
    ASSERT_TRUE(bvh) << bvh.error();
    ASSERT_EQ(brute_items.size(), bvh_items.size());
    std::size_t same = 0, covered = 0;
    for (std::size_t i = 0; i < brute_items.size(); ++i) {
        same += brute_items[i] == bvh_items[i];
        covered += brute_items[i] >= 0;
    }
    const ImageErrors e = compare_images(*bvh, *brute);
    if (const char* dir = std::getenv("TANGENT_REFERENCE_SHOTS")) {
        EXPECT_TRUE(save_image(*bvh, std::string(dir) + "/embree_cases.png"));
    }
    std::printf("Embree vs brute force: %zu of %zu pixels name the same item, RMSE %.5f\n", same,
                brute_items.size(), e.rmse);
    EXPECT_GT(covered, brute_items.size() / 5);  // a fifth of the view: not an empty scene
    EXPECT_GE(double(same), 0.999 * double(brute_items.size()));
    EXPECT_LT(e.rmse, 0.003);
    // Each case is in the picture: every item is the first hit somewhere.
    for (std::int32_t item = 0; item < 5; ++item) {
        EXPECT_NE(std::find(bvh_items.begin(), bvh_items.end(), item), bvh_items.end()) << item;
    }
}

// A real asset's size: 50k triangles at 640x360 (the brute force refuses it: 4e9 pixels x
// triangles by default). Timed and printed, not asserted (machines are noisy; README).
TEST(FrameReferenceTest, AFiftyThousandTriangleModelIsInReach) {
    World w;
    w.meshes[0] = prepare_mesh(make_uv_sphere(1.5f, 250, 100));  // 2 x 250 x 100 = 50,000
    ASSERT_GE(w.meshes[0]->mesh.triangle_count(), 49000u);
    MaterialDesc m;
    m.diffuse = {0.8f, 0.7f, 0.5f};
    m.specular = glm::vec3(0.3f);
    w.materials[0] = m;
    w.add(0, 0, glm::dmat4(1.0));
    w.finish(640, 360);
    EXPECT_FALSE(w.reference(true, nullptr));  // refused by the brute force
    const auto t0 = std::chrono::steady_clock::now();
    const auto img = w.reference(false, nullptr);
    const double ms = ms_since(t0);
    ASSERT_TRUE(img) << img.error();
    std::printf("reference, 50k triangles at 640x360 through Embree: %.0f ms\n", ms);
    // The sphere is drawn: its centre pixel is lit, a corner is the clear colour.
    const std::uint8_t* c = img->at(320, 180);
    EXPECT_GT(c[0] + c[1] + c[2], 150);
    const std::uint8_t* corner = img->at(0, 0);
    EXPECT_EQ(corner[0], std::uint8_t(std::lround(w.frame.clear_color.r * 255.0)));
}

// A finely divided plane filling the view: no ray slips through the edges its triangles share
// (single-precision candidates, re-tested in doubles, must not both be rejected).
TEST(FrameReferenceTest, NoRaySlipsThroughSharedEdges) {
    World w;
    w.meshes[0] = prepare_mesh(make_plane(2.0f, 8));
    MaterialDesc m;
    m.diffuse = glm::vec3(1.0f);
    w.materials[0] = m;
    w.add(0, 0, glm::dmat4(1.0));
    w.finish(160, 160, {0.0, 0.0, 2.5}, {0.0, 0.0, 0.0}, 0.6);  // head on: the pixel grid lines
                                                                // up with the quads' edges
    std::vector<std::int32_t> items;
    const auto img = w.reference(false, &items);
    ASSERT_TRUE(img) << img.error();
    const std::size_t holes = std::size_t(std::count(items.begin(), items.end(), -1));
    EXPECT_EQ(holes, 0u);
}
