// glTF metal/rough assets in every tier (DESIGN §11, tangent/pbr.hpp): tangent-make-asset's
// five-texture asset (painted dielectric panels, metal panels, bevelled grooves with occlusion,
// emissive lamps) drawn by each tier against the CPU reference of the same material, with a scene
// ambient. Not a plaster cast: the tiers keep the base colour's saturation.
#include "headless_gl.hpp"
#include "scratch.hpp"
#include "subprocess.hpp"

#include <tangent/frame_prep.hpp>
#include <tangent/frame_reference.hpp>
#include <tangent/gltf.hpp>
#include <tangent/mesh.hpp>
#include <tangent/pbr.hpp>
#include <tangent/scene.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;
using tangent::Tier;

namespace {

constexpr int kW = 320, kH = 180;

const fs::path& asset_dir() {
    static const fs::path dir = [] {
        const fs::path d = testutil::scratch_folder("tangent-pbr-test");
        const auto r = testutil::run("", testutil::bin("tangent-make-asset") + " " + d.string() +
                                             " --size 128 --segments 48");
        EXPECT_EQ(r.exit_code, 0) << r.output;
        return d;
    }();
    return dir;
}

// Mean HSV saturation of the pixels that differ from the clear colour.
double mean_saturation(const tangent::Image8& img, const tangent::Image8* mask_from = nullptr) {
    const tangent::Image8& mask = mask_from ? *mask_from : img;
    double sum = 0.0;
    int n = 0;
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            const std::uint8_t* m = mask.at(x, y);
            if (m[0] == 20 && m[1] == 20 && m[2] == 26) {
                continue;  // the clear colour (0.08, 0.08, 0.1)
            }
            const std::uint8_t* p = img.at(x, y);
            const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
            sum += hi > 0 ? double(hi - lo) / hi : 0.0;
            ++n;
        }
    }
    return n ? sum / n : 0.0;
}

struct Drawn {
    tangent::Image8 image, reference;
    tangent::FrameStats first, second;
};

// A size x size plane of divisions^2 quads facing +Z at the origin, drawn in `tier` with material
// `m`, lit by `light` at (0, 0, light_z) and seen from (0, 0, eye_z): the image and its reference.
Drawn draw_plane(Tier tier, float size, int divisions, const tangent::MaterialDesc& m,
                 const tangent::SceneLight& light, double light_z, double eye_z) {
    testutil::HeadlessGl gl({kW, kH});
    EXPECT_TRUE(gl.ctx);
    Drawn d;
    if (!gl.ctx) {
        return d;
    }
    auto r = gl.renderer_for(tier);
    const auto plane = tangent::prepare_mesh(tangent::make_plane(size, divisions), "plane");
    tangent::Scene scene;
    EXPECT_TRUE(scene.set_mesh(scene.create_node({}, "plane"), plane, r->add_mesh(plane),
                               r->add_material(m)));
    const tangent::NodeHandle lamp = scene.create_node({}, "lamp");
    EXPECT_TRUE(scene.set_trs(lamp, {{0, 0, light_z}, {1, 0, 0, 0}, {1, 1, 1}}));
    EXPECT_TRUE(scene.set_light(lamp, light));
    const tangent::NodeHandle eye = scene.create_node({}, "eye");
    EXPECT_TRUE(scene.set_trs(eye, {{0, 0, eye_z}, {1, 0, 0, 0}, {1, 1, 1}}));
    EXPECT_TRUE(scene.set_camera(eye, {}));
    scene.update();
    const tangent::FrameDesc& f = scene.frame(kW, kH);
    d.first = r->render(f);
    d.image = gl.ctx->read_pixels();
    d.reference = testutil::reference_of(f, *r);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    return d;
}

// The asset's scene instantiated in `r`, and its frame at kW x kH with `ambient` (its spans point
// into the scene).
struct AssetFrame {
    tangent::Scene scene;
    tangent::FrameDesc frame;
};

std::unique_ptr<AssetFrame> asset_frame(tangent::Renderer& r, glm::vec3 ambient) {
    auto g = tangent::load_gltf((asset_dir() / "asset.gltf").string());
    EXPECT_TRUE(g) << (g ? "" : g.error());
    if (!g) {
        return nullptr;
    }
    auto a = std::make_unique<AssetFrame>();
    tangent::instantiate_gltf(*g, r, a->scene);
    a->scene.update();
    a->frame = a->scene.frame(kW, kH);
    a->frame.ambient = ambient;
    return a;
}

// With the scene's sRGB output (instantiate_gltf's), or `output`.
Drawn draw(Tier tier, glm::vec3 ambient,
           tangent::ColorEncoding output = tangent::ColorEncoding::Srgb) {
    testutil::HeadlessGl gl({kW, kH});
    EXPECT_TRUE(gl.ctx);
    Drawn d;
    if (!gl.ctx) {
        return d;
    }
    auto r = gl.renderer_for(tier);
    const auto a = asset_frame(*r, ambient);
    if (!a) {
        return d;
    }
    tangent::FrameDesc& f = a->frame;
    f.output = output;
    d.first = r->render(f);
    d.second = r->render(f);
    d.image = gl.ctx->read_pixels();
    d.reference = testutil::reference_of(f, *r);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    return d;
}

}  // namespace

// Each tier against the reference of the same material: perpixel evaluates the mapping per pixel
// (budget as for the paper's spheres); dot3 and gouraud draw their documented approximations (one
// m per material, gouraud's mean ks and per-vertex lighting), held to budgets set from measurement
// with about 1.5x margin (measured 0.0083, 0.0255, 0.0366; README, "glTF materials").
TEST(PbrGLTest, EveryTierMatchesTheReferenceOfTheSameMaterialWithinItsBudget) {
    const struct {
        Tier tier;
        double budget;
    } cases[] = {{Tier::PerPixel, 0.012}, {Tier::Dot3, 0.038}, {Tier::Gouraud, 0.055}};
    for (const auto& c : cases) {
        const Drawn d = draw(c.tier, glm::vec3(0.2f));
        ASSERT_EQ(d.image.width, kW);
        const double rmse = tangent::compare_images(d.image, d.reference).rmse;
        EXPECT_LT(rmse, c.budget) << tangent::tier_name(c.tier);
        std::printf("pbr asset, %s: RMSE %.4f against the reference\n",
                    std::string(tangent::tier_name(c.tier)).c_str(), rmse);
    }
}

// The plaster cast is gone: the model keeps most of its base colour's saturation in every tier
// (before, metallicFactor 1 made kd = 0 and a white lobe covered everything: saturation 0.000).
// Measured in light (linear output): the sRGB encoding lowers every colour's saturation (0.236
// for the reference here, each tier within 1% of it).
TEST(PbrGLTest, TheAssetKeepsItsColourInEveryTier) {
    for (const Tier t : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        const Drawn d = draw(t, glm::vec3(0.2f), tangent::ColorEncoding::Linear);
        const double s = mean_saturation(d.image), ref = mean_saturation(d.reference);
        std::printf("%s: saturation %.3f, reference %.3f\n",
                    std::string(tangent::tier_name(t)).c_str(), s, ref);
        EXPECT_GT(ref, 0.3);
        EXPECT_GT(s, 0.75 * ref) << tangent::tier_name(t) << " saturation " << s << " vs " << ref;
    }
}

// Bakes happen when a material is first drawn (or edited, or the ambient changes), never on a
// steady frame; perpixel needs none.
TEST(PbrGLTest, BakesHappenOnceAndNeverOnASteadyFrame) {
    for (const Tier t : {Tier::Dot3, Tier::Gouraud}) {
        const Drawn d = draw(t, glm::vec3(0.2f));
        EXPECT_EQ(d.first.bakes, 1) << tangent::tier_name(t);  // ambient + emissive (ka kd ao + e)
        EXPECT_GT(d.first.bake_ms, 0.0);
        EXPECT_EQ(d.second.bakes, 0) << tangent::tier_name(t);
    }
    const Drawn p = draw(Tier::PerPixel, glm::vec3(0.2f));
    EXPECT_EQ(p.first.bakes, 0);
}

// An edit of the glTF inputs re-resolves the material (kd and ks again) and drops the bakes; a new
// ambient rebakes the ambient pass's map only; an unchanged update keeps everything.
TEST(PbrGLTest, EditsAndAmbientChangesRebakeOnlyWhatTheyChange) {
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    auto g = tangent::load_gltf((asset_dir() / "asset.gltf").string());
    ASSERT_TRUE(g) << g.error();
    tangent::CapabilityMask mask;
    mask.technique = Tier::Dot3;
    auto r = gl.renderer(mask);
    tangent::Scene scene;
    const tangent::GltfInstance inst = tangent::instantiate_gltf(*g, *r, scene);
    scene.update();
    tangent::FrameDesc f = scene.frame(kW, kH);
    f.ambient = glm::vec3(0.2f);
    EXPECT_EQ(r->render(f).bakes, 1);
    const tangent::MaterialHandle h = inst.materials.at(0);
    tangent::MaterialDesc same = *r->material(h);
    ASSERT_TRUE(r->update_material(h, same));
    EXPECT_EQ(r->render(f).bakes, 0);
    f.ambient = glm::vec3(0.3f);
    EXPECT_EQ(r->render(f).bakes, 1);  // the ambient map only
    tangent::MaterialDesc edited = *r->material(h);
    ASSERT_TRUE(edited.pbr);
    EXPECT_FALSE(edited.pbr->base_texture);  // released at load: kd and ks were baked from it
    edited.pbr->metallic = 0.0f;             // every panel a dielectric now
    const auto kd_before = edited.diffuse_texture;
    ASSERT_TRUE(r->update_material(h, edited));
    const tangent::MaterialDesc& now = *r->material(h);
    EXPECT_NE(now.diffuse_texture, kd_before);  // re-resolved
    EXPECT_TRUE(now.pbr->base_texture);         // from the base colour decoded again
    EXPECT_EQ(r->render(f).bakes, 1);
    // The reference sees the edit too: a metal panel's texel now has kd = base.
    EXPECT_GT(tangent::sample_material(now, {{0.0625, 0.0625}, {}, true, false}).kd.r, 0.5);
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}

// Spot lights (KHR_lights_punctual) in every tier: a 4x4 plane of 32x32 quads lit by a spot 3
// above its centre (outer 0.3 rad: a disc of radius 0.93). perpixel and the reference evaluate
// glTF's falloff per pixel; dot3 per vertex, in the pair's colour stream with the self-shadow;
// gouraud per vertex through GL_SPOT_CUTOFF / EXPONENT (no inner cone: the documented
// approximation). RMSE budgets from measurement (perpixel < 0.0001, gouraud 0.0814, dot3 0.0096)
// with about 1.5x margin.
TEST(PbrGLTest, SpotLightsLightTheirConeInEveryTier) {
    const struct {
        Tier tier;
        double budget;
        bool corners_dark;
    } cases[] = {
        {Tier::PerPixel, 0.012, true}, {Tier::Gouraud, 0.12, true}, {Tier::Dot3, 0.015, true}};
    tangent::MaterialDesc white;
    white.diffuse = glm::vec3(0.9f);
    tangent::SceneLight spot;
    spot.spot = tangent::SpotCone{0.2, 0.3};
    for (const auto& c : cases) {
        const Drawn d = draw_plane(c.tier, 4.0f, 32, white, spot, 3.0, 6.0);
        ASSERT_EQ(d.image.width, kW);
        ASSERT_EQ(d.reference.width, kW);
        const tangent::Image8 &img = d.image, &ref = d.reference;
        const char* name = tangent::tier_name(c.tier).data();
        // The centre is lit, in the reference and the tier; a plane corner is dark in the
        // reference (and in the tiers that have a cone per pixel or per vertex).
        const int cx = kW / 2, cy = kH / 2, corner_x = cx + 80, corner_y = cy + 70;
        EXPECT_GT(ref.at(cx, cy)[0], 180) << name;
        EXPECT_GT(img.at(cx, cy)[0], 150) << name;
        EXPECT_LT(ref.at(corner_x, corner_y)[0], 5) << name;
        if (c.corners_dark) {
            EXPECT_LT(img.at(corner_x, corner_y)[0], 8) << name;
        }
        const double rmse = tangent::compare_images(img, ref).rmse;
        std::printf("spot, %s: RMSE %.4f against the reference\n", name, rmse);
        EXPECT_LT(rmse, c.budget) << name;
    }
}

namespace {

// Pixels that differ from the clear colour.
int covered_pixels(const tangent::Image8& img) {
    int n = 0;
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x) {
            const std::uint8_t* p = img.at(x, y);
            n += !(p[0] == 20 && p[1] == 20 && p[2] == 26);
        }
    }
    return n;
}

}  // namespace

// alphaMode MASK in every tier: a plane whose texture is opaque on the right half and alpha 0 on
// the left covers half the pixels of the same plane OPAQUE (the equivalence), in each tier
// and in the reference (rays pass through what is not covered); OPAQUE ignores the alpha.
TEST(PbrGLTest, AMaskMaterialCoversHalfThePixelsOfTheOpaqueOne) {
    auto tex = std::make_shared<tangent::Image8>();
    tex->width = 16, tex->height = 16, tex->channels = 4;
    tex->pixels.resize(16 * 16 * 4);
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 16; ++x) {
            std::uint8_t* p = tex->at(x, y);
            p[0] = 200, p[1] = 180, p[2] = 90, p[3] = x < 8 ? 0 : 255;
        }
    }
    for (const Tier tier : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        int covered[2] = {0, 0}, reference[2] = {0, 0};
        for (int masked = 0; masked < 2; ++masked) {
            tangent::MaterialDesc m;
            m.diffuse = glm::vec3(1.0f);
            m.diffuse_texture = tex;
            m.alpha_mode = masked ? tangent::AlphaMode::Mask : tangent::AlphaMode::Opaque;
            const Drawn d = draw_plane(tier, 2.0f, 8, m, {}, 4.0, 4.0);
            ASSERT_EQ(d.reference.width, kW);
            covered[masked] = covered_pixels(d.image);
            reference[masked] = covered_pixels(d.reference);
        }
        const char* name = tangent::tier_name(tier).data();
        ASSERT_GT(covered[0], 1000) << name;
        EXPECT_NEAR(double(covered[1]) / covered[0], 0.5, 0.03) << name;
        EXPECT_NEAR(double(reference[1]) / reference[0], 0.5, 0.03) << name;
    }
}

namespace {

// How many of the renderer's material maps hold decoded pixels now, and how many maps there are.
std::pair<int, int> resident_maps(const tangent::Renderer& r) {
    int held = 0, maps = 0;
    for (std::size_t i = 0; i < r.material_count(); ++i) {
        for (const tangent::MapImage* m : r.material(r.material_at(i))->maps()) {
            maps += bool(*m);
            held += m->resident() != nullptr;
        }
    }
    return {held, maps};
}

// The asset drawn twice in `tier` with an ambient, by a renderer that releases uploaded maps or
// keeps them: the image, its reference, and the maps held after the frames.
struct Kept {
    tangent::Image8 image, reference;
    std::pair<int, int> held_after_frames;
    tangent::FrameStats first, second;
};

Kept draw_asset(Tier tier, bool release, bool return_heap = false) {
    testutil::HeadlessGl gl({kW, kH});
    EXPECT_TRUE(gl.ctx);
    Kept k;
    if (!gl.ctx) {
        return k;
    }
    tangent::RendererDesc desc;
    desc.mask.technique = tier;
    desc.release_uploaded_images = release;
    desc.return_heap_after_uploads = return_heap;
    auto r = gl.renderer(desc);
    const auto a = asset_frame(*r, glm::vec3(0.2f));
    if (!a) {
        return k;
    }
    const tangent::FrameDesc& f = a->frame;
    k.first = r->render(f);
    k.second = r->render(f);
    k.image = gl.ctx->read_pixels();
    k.held_after_frames = resident_maps(*r);
    k.reference = testutil::reference_of(f, *r);  // decodes the released maps again
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
    return k;
}

}  // namespace

// RendererDesc::release_uploaded_images: once a frame has uploaded a glTF material's maps (the
// decoded textures and resolve_pbr's kd and ks), none stays decoded on the CPU in any tier, and
// the frame and its reference (which decodes them again from their sources, and bakes kd and ks
// again) are exactly those of a renderer that keeps every map. Off, every map stays.
TEST(PbrGLTest, UploadedMapsAreReleasedAndTheFrameAndReferenceAreThoseOfKeptMaps) {
    for (const Tier t : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        const char* name = tangent::tier_name(t).data();
        const Kept released = draw_asset(t, true), kept = draw_asset(t, false);
        ASSERT_EQ(released.image.width, kW) << name;
        EXPECT_EQ(released.held_after_frames.first, 0) << name;
        EXPECT_EQ(released.held_after_frames.second, 5) << name;  // kd, normal, ks, ao, emissive
        // Kept: what the tier read (a map no tier reads is never decoded: gouraud's normal map).
        EXPECT_EQ(kept.held_after_frames.first, t == Tier::Gouraud ? 4 : 5) << name;
        EXPECT_EQ(tangent::compare_images(released.image, kept.image).rmse, 0.0) << name;
        EXPECT_EQ(tangent::compare_images(released.reference, kept.reference).rmse, 0.0) << name;
    }
}

// RendererDesc::return_heap_after_uploads: the heap goes back to the kernel once after each upload
// (or bake) whose release dropped its map's pixels (perpixel: all five; dot3: the normal map, ks,
// and kd and occlusion once the ambient map is baked, not the emissive map, whose pixels the bake
// decoded for itself and its map never held; gouraud: the same but its normal map, which it does
// not read), never on a steady frame, never unasked, and the frame is the same.
TEST(PbrGLTest, TheHeapGoesBackAfterEachUploadThatReleasedAMapAndOnlyThen) {
    for (const Tier t : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        const char* name = tangent::tier_name(t).data();
        const Kept trimmed = draw_asset(t, true, true), plain = draw_asset(t, true);
        ASSERT_EQ(trimmed.image.width, kW) << name;
        const int released_after_upload = t == Tier::PerPixel ? 5 : t == Tier::Dot3 ? 4 : 3;
        EXPECT_EQ(trimmed.first.heap_returns, released_after_upload) << name;
        EXPECT_EQ(trimmed.second.heap_returns, 0) << name;
        EXPECT_EQ(plain.first.heap_returns, 0) << name;
        EXPECT_EQ(trimmed.held_after_frames, plain.held_after_frames) << name;
        EXPECT_EQ(tangent::compare_images(trimmed.image, plain.image).rmse, 0.0) << name;
    }
    const Kept kept = draw_asset(Tier::PerPixel, false, true);
    EXPECT_EQ(kept.first.heap_returns, 0) << "nothing released, nothing to return";
}

// A released map is uploaded again from its source when GL needs it again: a tier change (the
// fixed-function tiers upload kd, ks and the normal map their own way, and bake the ambient map
// from kd, occlusion and emissive) draws what a renderer that started in that tier draws.
TEST(PbrGLTest, ATierChangeUploadsReleasedMapsAgainFromTheirSources) {
    const Kept fresh[] = {draw_asset(Tier::Dot3, true), draw_asset(Tier::Gouraud, true)};
    testutil::HeadlessGl gl({kW, kH});
    ASSERT_TRUE(gl.ctx);
    auto r = gl.renderer_for(Tier::PerPixel);
    const auto a = asset_frame(*r, glm::vec3(0.2f));
    ASSERT_TRUE(a);
    const tangent::FrameDesc& f = a->frame;
    r->render(f);
    EXPECT_EQ(resident_maps(*r).first, 0);
    for (int i = 0; i < 2; ++i) {
        tangent::CapabilityMask mask;
        mask.technique = i == 0 ? Tier::Dot3 : Tier::Gouraud;
        r->set_mask(mask);
        r->render(f);
        r->render(f);  // as draw_asset: dot3's stream of light vectors is warm on the second
        const char* name = tangent::tier_name(*mask.technique).data();
        EXPECT_EQ(resident_maps(*r).first, 0) << name;
        const tangent::Image8 now = gl.ctx->read_pixels();
        ASSERT_EQ(fresh[i].image.width, kW);
        EXPECT_EQ(tangent::compare_images(now, fresh[i].image).rmse, 0.0) << name;
    }
    EXPECT_TRUE(tangent::drain_gl_errors().empty());
}
