// The accuracy measure behind the panel's tab and the demo's --accuracy, on the CPU: a snapshot
// owns everything its frame points at, a frame compared with its own reference has no error,
// and errors land on the material that covers the pixels.
#include <tangent/accuracy.hpp>
#include <tangent/frame_reference.hpp>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <map>

namespace {

using namespace tangent;

struct World {
    std::map<std::uint32_t, std::shared_ptr<const PreparedMesh>> meshes;
    std::map<std::uint32_t, MaterialDesc> materials;
    std::vector<LightDesc> lights = {LightDesc{}};
    std::vector<std::uint32_t> only_light = {0};
    std::vector<DrawItem> items;
    FrameDesc frame;
    World() {
        meshes[0] = prepare_mesh(make_uv_sphere(1.0f, 24, 12));
        MaterialDesc red, grey;
        red.name = "red";
        red.diffuse = {1.0f, 0.2f, 0.2f};
        grey.name = "grey";
        materials[0] = red;
        materials[1] = grey;
        for (int i = 0; i < 2; ++i) {
            DrawItem item;
            item.mesh = {0, 1};
            item.material = {std::uint32_t(i), 1};
            item.world = glm::translate(glm::dmat4(1.0), glm::dvec3(i == 0 ? -1.2 : 1.2, 0, 0));
            item.all_lights = false;
            item.lights = only_light;
            items.push_back(item);
        }
        frame.width = 160;
        frame.height = 90;
        frame.camera.view = glm::lookAt(glm::dvec3(0, 0, 6), glm::dvec3(0), glm::dvec3(0, 1, 0));
        frame.camera.projection = glm::perspective(0.8, 160.0 / 90.0, 0.1, 100.0);
        frame.lights = lights;
        frame.items = items;
    }
    std::shared_ptr<FrameSnapshot> snapshot() const {
        return FrameSnapshot::take(
            frame,
            [&](MeshHandle h) {
                auto it = meshes.find(h.index);
                return it == meshes.end() ? nullptr : it->second.get();
            },
            [&](MaterialHandle h) {
                auto it = materials.find(h.index);
                return it == materials.end() ? nullptr : &it->second;
            });
    }
};

}  // namespace

TEST(AccuracyTest, ASnapshotOwnsWhatItsFramePointsAt) {
    auto w = std::make_unique<World>();
    const auto s = w->snapshot();
    w.reset();  // the host's frame, meshes and materials are gone
    ASSERT_EQ(s->frame.items.size(), 2u);
    EXPECT_EQ(s->frame.items.data(), s->items.data());
    EXPECT_EQ(s->frame.lights.data(), s->lights.data());
    ASSERT_EQ(s->frame.items[1].lights.size(), 1u);
    EXPECT_EQ(s->frame.items[1].lights.data(), s->item_lights[1].data());
    EXPECT_EQ(s->meshes.size(), 1u);  // shared by both items, copied once
    ASSERT_NE(s->material(MaterialHandle{1, 1}), nullptr);
    EXPECT_EQ(s->material(MaterialHandle{1, 1})->name, "grey");
    EXPECT_EQ(s->material(MaterialHandle{1, 2}), nullptr);  // another generation
    EXPECT_EQ(s->mesh(MeshHandle{0, 1})->mesh.triangle_count(),
              make_uv_sphere(1.0f, 24, 12).triangle_count());
}

TEST(AccuracyTest, TheReferenceAgainstItselfHasNoErrorAndErrorsLandOnTheirMaterial) {
    const World w;
    const auto s = w.snapshot();
    const auto ref = render_accuracy_reference(*s, 160, 80, 45);
    ASSERT_TRUE(ref) << ref.error();
    EXPECT_EQ(ref->image.width, 80);
    EXPECT_EQ(ref->items.size(), std::size_t(80 * 45));
    // The reference itself, drawn at the full size: no error anywhere.
    FrameDesc full = s->frame;
    auto drawn = render_frame_reference(
        full, [&](MeshHandle h) { return s->mesh(h); },
        [&](MaterialHandle h) { return s->material(h); });
    ASSERT_TRUE(drawn);
    const auto same = compare_to_reference(*s, *ref, *drawn);
    ASSERT_TRUE(same) << same.error();
    ASSERT_EQ(same->per_material.size(), 2u);
    EXPECT_LT(same->rmse, 0.01);
    EXPECT_GT(same->per_material[0].pixels, 100u);
    // Only the left (red) sphere's half of the picture made white: its material takes the error.
    Image8 wrong = *drawn;
    for (int y = 0; y < wrong.height; ++y) {
        for (int x = 0; x < wrong.width / 2; ++x) {
            std::fill_n(wrong.at(x, y), 3, std::uint8_t(255));
        }
    }
    const auto off = compare_to_reference(*s, *ref, wrong);
    ASSERT_TRUE(off);
    for (const MaterialAccuracy& m : off->per_material) {
        if (m.name == "red") {
            EXPECT_GT(m.rmse, 0.3);
        } else {
            EXPECT_LT(m.rmse, 0.02) << m.name;
        }
    }
    EXPECT_GT(off->rmse, same->rmse);
    EXPECT_EQ(off->heat.width, 80);
    EXPECT_FALSE(compare_to_reference(*s, *ref, Image8{}));  // nothing drawn: an error
}
