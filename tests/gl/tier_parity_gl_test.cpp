// Tier parity (issue 29): where perpixel is right, dot3 and gouraud draw the same thing within
// what their approximations cost. A double-sided plane seen and lit from its back: perpixel flips
// the shading normal; dot3 draws the back faces apart with the tangent-space vectors negated.
#include "headless_gl.hpp"

#include <tangent/mesh.hpp>
#include <tangent/renderer.hpp>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

namespace {

constexpr int kW = 160, kH = 120;

// The plane (in XY, facing +Z) from behind, lit from behind; `tier` and perpixel.
struct Pair {
    tangent::Image8 tier, perpixel;
    tangent::FrameStats stats;
};
Pair back_of_a_plane(tangent::Tier tier, bool double_sided) {
    testutil::HeadlessGl gl({kW, kH});
    Pair out;
    if (!gl.ctx) {
        ADD_FAILURE() << "no context";
        return out;
    }
    for (const tangent::Tier t : {tangent::Tier::PerPixel, tier}) {
        auto r = gl.renderer_for(t);
        tangent::DrawItem item;
        item.mesh = r->add_mesh(tangent::make_plane(2.0f, 8));
        tangent::MaterialDesc m;
        m.name = "board";
        m.diffuse = glm::vec3(0.8f, 0.7f, 0.5f);
        m.specular = glm::vec3(0.3f);
        m.shininess = 16.0f;
        m.double_sided = double_sided;
        item.material = r->add_material(m);
        tangent::LightDesc light;
        light.position = {0.6, 0.8, -2.0};
        tangent::FrameDesc f;
        f.width = kW;
        f.height = kH;
        f.clear_color = glm::vec3(0.0f);
        f.camera.view =
            glm::lookAt(glm::dvec3(0.3, 0.5, -2.2), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
        f.camera.projection = glm::perspective(0.9, double(kW) / kH, 0.1, 20.0);
        f.items = std::span(&item, 1);
        f.lights = std::span(&light, 1);
        out.stats = r->render(f);
        (t == tier ? out.tier : out.perpixel) = gl.ctx->read_pixels();
        EXPECT_TRUE(tangent::drain_gl_errors().empty());
    }
    return out;
}

double mean(const tangent::Image8& img) {
    double sum = 0.0;
    for (std::size_t i = 0; i < img.pixels.size(); i += 4) {
        sum += img.pixels[i] + img.pixels[i + 1] + img.pixels[i + 2];
    }
    return sum / (3.0 * 255.0 * double(img.pixels.size() / 4));
}

}  // namespace

// dot3 measured 0.0050 (black, RMSE 0.55, before its back faces were drawn apart); gouraud, by
// GL_LIGHT_MODEL_TWO_SIDE, 0.0034.
TEST(TierParityGLTest, TheFixedFunctionTiersLightADoubleSidedBackFaceAsPerpixelDoes) {
    for (const tangent::Tier tier : {tangent::Tier::Dot3, tangent::Tier::Gouraud}) {
        const std::string name(tangent::tier_name(tier));
        const Pair p = back_of_a_plane(tier, true);
        testutil::save_if_asked("TANGENT_TEST_SHOTS", "parity_back_" + name, p.tier);
        testutil::save_if_asked("TANGENT_TEST_SHOTS", "parity_back_perpixel", p.perpixel);
        const double rmse = tangent::compare_images(p.tier, p.perpixel).rmse;
        std::printf("double-sided plane from its back: %s mean %.3f, perpixel %.3f, RMSE %.4f\n",
                    name.c_str(), mean(p.tier), mean(p.perpixel), rmse);
        EXPECT_GT(mean(p.perpixel), 0.1) << name;  // lit: the plane covers most of the view
        EXPECT_GT(mean(p.tier), 0.8 * mean(p.perpixel)) << name;
        EXPECT_LT(rmse, 0.03) << name;
    }
    // Single-sided, the back is culled in both: nothing drawn.
    const Pair culled = back_of_a_plane(tangent::Tier::Dot3, false);
    EXPECT_LT(mean(culled.tier), 0.01);
    EXPECT_LT(mean(culled.perpixel), 0.01);
}
