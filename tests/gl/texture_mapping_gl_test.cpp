// Textures as glTF reads them (TextureMapping): KHR_texture_transform, sampler wrap modes and
// TEXCOORD_1, in every tier; and COLOR_0, which multiplies the base colour. Each test draws two
// meshes that must look the same, one through the mapping and one with the mapping already applied
// to its coordinates, and checks that the mapping changed something (so the equality is not two
// untextured planes).
#include "headless_gl.hpp"

#include <tangent/frame_reference.hpp>
#include <tangent/mesh.hpp>
#include <tangent/pbr.hpp>
#include <tangent/scene.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

using tangent::Tier;
using tangent::Wrap;

namespace {

constexpr int kW = 160, kH = 160;
constexpr Tier kTiers[] = {Tier::PerPixel, Tier::Dot3, Tier::Gouraud};

// 16x16: red along x, green along y, blue a 4x4-texel checker: every texel tells where it is.
std::shared_ptr<const tangent::Image8> pattern() {
    auto img = std::make_shared<tangent::Image8>();
    img->width = img->height = 16;
    img->channels = 3;
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 16; ++x) {
            img->pixels.insert(img->pixels.end(),
                               {std::uint8_t(x * 16 + 8), std::uint8_t(y * 16 + 8),
                                std::uint8_t((x / 4 + y / 4) % 2 ? 230 : 20)});
        }
    }
    return img;
}

tangent::MaterialDesc textured(const tangent::TextureMapping& map) {
    tangent::MaterialDesc m;
    m.name = "mapped";
    m.diffuse = glm::vec3(1.0f);
    m.diffuse_texture = pattern();
    m.diffuse_uv = map;
    return m;
}

struct Drawn {
    tangent::Image8 image, reference;
};

// `mesh` facing +Z at the origin in `tier`, lit from and seen from (0, 0, 2.5).
Drawn draw(Tier tier, tangent::Mesh mesh, const tangent::MaterialDesc& m) {
    testutil::HeadlessGl gl({kW, kH});
    EXPECT_TRUE(gl.ctx);
    Drawn d;
    if (!gl.ctx) {
        return d;
    }
    auto r = gl.renderer_for(tier);
    const auto prepared = tangent::prepare_mesh(std::move(mesh), "mesh");
    tangent::Scene scene;
    EXPECT_TRUE(scene.set_mesh(scene.create_node({}, "mesh"), prepared, r->add_mesh(prepared),
                               r->add_material(m)));
    const tangent::NodeHandle lamp = scene.create_node({}, "lamp");
    EXPECT_TRUE(scene.set_trs(lamp, {{0, 0, 2.5}, {1, 0, 0, 0}, {1, 1, 1}}));
    EXPECT_TRUE(scene.set_light(lamp, tangent::SceneLight{}));
    const tangent::NodeHandle eye = scene.create_node({}, "eye");
    EXPECT_TRUE(scene.set_trs(eye, {{0, 0, 2.5}, {1, 0, 0, 0}, {1, 1, 1}}));
    EXPECT_TRUE(scene.set_camera(eye, {}));
    scene.update();
    const tangent::FrameDesc& f = scene.frame(kW, kH);
    r->render(f);
    d.image = gl.ctx->read_pixels();
    d.reference = testutil::reference_of(f, *r);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    return d;
}

double rmse(const tangent::Image8& a, const tangent::Image8& b) {
    return tangent::compare_images(a, b).rmse;
}

// The plane with `f` applied to each vertex's coordinates.
template <class F>
tangent::Mesh plane_with_uvs(int divisions, F f) {
    tangent::Mesh m = tangent::make_plane(2.0f, divisions);
    for (glm::vec2& uv : m.uvs) {
        uv = glm::vec2(f(glm::dvec2(uv)));
    }
    return m;
}

// Two draws that must agree, in every tier and in the reference; `apart` must not (the mapping
// matters). Budgets: the fixed-function tiers interpolate the same per-vertex coordinates either
// way (one 8-bit step of rounding); perpixel transforms per pixel what the other interpolates.
void expect_same(const char* what, tangent::Mesh a_mesh, const tangent::MaterialDesc& a,
                 tangent::Mesh b_mesh, const tangent::MaterialDesc& b, tangent::Mesh apart_mesh,
                 const tangent::MaterialDesc& apart) {
    for (Tier tier : kTiers) {
        SCOPED_TRACE(std::string(what) + " in " + std::string(tangent::tier_name(tier)));
        const Drawn da = draw(tier, a_mesh, a), db = draw(tier, b_mesh, b);
        const Drawn dx = draw(tier, apart_mesh, apart);
        std::printf(
            "%s, %s: mapped vs applied %.4f, vs unmapped %.4f, references %.4f, "
            "vs its reference %.4f\n",
            what, std::string(tangent::tier_name(tier)).c_str(), rmse(da.image, db.image),
            rmse(dx.image, db.image), rmse(da.reference, db.reference),
            rmse(da.image, da.reference));
        const std::string shot = what + std::string("_") + std::string(tangent::tier_name(tier));
        testutil::save_if_asked("TANGENT_MAPPING_SHOTS", shot + "_mapped", da.image);
        testutil::save_if_asked("TANGENT_MAPPING_SHOTS", shot + "_applied", db.image);
        testutil::save_if_asked("TANGENT_MAPPING_SHOTS", shot + "_reference", da.reference);
        EXPECT_LT(rmse(da.image, db.image), 0.01);
        EXPECT_GT(rmse(dx.image, db.image), 0.05);
        EXPECT_LT(rmse(da.reference, db.reference), 0.01);
        if (tier == Tier::PerPixel) {  // the reference reads the mapping as the shader does
            EXPECT_LT(rmse(da.image, da.reference), 0.02);
        }
    }
}

}  // namespace

// KHR_texture_transform: offset, rotation and scale through the mapping render as the same
// transform applied to the mesh's coordinates (REPEAT, the coordinates leaving [0, 1]).
TEST(TextureMappingGLTest, ATextureTransformRendersAsPreTransformedCoordinates) {
    tangent::TextureMapping map;
    map.offset = {0.3f, -0.2f};
    map.rotation = 0.5f;
    map.scale = {1.5f, 0.75f};
    expect_same("transform", tangent::make_plane(2.0f, 8), textured(map),
                plane_with_uvs(8, [&](glm::dvec2 uv) { return map.apply(uv); }), textured({}),
                tangent::make_plane(2.0f, 8), textured({}));
}

// CLAMP_TO_EDGE on coordinates from -1 to 2 renders as the coordinates clamped to [0, 1] per
// vertex (the grid has vertices at 0 and 1, so the clamp is linear on every quad); REPEAT does
// not.
TEST(TextureMappingGLTest, ClampRendersAsClampedCoordinates) {
    auto spread = [](glm::dvec2 uv) { return uv * 3.0 - 1.0; };
    tangent::TextureMapping clamp;
    clamp.wrap_s = clamp.wrap_t = Wrap::ClampToEdge;
    expect_same("clamp", plane_with_uvs(3, spread), textured(clamp),
                plane_with_uvs(3, [&](glm::dvec2 uv) { return glm::clamp(spread(uv), 0.0, 1.0); }),
                textured(clamp), plane_with_uvs(3, spread), textured({}));
}

// MIRRORED_REPEAT on coordinates from -1 to 2 renders as the coordinates mirrored per vertex:
// 1 - |u| on [-1, 0], u on [0, 1], 2 - u on [1, 2].
TEST(TextureMappingGLTest, MirroredRepeatRendersAsMirroredCoordinates) {
    auto spread = [](glm::dvec2 uv) { return uv * 3.0 - 1.0; };
    auto mirror = [](double u) { return u < 0.0 ? -u : (u > 1.0 ? 2.0 - u : u); };
    tangent::TextureMapping mirrored, clamp;
    mirrored.wrap_s = mirrored.wrap_t = Wrap::MirroredRepeat;
    clamp.wrap_s = clamp.wrap_t = Wrap::ClampToEdge;
    expect_same("mirrored", plane_with_uvs(3, spread), textured(mirrored),
                plane_with_uvs(3,
                               [&](glm::dvec2 uv) {
                                   const glm::dvec2 s = spread(uv);
                                   return glm::dvec2(mirror(s.x), mirror(s.y));
                               }),
                textured(clamp), plane_with_uvs(3, spread), textured({}));
}

// A texture naming texCoord 1 reads TEXCOORD_1 (here the real coordinates, transformed, while
// TEXCOORD_0 holds others): the same image as those coordinates in TEXCOORD_0.
TEST(TextureMappingGLTest, ATextureOnTexcoord1ReadsTheSecondSet) {
    tangent::TextureMapping set1;
    set1.texcoord = 1;
    set1.scale = {2.0f, 2.0f};
    tangent::Mesh two = tangent::make_plane(2.0f, 8);
    two.uvs1 = two.uvs;
    for (glm::vec2& uv : two.uvs) {
        uv = glm::vec2(uv.y, 1.0f - uv.x) * 0.5f;  // something else
    }
    tangent::TextureMapping set0 = set1;
    set0.texcoord = 0;
    tangent::Mesh swapped = two;
    swapped.uvs1.clear();
    expect_same("texcoord 1", two, textured(set1), tangent::make_plane(2.0f, 8), textured(set0),
                swapped, textured(set0));
}

// COLOR_0 multiplies the base colour: a constant vertex colour renders as the material's diffuse
// multiplied by it, in every tier and the reference; a gradient matches the reference.
TEST(TextureMappingGLTest, VertexColoursMultiplyTheBaseColour) {
    const glm::vec4 c(0.9f, 0.5f, 0.2f, 1.0f);
    tangent::Mesh coloured = tangent::make_plane(2.0f, 8);
    coloured.colors.assign(coloured.positions.size(), c);
    tangent::MaterialDesc scaled = textured({});
    scaled.diffuse = glm::vec3(c);
    tangent::Mesh gradient = tangent::make_plane(2.0f, 8);
    for (const glm::vec3& p : gradient.positions) {
        gradient.colors.emplace_back(0.5f + 0.5f * p.x, 0.5f - 0.5f * p.y, 0.6f, 1.0f);
    }
    for (Tier tier : kTiers) {
        SCOPED_TRACE(std::string(tangent::tier_name(tier)));
        const Drawn a = draw(tier, coloured, textured({}));
        const Drawn b = draw(tier, tangent::make_plane(2.0f, 8), scaled);
        const Drawn plain = draw(tier, tangent::make_plane(2.0f, 8), textured({}));
        tangent::MaterialDesc white;  // untextured: the error is the colours' and lighting's
        white.diffuse = glm::vec3(1.0f);
        const Drawn g = draw(tier, gradient, white);
        std::printf(
            "COLOR_0, %s: constant vs scaled diffuse %.4f (vs none %.4f), gradient vs "
            "reference %.4f\n",
            std::string(tangent::tier_name(tier)).c_str(), rmse(a.image, b.image),
            rmse(a.image, plain.image), rmse(g.image, g.reference));
        EXPECT_LT(rmse(a.image, b.image), 0.01);
        EXPECT_GT(rmse(a.image, plain.image), 0.05);
        EXPECT_LT(rmse(a.reference, b.reference), 0.001);
        EXPECT_LT(rmse(g.image, g.reference), 0.004);  // measured 0.0000, 0.0025, 0.0018
    }
}

// On a GL 1.1 driver (gouraud, one texture unit) a texture transform still renders as
// pre-transformed coordinates, and nothing calls a multitexture entry point.
TEST(TextureMappingGLTest, ATransformOnGl11NeedsNoMultitexture) {
    tangent::TextureMapping map;
    map.offset = {0.25f, 0.5f};
    map.rotation = -0.3f;
    map.scale = {2.0f, 1.5f};
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    auto preset = tangent::mask_preset("gl11", "test");
    ASSERT_TRUE(preset) << preset.error();
    std::vector<tangent::Image8> images;
    for (const bool mapped : {true, false}) {
        auto r = gl.renderer(*preset);
        ASSERT_EQ(r->active().max_texture_units, 1);
        const auto mesh = tangent::prepare_mesh(
            mapped ? tangent::make_plane(2.0f, 8)
                   : plane_with_uvs(8, [&](glm::dvec2 uv) { return map.apply(uv); }),
            "mesh");
        tangent::Scene scene;
        ASSERT_TRUE(
            scene.set_mesh(scene.create_node({}, "mesh"), mesh, r->add_mesh(mesh),
                           r->add_material(textured(mapped ? map : tangent::TextureMapping{}))));
        const tangent::NodeHandle eye = scene.create_node({}, "eye");
        ASSERT_TRUE(scene.set_trs(eye, {{0, 0, 2.5}, {1, 0, 0, 0}, {1, 1, 1}}));
        ASSERT_TRUE(scene.set_light(eye, tangent::SceneLight{}));
        ASSERT_TRUE(scene.set_camera(eye, {}));
        scene.update();
        const tangent::FrameStats& s = r->render(scene.frame(kW, kH));
        EXPECT_EQ(s.passes_per_tier[static_cast<std::size_t>(Tier::Gouraud)], 1);
        EXPECT_EQ(s.feature_calls.of(tangent::Feature::Multitexture), 0u);
        images.push_back(gl.ctx->read_pixels());
    }
    EXPECT_LT(rmse(images[0], images[1]), 0.01);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}
