// Tier parity (issue 29): where perpixel is right, dot3 and gouraud draw the same thing within
// what their approximations cost. A double-sided plane seen and lit from its back: perpixel flips
// the shading normal; dot3 draws the back faces apart with the tangent-space vectors negated.
// Maps on TEXCOORD_1 beside a base colour on TEXCOORD_0: the fixed-function tiers draw them with
// their own set (a bake cannot move texels between sets).
#include "headless_gl.hpp"

#include <tangent/environment.hpp>
#include <tangent/map_image.hpp>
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
Pair back_of_a_plane(tangent::Tier tier, bool double_sided, bool environment = false) {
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
        if (environment) {
            f.environment = testutil::prepared_studio(*r, 32);
        }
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
    // Under an environment too: the back faces' environment with their normals negated (with the
    // front's, n.v < 0 made Fresnel 1, a full mirror: RMSE 0.090 in both tiers; now 0.003).
    for (const tangent::Tier tier : {tangent::Tier::Dot3, tangent::Tier::Gouraud}) {
        const Pair p = back_of_a_plane(tier, true, true);
        const double rmse = tangent::compare_images(p.tier, p.perpixel).rmse;
        std::printf("double-sided plane from its back under the studio: %s RMSE %.4f\n",
                    std::string(tangent::tier_name(tier)).c_str(), rmse);
        EXPECT_LT(rmse, 0.03) << tangent::tier_name(tier);
        EXPECT_EQ(p.stats.environment_items, 1u);  // once, for both sides
    }
    // Single-sided, the back is culled in both: nothing drawn.
    const Pair culled = back_of_a_plane(tangent::Tier::Dot3, false);
    EXPECT_LT(mean(culled.tier), 0.01);
    EXPECT_LT(mean(culled.perpixel), 0.01);
}

namespace {

// A w x w image of `f(u, v)` (RGB or grey).
std::shared_ptr<tangent::Image8> painted(int w, int channels, glm::vec3 (*f)(float, float)) {
    auto img = std::make_shared<tangent::Image8>();
    img->width = img->height = w;
    img->channels = channels;
    img->pixels.resize(std::size_t(w * w * channels));
    for (int y = 0; y < w; ++y) {
        for (int x = 0; x < w; ++x) {
            const glm::vec3 c = f((x + 0.5f) / float(w), (y + 0.5f) / float(w));
            for (int k = 0; k < channels; ++k) {
                img->pixels[std::size_t((y * w + x) * channels + k)] =
                    std::uint8_t(std::clamp(c[k], 0.0f, 1.0f) * 255.0f + 0.5f);
            }
        }
    }
    return img;
}

// A plane facing the camera whose TEXCOORD_1 is TEXCOORD_0 turned a quarter and mirrored, a base
// colour map on set 0 and `occlusion` and/or `emissive` maps on set 1, under an ambient.
tangent::Image8 two_sets(tangent::Tier tier, bool occlusion, bool emissive,
                         bool emissive_map = true) {
    testutil::HeadlessGl gl({kW, kH});
    if (!gl.ctx) {
        ADD_FAILURE() << "no context";
        return {};
    }
    auto r = gl.renderer_for(tier);
    tangent::Mesh plane = tangent::make_plane(2.0f, 4);
    for (const glm::vec2 uv : plane.uvs) {
        plane.uvs1.emplace_back(uv.y, uv.x);
    }
    tangent::DrawItem item;
    item.mesh = r->add_mesh(std::move(plane));
    tangent::MaterialDesc m;
    m.name = "two sets";
    m.specular = glm::vec3(0.0f);
    m.diffuse_texture =
        painted(32, 3, [](float u, float) { return glm::vec3(0.4f + 0.5f * u, 0.6f, 0.5f); });
    if (occlusion) {
        m.occlusion_texture =
            painted(32, 1, [](float u, float) { return glm::vec3(u < 0.5f ? 0.2f : 1.0f); });
        m.occlusion_uv.texcoord = 1;
    }
    if (emissive) {
        m.emissive = emissive_map ? glm::vec3(1.0f, 0.8f, 0.3f) : glm::vec3(0.2f, 0.1f, 0.0f);
        if (emissive_map) {
            m.emissive_texture = painted(32, 3, [](float u, float v) {
                return glm::vec3(u > 0.6f && v < 0.4f ? 1.0f : 0.0f);
            });
            m.emissive_uv.texcoord = 1;
        }
    }
    item.material = r->add_material(m);
    tangent::LightDesc light;
    light.position = {0.0, 0.0, 3.0};
    light.intensity = 0.3f;
    tangent::FrameDesc f;
    f.width = kW;
    f.height = kH;
    f.ambient = glm::vec3(0.6f);
    f.camera.view = glm::lookAt(glm::dvec3(0, 0, 2.6), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    f.camera.projection = glm::perspective(0.8, double(kW) / kH, 0.1, 20.0);
    f.items = std::span(&item, 1);
    f.lights = std::span(&light, 1);
    r->render(f);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    return gl.ctx->read_pixels();
}

}  // namespace

// Before, both maps were baked into the base colour's TEXCOORD_0 space: the occlusion's dark half
// and the emissive patch fell on the wrong side of the plane (RMSE 0.124, 0.224 and 0.331 against
// perpixel, in both tiers); now 0.002.
TEST(TierParityGLTest, MapsOnTexcoord1AreDrawnWithTheirOwnSetInEveryTier) {
    for (const auto& [occlusion, emissive] :
         {std::pair(true, false), std::pair(false, true), std::pair(true, true)}) {
        const tangent::Image8 perpixel = two_sets(tangent::Tier::PerPixel, occlusion, emissive);
        for (const tangent::Tier tier : {tangent::Tier::Dot3, tangent::Tier::Gouraud}) {
            const std::string name(tangent::tier_name(tier));
            const tangent::Image8 img = two_sets(tier, occlusion, emissive);
            const double rmse = tangent::compare_images(img, perpixel).rmse;
            std::printf("TEXCOORD_1 %s%s, %s: RMSE %.4f against perpixel\n",
                        occlusion ? "occlusion" : "", emissive ? " emissive" : "", name.c_str(),
                        rmse);
            testutil::save_if_asked(
                "TANGENT_TEST_SHOTS",
                "parity_uv1_" + name + (occlusion ? "_ao" : "") + (emissive ? "_e" : ""), img);
            EXPECT_LT(rmse, 0.03) << name << " " << occlusion << emissive;
        }
    }
    // A constant emissive beside an occlusion map on the other set: not darkened by the ao.
    const tangent::Image8 perpixel = two_sets(tangent::Tier::PerPixel, true, true, false);
    for (const tangent::Tier tier : {tangent::Tier::Dot3, tangent::Tier::Gouraud}) {
        const double rmse =
            tangent::compare_images(two_sets(tier, true, true, false), perpixel).rmse;
        std::printf("TEXCOORD_1 occlusion and a constant emissive, %s: RMSE %.4f\n",
                    std::string(tangent::tier_name(tier)).c_str(), rmse);
        EXPECT_LT(rmse, 0.03) << tangent::tier_name(tier);
    }
}

namespace {

// A shiny board of two large triangles, a point light close over one corner's tile, in `tier`.
struct Board {
    tangent::Image8 image;
    tangent::FrameStats stats, again;
};
Board board(tangent::Tier tier, bool subdivide) {
    testutil::HeadlessGl gl({kW, kH});
    Board out;
    if (!gl.ctx) {
        ADD_FAILURE() << "no context";
        return out;
    }
    tangent::RendererDesc d;
    d.mask.technique = tier;
    d.dot3_subdivide = subdivide;
    auto r = gl.renderer(d);
    tangent::DrawItem item;
    item.mesh = r->add_mesh(tangent::make_plane(4.0f, 1));
    tangent::MaterialDesc m;
    m.name = "gold tile";
    m.diffuse = glm::vec3(0.15f, 0.12f, 0.05f);
    m.specular = glm::vec3(0.9f, 0.7f, 0.3f);
    m.shininess = 32.0f;
    item.material = r->add_material(m);
    tangent::LightDesc light;
    light.position = {-1.2, 1.0, 0.6};
    tangent::FrameDesc f;
    f.width = kW;
    f.height = kH;
    f.clear_color = glm::vec3(0.0f);
    f.camera.view = glm::lookAt(glm::dvec3(0.0, -1.5, 4.0), glm::dvec3(0.0), glm::dvec3(0, 1, 0));
    f.camera.projection = glm::perspective(0.9, double(kW) / kH, 0.1, 20.0);
    f.items = std::span(&item, 1);
    f.lights = std::span(&light, 1);
    out.stats = r->render(f);
    out.image = gl.ctx->read_pixels();
    out.again = r->render(f);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    return out;
}

}  // namespace

// Per-vertex half vectors interpolated across a two-triangle board with the light near smear its
// highlight over the whole board in dot3; drawn from a subdivided copy (the half vectors at a
// triangle's corners within 0.2 rad) it sits where perpixel puts it.
TEST(TierParityGLTest, Dot3DrawsABoardWithANearLightFromASubdividedCopy) {
    const Board perpixel = board(tangent::Tier::PerPixel, true);
    const Board smeared = board(tangent::Tier::Dot3, false);
    const Board fine = board(tangent::Tier::Dot3, true);
    testutil::save_if_asked("TANGENT_TEST_SHOTS", "parity_board_perpixel", perpixel.image);
    testutil::save_if_asked("TANGENT_TEST_SHOTS", "parity_board_dot3_smeared", smeared.image);
    testutil::save_if_asked("TANGENT_TEST_SHOTS", "parity_board_dot3", fine.image);
    const double before = tangent::compare_images(smeared.image, perpixel.image).rmse;
    const double after = tangent::compare_images(fine.image, perpixel.image).rmse;
    std::printf(
        "board under a near light, dot3 against perpixel: RMSE %.4f whole, %.4f from the "
        "subdivided copy (%zu triangles)\n",
        before, after, fine.stats.subdivided_triangles);
    EXPECT_EQ(smeared.stats.subdivided_items, 0u);
    EXPECT_EQ(perpixel.stats.subdivided_items, 0u);  // perpixel needs none
    EXPECT_EQ(fine.stats.subdivided_items, 1u);
    EXPECT_GT(fine.stats.subdivided_triangles, 2u);
    EXPECT_EQ(fine.again.subdivided_triangles, fine.stats.subdivided_triangles);
    EXPECT_LT(after, 0.5 * before);
}
