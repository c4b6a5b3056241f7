// glTF alphaMode BLEND in every tier: blended panes over an opaque plane, against the CPU
// reference's front-to-back compositing, and drawn back to front whatever the frame's order.
#include "headless_gl.hpp"

#include <tangent/frame_reference.hpp>
#include <tangent/mesh.hpp>
#include <tangent/scene.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

using tangent::Tier;

namespace {

constexpr int kW = 160, kH = 120;
constexpr Tier kTiers[] = {Tier::PerPixel, Tier::Dot3, Tier::Gouraud};

tangent::MaterialDesc opaque(glm::vec3 colour) {
    tangent::MaterialDesc m;
    m.name = "back";
    m.diffuse = colour;
    m.specular = glm::vec3(0.3f);
    m.shininess = 16.0f;
    return m;
}

// A pane whose coverage runs from 0 at its left edge to 1 at its right (the texture's alpha) times
// `alpha`.
tangent::MaterialDesc pane(glm::vec3 colour, float alpha) {
    auto img = std::make_shared<tangent::Image8>();
    img->width = 16, img->height = 4, img->channels = 4;
    for (int y = 0; y < 4; ++y) {
        for (int x = 0; x < 16; ++x) {
            img->pixels.insert(img->pixels.end(), {230, 230, 230, std::uint8_t(x * 17)});
        }
    }
    tangent::MaterialDesc m;
    m.name = "pane";
    m.diffuse = colour;
    m.diffuse_texture = img;
    m.alpha_mode = tangent::AlphaMode::Blend;
    m.alpha = alpha;
    m.specular = glm::vec3(0.2f);
    m.shininess = 32.0f;
    return m;
}

struct Layer {
    tangent::MaterialDesc material;
    double z = 0.0;  // the plane's offset towards the eye
    float size = 2.0f;
};

struct Drawn {
    tangent::Image8 image, reference;
};

// The layers as items in the given order, lit and seen from (0.3, 0.2, 3).
Drawn draw(Tier tier, const std::vector<Layer>& layers, glm::vec3 ambient = glm::vec3(0.1f)) {
    testutil::HeadlessGl gl({kW, kH});
    EXPECT_TRUE(gl.ctx);
    Drawn d;
    if (!gl.ctx) {
        return d;
    }
    auto r = gl.renderer_for(tier);
    tangent::Scene scene;
    for (const Layer& l : layers) {
        const auto plane = tangent::prepare_mesh(tangent::make_plane(l.size, 4), "plane");
        const tangent::NodeHandle n = scene.create_node({}, l.material.name);
        EXPECT_TRUE(scene.set_trs(n, {{0, 0, l.z}, {1, 0, 0, 0}, {1, 1, 1}}));
        EXPECT_TRUE(scene.set_mesh(n, plane, r->add_mesh(plane), r->add_material(l.material)));
    }
    const tangent::NodeHandle lamp = scene.create_node({}, "lamp");
    EXPECT_TRUE(scene.set_trs(lamp, {{0.5, 0.8, 2.5}, {1, 0, 0, 0}, {1, 1, 1}}));
    EXPECT_TRUE(scene.set_light(lamp, tangent::SceneLight{}));
    const tangent::NodeHandle eye = scene.create_node({}, "eye");
    EXPECT_TRUE(scene.set_trs(eye, {{0.3, 0.2, 3.0}, {1, 0, 0, 0}, {1, 1, 1}}));
    EXPECT_TRUE(scene.set_camera(eye, {}));
    scene.update();
    tangent::FrameDesc f = scene.frame(kW, kH);
    f.ambient = ambient;
    r->render(f);
    d.image = gl.ctx->read_pixels();
    d.reference = testutil::reference_of(f, *r);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    static int shot = 0;
    const std::string name =
        "blend_" + std::to_string(shot++) + "_" + std::string(tangent::tier_name(tier));
    testutil::save_if_asked("TANGENT_BLEND_SHOTS", name, d.image);
    testutil::save_if_asked("TANGENT_BLEND_SHOTS", name + "_reference", d.reference);
    return d;
}

double rmse(const tangent::Image8& a, const tangent::Image8& b) {
    return tangent::compare_images(a, b).rmse;
}

double budget(Tier t) {
    switch (t) {
        case Tier::PerPixel:
            return 0.012;
        case Tier::Dot3:
            return 0.03;
        default:
            return 0.05;
    }
}

}  // namespace

// A pane with a coverage ramp over an opaque plane: each tier composites it as the reference does
// (within its budget), and the result is neither the plane alone nor the pane drawn opaque.
TEST(AlphaBlendGLTest, ABlendedPaneCompositesOverWhatIsBehindAsTheReferenceDoes) {
    const Layer back{opaque({0.9f, 0.3f, 0.2f}), -0.5, 6.0f};  // fills the view
    Layer over{pane({0.2f, 0.4f, 0.9f}, 0.8f), 0.0, 1.6f};
    Layer solid = over;
    solid.material.alpha_mode = tangent::AlphaMode::Opaque;
    for (Tier tier : kTiers) {
        SCOPED_TRACE(std::string(tangent::tier_name(tier)));
        const Drawn blended = draw(tier, {back, over});
        const Drawn alone = draw(tier, {back});
        const Drawn drawn_opaque = draw(tier, {back, solid});
        const double err = rmse(blended.image, blended.reference);
        std::printf("%s: blended pane vs reference %.4f (plane alone %.4f, opaque pane %.4f)\n",
                    std::string(tangent::tier_name(tier)).c_str(), err,
                    rmse(blended.image, alone.image), rmse(blended.image, drawn_opaque.image));
        EXPECT_LT(err, budget(tier));
        EXPECT_GT(rmse(blended.image, alone.image), 0.03);
        EXPECT_GT(rmse(blended.image, drawn_opaque.image), 0.03);
        EXPECT_GT(rmse(blended.reference, drawn_opaque.reference), 0.03);
    }
}

// Two overlapping blended panes listed near one first: drawn back to front, the same image as the
// frame listing them far one first, and as the reference.
TEST(AlphaBlendGLTest, BlendedItemsAreDrawnBackToFrontWhateverTheFrameOrder) {
    const Layer back{opaque({0.8f, 0.8f, 0.8f}), -0.6, 6.0f};
    const Layer far_pane{pane({0.9f, 0.2f, 0.1f}, 0.7f), 0.0, 1.6f};
    Layer near_pane{pane({0.1f, 0.3f, 0.9f}, 0.6f), 0.4, 1.2f};
    near_pane.material.name = "near";
    for (Tier tier : kTiers) {
        SCOPED_TRACE(std::string(tangent::tier_name(tier)));
        const Drawn near_first = draw(tier, {near_pane, back, far_pane});
        const Drawn far_first = draw(tier, {back, far_pane, near_pane});
        const double err = rmse(near_first.image, near_first.reference);
        std::printf("%s: two panes listed near first vs far first %.4f, vs reference %.4f\n",
                    std::string(tangent::tier_name(tier)).c_str(),
                    rmse(near_first.image, far_first.image), err);
        EXPECT_LT(rmse(near_first.image, far_first.image), 0.002);
        EXPECT_LT(err, budget(tier));
    }
}
