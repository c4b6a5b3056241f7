#include "gltf_fixture.hpp"

#include <tangent/gltf.hpp>
#include <tangent/pbr.hpp>
#include <tangent/scene.hpp>

#include <gtest/gtest.h>

#include <tiny_gltf.h>

namespace tinygltf {
// Exported by libtinygltf (2.7) but declared only in its implementation section.
std::string base64_encode(unsigned char const* bytes, unsigned int len);
}  // namespace tinygltf

#include <algorithm>
#include <fstream>
#include <iterator>

#include <cmath>
#include <limits>

namespace fx = gltf_fixture;
namespace fs = std::filesystem;

namespace {

// Loads and expects an error containing every one of `parts`.
void expect_error(const fs::path& path, std::initializer_list<const char*> parts) {
    auto r = tangent::load_gltf(path.string());
    ASSERT_FALSE(r) << path;
    for (const char* p : parts) {
        EXPECT_NE(r.error().find(p), std::string::npos) << "wanted '" << p << "' in: " << r.error();
    }
    EXPECT_EQ(r.error().rfind(path.string(), 0), 0u)
        << "the message must name the file: " << r.error();
}

}  // namespace

TEST(GltfTest, LoadsNodesMeshesMaterialsLightsAndCameras) {
    const auto d = fx::dir("good");
    auto g = tangent::load_gltf(fx::write(d, "scene").string());
    ASSERT_TRUE(g) << g.error();
    ASSERT_EQ(g->nodes.size(), 4u);
    EXPECT_EQ(g->nodes[3].parent, 0);
    EXPECT_EQ(g->nodes[3].name, "mirrored");
    EXPECT_LT(glm::determinant(glm::dmat3(g->nodes[3].local)), 0.0);
    ASSERT_TRUE(g->nodes[1].light);
    EXPECT_EQ(g->nodes[1].light->kind, tangent::LightKind::Point);
    EXPECT_FLOAT_EQ(g->nodes[1].light->intensity, 2.0f);
    EXPECT_DOUBLE_EQ(g->nodes[1].light->range, 50.0);
    ASSERT_TRUE(g->nodes[2].camera);
    EXPECT_DOUBLE_EQ(g->nodes[2].camera->fov_y, 0.8);
    ASSERT_EQ(g->materials.size(), 1u);
    const tangent::MaterialDesc& m = g->materials[0];
    EXPECT_EQ(m.name, "tile");
    EXPECT_NEAR(m.diffuse.x, 0.8f, 1e-6f);
    EXPECT_NEAR(m.specular.x, 0.04f, 1e-6f);  // dielectric
    EXPECT_NEAR(m.shininess, 30.0f, 1e-3f);   // 2 / 0.5^4 - 2
    EXPECT_FLOAT_EQ(m.normal_scale, 0.7f);
    ASSERT_TRUE(m.normal_map);
    EXPECT_EQ(m.normal_map->width, 4);
    EXPECT_EQ(m.normal_map->at(1, 1)[2], 255);
    ASSERT_EQ(g->primitives.size(), 1u);
    // The mirrored right half splits its seam vertices: tangents were generated (no TANGENT).
    const tangent::Mesh& mesh = g->primitives[0].mesh->mesh;
    EXPECT_EQ(mesh.vertex_count(), 8u);
    EXPECT_EQ(mesh.tangents.size(), 8u);
    EXPECT_TRUE(g->warnings.empty()) << g->warnings[0];
    fs::remove_all(d);
}

TEST(GltfTest, GlbWithEmbeddedBuffersLoadsTheSame) {
    const auto d = fx::dir("glb");
    const auto gltf = fx::write(d, "scene");
    tinygltf::TinyGLTF io;
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(io.LoadASCIIFromFile(&model, &err, &warn, gltf.string())) << err;
    const auto glb = d / "scene.glb";
    ASSERT_TRUE(io.WriteGltfSceneToFile(&model, glb.string(), true, true, false, true));
    fs::remove(d / "scene.bin");  // the .glb must not need it
    fs::remove(d / "normal.png");
    auto g = tangent::load_gltf(glb.string());
    ASSERT_TRUE(g) << g.error();
    EXPECT_EQ(g->nodes.size(), 4u);
    EXPECT_EQ(g->primitives[0].mesh->mesh.triangle_count(), 4u);
    ASSERT_TRUE(g->materials[0].normal_map);
    EXPECT_EQ(g->materials[0].normal_map->width, 4);
    // Truncated: every cut is a clear error, never a crash.
    std::ifstream in(glb, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    for (std::size_t cut :
         {std::size_t(0), std::size_t(11), std::size_t(20), bytes.size() / 2, bytes.size() - 1}) {
        const auto t = d / ("cut" + std::to_string(cut) + ".glb");
        std::ofstream(t, std::ios::binary).write(bytes.data(), std::streamsize(cut));
        auto r = tangent::load_gltf(t.string());
        EXPECT_FALSE(r) << cut;
        if (!r) {
            EXPECT_EQ(r.error().rfind(t.string(), 0), 0u) << r.error();
        }
    }
    fs::remove_all(d);
}

TEST(GltfTest, MissingImageBecomesAFlatNormalMapWithAWarning) {
    const auto d = fx::dir("noimage");
    auto g = tangent::load_gltf(fx::write(d, "scene", {}, {}, /*with_image=*/false).string());
    ASSERT_TRUE(g) << g.error();
    ASSERT_TRUE(g->materials[0].normal_map);
    EXPECT_EQ(g->materials[0].normal_map->width, 1);  // flat default
    bool warned = false;
    for (const auto& w : g->warnings) {
        warned |= w.find("normalTexture") != std::string::npos &&
                  w.find("normal.png") != std::string::npos;
    }
    EXPECT_TRUE(warned);
    fs::remove_all(d);
}

// Every extension is accounted for: one it uses and ignores is a warning naming it and what is
// lost (an unknown one too), one it implements is not; both are listed in the scene.
TEST(GltfTest, AnIgnoredExtensionIsOneWarningNamingItAndWhatIsLost) {
    const auto d = fx::dir("ignored");
    auto g = tangent::load_gltf(fx::write(d, "scene", {}, [](nlohmann::json& j) {
                                    j["extensionsUsed"] = {"KHR_materials_clearcoat",
                                                           "KHR_texture_transform", "EXT_made_up"};
                                }).string());
    ASSERT_TRUE(g) << g->warnings.size();
    EXPECT_EQ(g->extensions_used,
              (std::vector<std::string>{"KHR_materials_clearcoat", "KHR_texture_transform",
                                        "EXT_made_up"}));
    EXPECT_EQ(g->extensions_ignored,
              (std::vector<std::string>{"KHR_materials_clearcoat", "EXT_made_up"}));
    int said = 0;
    for (const auto& w : g->warnings) {
        said += w.find(
                    "uses the extension KHR_materials_clearcoat, which Tangent ignores: lost "
                    "is the clear coat layer") != std::string::npos;
        said += w.find("uses the extension EXT_made_up") != std::string::npos;
        EXPECT_EQ(w.find("KHR_texture_transform, which"), std::string::npos) << w;
    }
    EXPECT_EQ(said, 2);
    const auto& supported = tangent::supported_gltf_extensions();
    EXPECT_NE(std::find(supported.begin(), supported.end(), "KHR_texture_transform"),
              supported.end());
    fs::remove_all(d);
}

TEST(GltfTest, NoNormalsMeansFlatNormalsAndTangentsIgnored) {
    const auto d = fx::dir("nonormal");
    fx::Quad q;
    auto path = fx::write(d, "scene", q, [](nlohmann::json& j) {
        auto& attrs = j["meshes"][0]["primitives"][0]["attributes"];
        attrs.erase("NORMAL");
        attrs["TANGENT"] = 4;
        j["accessors"].push_back(
            {{"bufferView", 1}, {"componentType", 5126}, {"count", 4}, {"type", "VEC4"}});
    });
    auto g = tangent::load_gltf(path.string());
    ASSERT_TRUE(g) << g.error();
    const tangent::Mesh& m = g->primitives[0].mesh->mesh;
    EXPECT_EQ(m.vertex_count(), m.indices.size());  // unwelded: flat normals
    for (const glm::vec3& n : m.normals) {
        EXPECT_NEAR(n.z, 1.0f, 1e-6f);
    }
    ASSERT_FALSE(g->warnings.empty());
    EXPECT_NE(g->warnings[0].find("TANGENT without NORMAL ignored"), std::string::npos);
    fs::remove_all(d);
}

TEST(GltfTest, BadInputIsOneClearErrorNamingTheElement) {
    const auto d = fx::dir("bad");
    expect_error(d / "absent.gltf", {"absent.gltf"});
    {
        std::ofstream(d / "garbage.gltf")
            << "{ \"asset\": { \"version\": \"2.0\" }, \"nodes\": [ {";
        expect_error(d / "garbage.gltf", {});
    }
    expect_error(
        fx::write(d, "oob", {}, [](nlohmann::json& j) { j["accessors"][0]["count"] = 1000; }),
        {"mesh 0 'quad' primitive 0 POSITION", "accessor 0", "1000 elements"});
    fx::Quad big_index;
    big_index.indices[4] = 77;
    expect_error(fx::write(d, "index", big_index),
                 {"indices", "index 4 is 77", "beyond 6 vertices"});
    fx::Quad nan;
    nan.positions[7] = std::numeric_limits<float>::quiet_NaN();
    expect_error(fx::write(d, "nan", nan), {"POSITION", "vertex 2 is NaN or infinite"});
    fx::Quad inf;
    inf.positions[0] = std::numeric_limits<float>::infinity();
    expect_error(fx::write(d, "inf", inf), {"vertex 0 is NaN or infinite"});
    expect_error(fx::write(d, "ext", {},
                           [](nlohmann::json& j) {
                               j["extensionsRequired"] = {"KHR_texture_basisu"};
                               j["extensionsUsed"].push_back("KHR_texture_basisu");
                           }),
                 {"requires the unsupported extension KHR_texture_basisu"});
    expect_error(fx::write(d, "badacc", {},
                           [](nlohmann::json& j) {
                               j["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 42;
                           }),
                 {"NORMAL", "accessor index 42 out of range"});
    expect_error(
        fx::write(d, "badtype", {}, [](nlohmann::json& j) { j["accessors"][2]["type"] = "VEC3"; }),
        {"TEXCOORD_0", "expected 2 components, found 3"});
    expect_error(
        fx::write(d, "badmat", {},
                  [](nlohmann::json& j) { j["meshes"][0]["primitives"][0]["material"] = 9; }),
        {"material 9 out of range"});
    expect_error(
        fx::write(d, "cycle", {}, [](nlohmann::json& j) { j["nodes"][3]["children"] = {0}; }),
        {"node 0 is part of a cycle"});
    expect_error(
        fx::write(d, "twoparents", {}, [](nlohmann::json& j) { j["nodes"][1]["children"] = {3}; }),
        {"node 3 has two parents"});
    fs::remove_all(d);
}

TEST(GltfTest, WrittenTangentsSurviveAReloadAndSplitMirroredSeams) {
    const auto d = fx::dir("tangents");
    const auto in = fx::write(d, "scene");
    fs::create_directories(d / "out");
    const auto out = d / "out" / "with_tangents.gltf";
    auto log = tangent::write_gltf_tangents(in.string(), out.string(), false);
    ASSERT_TRUE(log) << log.error();
    ASSERT_EQ(log->size(), 1u);
    EXPECT_NE((*log)[0].find("2 vertices split"), std::string::npos) << (*log)[0];
    EXPECT_TRUE(fs::exists(d / "out" / "normal.png"));  // the external image travels with it
    // Reload: the file now carries TANGENT for 8 vertices, w = -1 on the mirrored half.
    tinygltf::TinyGLTF io;
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(io.LoadASCIIFromFile(&model, &err, &warn, out.string())) << err;
    const auto& attrs = model.meshes[0].primitives[0].attributes;
    ASSERT_TRUE(attrs.count("TANGENT"));
    EXPECT_EQ(model.accessors[std::size_t(attrs.at("TANGENT"))].count, 8u);
    EXPECT_EQ(model.accessors[std::size_t(attrs.at("POSITION"))].count, 8u);
    auto g = tangent::load_gltf(out.string());
    ASSERT_TRUE(g) << g.error();
    const tangent::Mesh& m = g->primitives[0].mesh->mesh;
    ASSERT_EQ(m.vertex_count(), 8u);  // loaded as given: no second split
    int mirrored = 0;
    for (const glm::vec4& t : m.tangents) {
        mirrored += t.w < 0.0f ? 1 : 0;
    }
    EXPECT_EQ(mirrored, 4);
    // Existing tangents are kept unless forced.
    const auto again = d / "out" / "again.glb";
    auto kept = tangent::write_gltf_tangents(out.string(), again.string(), false);
    ASSERT_TRUE(kept);
    EXPECT_NE((*kept)[0].find("has TANGENT, kept"), std::string::npos);
    auto forced = tangent::write_gltf_tangents(out.string(), again.string(), true);
    ASSERT_TRUE(forced);
    EXPECT_NE((*forced)[0].find("tangents written"), std::string::npos);
    EXPECT_TRUE(tangent::load_gltf(again.string()));
    auto missing = tangent::write_gltf_tangents((d / "nope.gltf").string(), again.string(), false);
    ASSERT_FALSE(missing);
    EXPECT_NE(missing.error().find("nope.gltf"), std::string::npos);
    fs::remove_all(d);
}

TEST(GltfTest, SpecularExtensionsAndMetalnessMapToBlinnPhong) {
    const auto d = fx::dir("spec");
    auto load = [&](const char* name, const std::function<void(nlohmann::json&)>& edit) {
        auto g = tangent::load_gltf(fx::write(d, name, {}, edit).string());
        EXPECT_TRUE(g) << g.error();
        return g->materials.at(0);
    };
    const auto spec = load("khrspec", [](nlohmann::json& j) {
        j["materials"][0]["extensions"] = {
            {"KHR_materials_specular",
             {{"specularFactor", 0.5}, {"specularColorFactor", {1.0, 0.5, 0.25}}}}};
    });
    EXPECT_NEAR(spec.specular.x, 0.5f, 1e-6f);
    EXPECT_NEAR(spec.specular.z, 0.125f, 1e-6f);
    const auto sg = load("specgloss", [](nlohmann::json& j) {
        j["materials"][0]["extensions"] = {{"KHR_materials_pbrSpecularGlossiness",
                                            {{"diffuseFactor", {0.2, 0.3, 0.4, 1.0}},
                                             {"specularFactor", {0.9, 0.9, 0.9}},
                                             {"glossinessFactor", 0.75}}}};
    });
    EXPECT_NEAR(sg.diffuse.y, 0.3f, 1e-6f);
    EXPECT_NEAR(sg.specular.x, 0.9f, 1e-6f);
    EXPECT_NEAR(sg.shininess, 2.0f / std::pow(0.25f, 4.0f) - 2.0f, 1e-2f);  // roughness 1 - 0.75
    const auto metal = load("metal", [](nlohmann::json& j) {
        j["materials"][0]["pbrMetallicRoughness"]["metallicFactor"] = 1.0;
        j["materials"][0]["pbrMetallicRoughness"]["roughnessFactor"] = 0.0;
    });
    EXPECT_NEAR(metal.diffuse.x, 0.0f, 1e-6f);   // metals have no diffuse
    EXPECT_NEAR(metal.specular.x, 0.8f, 1e-6f);  // tinted by the base colour
    EXPECT_FLOAT_EQ(metal.shininess, 10000.0f);  // roughness 0: the clamp
    fs::remove_all(d);
}

TEST(GltfTest, LoadingFromMemoryMatchesLoadingTheFile) {
    const std::string dir = std::string(TANGENT_SOURCE_DIR) + "/assets/scenes/mirrored_quads";
    std::ifstream in(dir + "/scene.gltf", std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    ASSERT_FALSE(bytes.empty());
    auto file = tangent::load_gltf(dir + "/scene.gltf");
    auto mem = tangent::load_gltf_from_memory(bytes, "pack:scene.gltf", dir);
    ASSERT_TRUE(file) << file.error();
    ASSERT_TRUE(mem) << mem.error();
    EXPECT_EQ(mem->path, "pack:scene.gltf");
    ASSERT_EQ(mem->nodes.size(), file->nodes.size());
    ASSERT_EQ(mem->primitives.size(), file->primitives.size());
    for (std::size_t i = 0; i < mem->primitives.size(); ++i) {
        EXPECT_EQ(mem->primitives[i].mesh->mesh.positions,
                  file->primitives[i].mesh->mesh.positions);
        EXPECT_EQ(mem->primitives[i].mesh->mesh.indices, file->primitives[i].mesh->mesh.indices);
    }
    ASSERT_EQ(mem->materials.size(), file->materials.size());
    ASSERT_TRUE(mem->materials[0].normal_map);  // the external PNG resolved against base_dir
    EXPECT_EQ(mem->materials[0].normal_map->pixels, file->materials[0].normal_map->pixels);

    const std::vector<std::uint8_t> junk = {'g', 'l', 'T', 'F', 2, 0};
    auto bad = tangent::load_gltf_from_memory(junk, "pack:broken.glb");
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.error().rfind("pack:broken.glb: ", 0), 0u) << bad.error();
}

namespace {

// Writes a w x h RGBA PNG whose texels have colour (200, 100, 50) and alpha 0 in the left half.
void write_rgba(const fs::path& p, int w, int h) {
    std::vector<unsigned char> px(std::size_t(w) * h * 4);
    for (int i = 0; i < w * h; ++i) {
        px[4 * i] = 200, px[4 * i + 1] = 100, px[4 * i + 2] = 50;
        px[4 * i + 3] = (i % w) < w / 2 ? 0 : 255;
    }
    auto out = OIIO::ImageOutput::create(p.string());
    ASSERT_TRUE(out);
    out->open(p.string(), OIIO::ImageSpec(w, h, 4, OIIO::TypeDesc::UINT8));
    out->write_image(OIIO::TypeDesc::UINT8, px.data());
    out->close();
}

}  // namespace

// glTF colours are straight alpha: an RGBA base colour keeps its RGB where alpha is 0 (OpenImageIO
// would premultiply them to black unless asked not to).
TEST(GltfTest, RgbaTexturesKeepTheirColourWhereAlphaIsZero) {
    const auto d = fx::dir("rgba");
    write_rgba(d / "base.png", 8, 4);
    auto path = fx::write(d, "scene", {}, [](nlohmann::json& j) {
        j["images"].push_back({{"uri", "base.png"}});
        j["textures"].push_back({{"source", 1}});
        j["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 1}};
    });
    auto g = tangent::load_gltf(path.string());
    ASSERT_TRUE(g) << g.error();
    ASSERT_TRUE(g->materials[0].pbr);
    // Released once kd was baked from it; decoded again as it was.
    EXPECT_FALSE(g->materials[0].pbr->base_texture);
    ASSERT_TRUE(g->materials[0].pbr->base_source);
    auto decoded = g->materials[0].pbr->base_source->decode();
    ASSERT_TRUE(decoded) << decoded.error();
    const auto& img = decoded.value();
    ASSERT_TRUE(img);
    ASSERT_EQ(img->channels, 4);  // kept for MASK; OPAQUE ignores it
    for (int x : {0, 7}) {
        EXPECT_EQ(img->at(x, 1)[0], 200) << x;
        EXPECT_EQ(img->at(x, 1)[1], 100) << x;
        EXPECT_EQ(img->at(x, 1)[2], 50) << x;
    }
    fs::remove_all(d);
}

// Texture files in 8 and 16 bits: an 8-bit one is read as it is stored (straight into the image,
// not through a conversion), a 16-bit one is converted to 8 bits, each channel to the nearest of
// 256 levels; a grey + alpha one becomes grey repeated into RGB.
TEST(GltfTest, EightAndSixteenBitTexturesDecodeToTheirEightBitValues) {
    const auto d = fx::dir("bit-depths");
    const int w = 5, h = 3;
    std::vector<std::uint16_t> wide(std::size_t(w) * h * 3);
    std::vector<unsigned char> narrow(std::size_t(w) * h * 2);
    for (std::size_t i = 0; i < wide.size(); ++i) {
        wide[i] = std::uint16_t((i * 7919u + 13u) % 65536u);
    }
    for (std::size_t i = 0; i < narrow.size(); ++i) {
        narrow[i] = static_cast<unsigned char>(i * 37u + 5u);
    }
    const auto write = [](const fs::path& p, int nch, OIIO::TypeDesc type, const void* px) {
        auto out = OIIO::ImageOutput::create(p.string());
        ASSERT_TRUE(out);
        OIIO::ImageSpec spec(w, h, nch, type);
        spec.attribute("oiio:UnassociatedAlpha", 1);  // PNG's straight alpha, written as it is
        ASSERT_TRUE(out->open(p.string(), spec));
        ASSERT_TRUE(out->write_image(type, px));
        out->close();
    };
    write(d / "normal16.png", 3, OIIO::TypeDesc::UINT16, wide.data());
    write(d / "grey_alpha.png", 2, OIIO::TypeDesc::UINT8, narrow.data());
    auto path = fx::write(d, "scene", {}, [](nlohmann::json& j) {
        j["images"][0]["uri"] = "normal16.png";
        j["images"].push_back({{"uri", "grey_alpha.png"}});
        j["textures"].push_back({{"source", 1}});
        j["materials"][0]["emissiveTexture"] = {{"index", 1}};
        j["materials"][0]["emissiveFactor"] = {1.0, 1.0, 1.0};
    });
    auto g = tangent::load_gltf(path.string());
    ASSERT_TRUE(g) << g.error();
    const auto& n = g->materials[0].normal_map;
    const auto& e = g->materials[0].emissive_texture;
    ASSERT_TRUE(n && e);
    ASSERT_EQ(n->width, w);
    ASSERT_EQ(n->channels, 3);
    ASSERT_EQ(e->width, w);
    ASSERT_EQ(e->channels, 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * w + std::size_t(x);
            for (int c = 0; c < 3; ++c) {
                EXPECT_EQ(int(n->at(x, y)[c]), int(std::lround(wide[3 * i + c] / 257.0)))
                    << x << "," << y << " channel " << c;
                EXPECT_EQ(e->at(x, y)[c], narrow[2 * i]) << x << "," << y << " channel " << c;
            }
        }
    }
    fs::remove_all(d);
}

// An image several textures (and materials) name is decoded once and shared: the scene holds one
// copy of each used image's pixels (an unused image that is missing costs only tinygltf's warning).
TEST(GltfTest, AnImageIsDecodedOnceHoweverManyTexturesNameIt) {
    const auto d = fx::dir("shared-image");
    auto path = fx::write(d, "scene", {}, [](nlohmann::json& j) {
        j["textures"].push_back({{"source", 0}});  // a second texture of normal.png
        j["images"].push_back({{"uri", "missing_but_unused.png"}});
        nlohmann::json second = j["materials"][0];
        second["name"] = "second";
        second["normalTexture"]["index"] = 1;
        second["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 1}};
        j["materials"].push_back(second);
    });
    auto g = tangent::load_gltf(path.string());
    ASSERT_TRUE(g) << g.error();
    ASSERT_EQ(g->materials.size(), 2u);
    const auto& a = g->materials[0].normal_map;
    ASSERT_TRUE(a);
    EXPECT_EQ(a.get(), g->materials[1].normal_map.get());
    ASSERT_TRUE(g->materials[1].pbr);
    EXPECT_FALSE(g->materials[1].pbr->base_texture);  // baked into kd, then released
    EXPECT_EQ(a->width, 4);
    fs::remove_all(d);
}

// An occlusion map is kept as its first channel only (glTF reads R), a third of an RGB copy, even
// where the same image is a colour map too (decoded once as each); sanitize keeps it.
TEST(GltfTest, OcclusionIsKeptAsItsRedChannel) {
    const auto d = fx::dir("grey-occlusion");
    auto path = fx::write(d, "scene", {}, [](nlohmann::json& j) {
        j["materials"][0]["occlusionTexture"] = {{"index", 0}};  // normal.png's R
    });
    auto g = tangent::load_gltf(path.string());
    ASSERT_TRUE(g) << g.error();
    tangent::MaterialDesc m = g->materials[0];
    ASSERT_TRUE(m.occlusion_texture && m.normal_map);
    EXPECT_EQ(m.occlusion_texture->channels, 1);
    ASSERT_EQ(m.normal_map->channels, 3);
    ASSERT_EQ(m.occlusion_texture->width, m.normal_map->width);
    for (int y = 0; y < m.normal_map->height; ++y) {
        for (int x = 0; x < m.normal_map->width; ++x) {
            EXPECT_EQ(m.occlusion_texture->at(x, y)[0], m.normal_map->at(x, y)[0]) << x << "," << y;
        }
    }
    const auto grey = m.occlusion_texture;
    EXPECT_TRUE(tangent::sanitize_material(m).empty());
    EXPECT_EQ(m.occlusion_texture, grey);
    fs::remove_all(d);
}

// A loaded material keeps the kd and ks baked from its base colour and metal/rough textures and
// the textures' encoded bytes, not the decoded textures: an edit of its glTF inputs decodes them
// again (once: they stay for the next edit) and bakes what a material that never let them go
// bakes.
TEST(GltfTest, BakedFromTexturesAreReleasedAndDecodedAgainForAnEdit) {
    const auto d = fx::dir("released");
    auto path = fx::write(d, "scene", {}, [](nlohmann::json& j) {
        auto& pbr = j["materials"][0]["pbrMetallicRoughness"];
        pbr["baseColorTexture"] = {{"index", 0}};
        pbr["metallicRoughnessTexture"] = {{"index", 0}};
    });
    auto g = tangent::load_gltf(path.string());
    ASSERT_TRUE(g) << g.error();
    tangent::MaterialDesc m = g->materials[0];
    ASSERT_TRUE(m.pbr && m.resolved_from);
    EXPECT_FALSE(m.pbr->base_texture);
    EXPECT_FALSE(m.pbr->metal_rough_texture);
    ASSERT_TRUE(m.pbr->base_source);
    EXPECT_EQ(m.pbr->base_source, m.pbr->metal_rough_source);  // one image, one source
    EXPECT_GT(m.pbr->base_source->encoded_bytes(), 0u);
    EXPECT_TRUE(m.pbr == m.resolved_from);  // released, not edited
    ASSERT_TRUE(m.diffuse_texture && m.specular_texture);
    // kd and ks are baked when first read (the upload), not at load: their size is known.
    EXPECT_FALSE(m.diffuse_texture.resident());
    EXPECT_FALSE(m.specular_texture.resident());
    EXPECT_GT(m.diffuse_texture.width(), 0);
    // The base colour image is the normal map too: decoded at load for the bake's roughness, it is
    // not left decoded in the map that shares it.
    EXPECT_FALSE(m.normal_map.resident());
    // What the same inputs bake when they were never released.
    tangent::MaterialDesc kept = m;
    auto img = m.pbr->base_source->decode();
    ASSERT_TRUE(img) << img.error();
    kept.pbr->base_texture = kept.pbr->metal_rough_texture = img.value();
    kept.pbr->base_source = kept.pbr->metal_rough_source = nullptr;
    for (tangent::MaterialDesc* x : {&m, &kept}) {
        x->pbr->metallic = 0.3f;
        x->pbr->roughness = 0.6f;
        tangent::resolve_pbr(*x);
    }
    ASSERT_TRUE(m.pbr->base_texture);  // decoded again, and kept for the next edit
    EXPECT_EQ(m.pbr->base_texture, m.pbr->metal_rough_texture);
    EXPECT_EQ(m.pbr->base_texture->pixels, img.value()->pixels);
    EXPECT_EQ(m.diffuse_texture->pixels, kept.diffuse_texture->pixels);
    EXPECT_EQ(m.specular_texture->pixels, kept.specular_texture->pixels);
    EXPECT_EQ(m.shininess, kept.shininess);
    EXPECT_TRUE(m.pbr == m.resolved_from);
    fs::remove_all(d);
}

// Every map a glTF material loads with can be released (RendererDesc::release_uploaded_images
// releases them once uploaded) and decodes again from the file's bytes to the same pixels: the
// normal, occlusion (red only, the same image's bytes as the normal map: counted once) and
// emissive maps, and resolve_pbr's kd and ks, baked again from the released inputs.
TEST(GltfTest, EveryLoadedMapDecodesAgainToTheSamePixelsAfterARelease) {
    const auto d = fx::dir("map-release");
    auto path = fx::write(d, "scene", {}, [](nlohmann::json& j) {
        auto& pbr = j["materials"][0]["pbrMetallicRoughness"];
        pbr["baseColorTexture"] = {{"index", 0}};
        pbr["metallicRoughnessTexture"] = {{"index", 0}};
        j["materials"][0]["occlusionTexture"] = {{"index", 0}};
        j["materials"][0]["emissiveTexture"] = {{"index", 0}};
        j["materials"][0]["emissiveFactor"] = {1.0, 1.0, 1.0};
    });
    auto g = tangent::load_gltf(path.string());
    ASSERT_TRUE(g) << g.error();
    const tangent::MaterialDesc& m = g->materials[0];
    for (const tangent::MapImage* map : m.maps()) {
        ASSERT_TRUE(*map && map->source());
        const std::vector<std::uint8_t> before = map->get()->pixels;
        const int w = map->width(), channels = map->channels();
        EXPECT_TRUE(map->release());
        EXPECT_EQ(map->resident(), nullptr);
        EXPECT_EQ(map->width(), w);
        ASSERT_TRUE(map->get());
        EXPECT_EQ(map->get()->pixels, before);
        EXPECT_EQ(map->channels(), channels);
        EXPECT_EQ(map->error(), "");
    }
    EXPECT_EQ(m.occlusion_texture.channels(), 1);
    EXPECT_EQ(m.occlusion_texture.source()->held_id(), m.normal_map.source()->held_id());
    EXPECT_FALSE(m.pbr->base_texture);  // the bake's own source decoded it, and let it go
    fs::remove_all(d);
}

// A map is decoded when first read, not at load: the header gives its size. A body that does not
// decode then is the map's fallback (a flat normal map here) with the reason naming the image;
// nothing fails at load, and the renderer says it when it draws it.
TEST(GltfTest, MapsDecodeWhenFirstReadAndABrokenBodyIsTheirFallback) {
    const auto d = fx::dir("lazy-maps");
    auto path = fx::write(d, "scene");
    const auto png = d / "normal.png";
    const auto size = fs::file_size(png);
    auto g = tangent::load_gltf(path.string());
    ASSERT_TRUE(g) << g.error();
    const tangent::MapImage& n = g->materials[0].normal_map;
    EXPECT_EQ(n.resident(), nullptr);
    EXPECT_GT(n.width(), 0);
    const int w = n.width();
    ASSERT_TRUE(n.get());
    EXPECT_EQ(n->width, w);
    EXPECT_EQ(n.error(), "");
    // The same file with its image data cut short: the header reads, the body does not.
    fs::resize_file(png, size - 24);
    auto cut = tangent::load_gltf(path.string());
    ASSERT_TRUE(cut) << cut.error();
    EXPECT_TRUE(cut->warnings.empty()) << cut->warnings.front();
    const tangent::MapImage& broken = cut->materials[0].normal_map;
    EXPECT_EQ(broken.get(), tangent::flat_normal_map().get());
    EXPECT_NE(broken.error().find("image 0 ('normal.png')"), std::string::npos) << broken.error();
    // The cut image as a colour map too, read first (the base colour is converted before the normal
    // map): each use keeps its own fallback, the checker for colour and a flat normal map.
    path = fx::write(d, "scene", {}, [](nlohmann::json& j) {
        j["materials"][0]["emissiveTexture"] = {{"index", 0}};
        j["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    });
    fs::resize_file(png, size - 24);
    auto both = tangent::load_gltf(path.string());
    ASSERT_TRUE(both) << both.error();
    const tangent::MaterialDesc& m = both->materials[0];
    EXPECT_EQ(m.normal_map.get(), tangent::flat_normal_map().get());
    EXPECT_EQ(m.emissive_texture.get(), tangent::missing_texture_checker().get());
    fs::remove_all(d);
}

namespace {

// d/assets/level/scene.gltf beside its normal.png, and d/outside/secret.png (a valid 4x4 PNG) that
// the scene's URIs try to reach.
struct Escape {
    fs::path d, scene_dir, outside;
    explicit Escape(const std::string& name)
        : d(fx::dir(name)), scene_dir(d / "assets" / "level"), outside(d / "outside") {
        fs::create_directories(scene_dir);
        fs::create_directories(outside);
        fx::write(scene_dir, "probe");  // writes normal.png and scene.bin
        fs::copy_file(scene_dir / "normal.png", outside / "secret.png");
        fs::copy_file(scene_dir / "scene.bin", outside / "secret.bin");
    }
    ~Escape() { fs::remove_all(d); }
    fs::path with_image_uri(const std::string& uri) const {
        return fx::write(scene_dir, "scene", {},
                         [&](nlohmann::json& j) { j["images"][0]["uri"] = uri; });
    }
};

}  // namespace

// A file reads only what belongs to it: a URI that climbs out of the asset's folder, however it is
// spelled, is refused with one error naming the element and the URI, unless a trusted root holds
// it.
TEST(GltfTest, UrisThatLeaveTheAssetsFolderAreRefused) {
    const Escape e("escape");
    const struct {
        std::string uri, says;
    } cases[] = {
        {"../../outside/secret.png", "leaves the asset's folder"},
        {"%2e%2e/%2E%2E/outside/secret.png", "leaves the asset's folder"},
        {"../../../../../../../../.." + (e.outside / "secret.png").string(),
         "leaves the asset's folder"},
        {(e.outside / "secret.png").string(), "is an absolute path"},
        {"file://" + (e.outside / "secret.png").string(), "is not a relative reference"},
    };
    for (const auto& c : cases) {
        auto g = tangent::load_gltf(e.with_image_uri(c.uri).string());
        ASSERT_FALSE(g) << c.uri;
        EXPECT_NE(g.error().find("image 0 uri '" + c.uri + "' " + c.says), std::string::npos)
            << g.error();
    }
    // A symlink inside the folder that points out is the same escape.
    fs::create_directory_symlink(e.outside, e.scene_dir / "linked");
    auto linked = tangent::load_gltf(e.with_image_uri("linked/secret.png").string());
    ASSERT_FALSE(linked);
    EXPECT_NE(linked.error().find("image 0 uri 'linked/secret.png' leaves"), std::string::npos)
        << linked.error();
    // Buffers too (tinygltf stops at the buffer it cannot read: the error names the file).
    auto buffer = fx::write(e.scene_dir, "scene", {}, [](nlohmann::json& j) {
        j["buffers"][0]["uri"] = "../../outside/secret.bin";
    });
    auto b = tangent::load_gltf(buffer.string());
    ASSERT_FALSE(b);
    EXPECT_NE(b.error().find("resolves to '" + (e.outside / "secret.bin").string() +
                             "', outside the asset's folder"),
              std::string::npos)
        << b.error();
}

TEST(GltfTest, ATrustedRootMayBeRead) {
    const Escape e("trusted");
    const fs::path scene = e.with_image_uri("../../outside/secret.png");
    tangent::GltfLoadOptions opt;
    opt.trusted_roots = {e.outside.string()};
    auto g = tangent::load_gltf(scene.string(), opt);
    ASSERT_TRUE(g) << g.error();
    ASSERT_TRUE(g->materials[0].normal_map);
    EXPECT_EQ(g->materials[0].normal_map->width, 4);  // the real image, not the flat default
    // Its own folder and below are always fine.
    fs::create_directories(e.scene_dir / "textures");
    fs::copy_file(e.scene_dir / "normal.png", e.scene_dir / "textures" / "n.png");
    auto own = tangent::load_gltf(e.with_image_uri("textures/./n.png").string());
    ASSERT_TRUE(own) << own.error();
    EXPECT_EQ(own->materials[0].normal_map->width, 4);
}

// tangent-tangents writes images back as they came: a data-URI image stays the same data URI
// (it used to become {"bufferView": -1}, which the glTF validator rejects).
TEST(GltfTest, TangentsKeepADataUriImage) {
    const auto d = fx::dir("datauri");
    const fs::path plain = fx::write(d, "plain");
    std::ifstream png(d / "normal.png", std::ios::binary);
    const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(png)), {});
    const std::string uri =
        "data:image/png;base64," + tinygltf::base64_encode(bytes.data(), unsigned(bytes.size()));
    const fs::path in =
        fx::write(d, "inline", {}, [&](nlohmann::json& j) { j["images"][0]["uri"] = uri; });
    const fs::path out = d / "out" / "inline.gltf";
    fs::create_directories(out.parent_path());
    auto r = tangent::write_gltf_tangents(in.string(), out.string(), false);
    ASSERT_TRUE(r) << r.error();
    std::ifstream written(out);
    const auto j = nlohmann::json::parse(written);
    ASSERT_EQ(j["images"].size(), 1u);
    EXPECT_EQ(j["images"][0].value("uri", ""), uri);
    EXPECT_FALSE(j["images"][0].contains("bufferView"));
    auto g = tangent::load_gltf(out.string());
    ASSERT_TRUE(g) << g.error();
    EXPECT_EQ(g->materials[0].normal_map->width, 4);
    fs::remove_all(d);
}

// Node animations load with their keys; each broken rule is one error naming the animation and
// channel; morph-target weights are left out with a warning.
TEST(GltfTest, AnimationsLoadAndBrokenOnesAreOneErrorNamingTheChannel) {
    const auto d = fx::dir("anim");
    auto ok = tangent::load_gltf(
        fx::write(d, "anim", {}, [](nlohmann::json& j) {
            fx::add_channel(j, 0, "translation", {0, 1, 2}, {0, 0, 0, 1, 0, 0, 1, 1, 0});
            fx::add_channel(j, 0, "rotation", {0, 1}, {0, 0, 0, 1, 0, 0.7071f, 0, 0.7071f}, "STEP");
        }).string());
    ASSERT_TRUE(ok) << ok.error();
    ASSERT_EQ(ok->animations.size(), 1u);
    ASSERT_EQ(ok->animations[0].channels.size(), 2u);
    EXPECT_EQ(ok->animations[0].duration(), 2.0);
    EXPECT_EQ(ok->animations[0].channels[1].interpolation, tangent::Interpolation::Step);
    EXPECT_EQ(tangent::sample_vector(ok->animations[0].channels[0], 1.5), glm::dvec3(1, 0.5, 0));

    const struct {
        std::function<void(nlohmann::json&)> edit;
        const char* says;
    } bad[] = {
        {[](nlohmann::json& j) {
             fx::add_channel(j, 0, "translation", {0, 0}, {0, 0, 0, 1, 1, 1});
         },
         "animation 0 channel 0: input time 1"},
        {[](nlohmann::json& j) {
             fx::add_channel(j, 0, "translation", {0, 1}, {0, 0, 0});
         },
         "animation 0 channel 0: 3 output values for 2 keyframes"},
        {[](nlohmann::json& j) {
             fx::add_channel(j, 0, "translation", {0, 1}, {0, 0, 0, 1, 1, 1}, "BEZIER");
         },
         "unknown interpolation 'BEZIER'"},
        {[](nlohmann::json& j) {
             fx::add_channel(j, 9, "scale", {0, 1}, {1, 1, 1, 2, 2, 2});
         },
         "target node 9 out of range"},
        {[](nlohmann::json& j) {
             j["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
             fx::add_channel(j, 0, "scale", {0, 1}, {1, 1, 1, 2, 2, 2});
         },
         "has a matrix"},
    };
    for (const auto& b : bad) {
        auto g = tangent::load_gltf(fx::write(d, "bad", {}, b.edit).string());
        ASSERT_FALSE(g) << b.says;
        EXPECT_NE(g.error().find(b.says), std::string::npos) << g.error();
        EXPECT_EQ(g.error().rfind((d / "bad.gltf").string(), 0), 0u) << g.error();
    }
    auto weights =
        tangent::load_gltf(fx::write(d, "weights", {}, [](nlohmann::json& j) {
                               fx::add_channel(j, 0, "weights", {0, 1}, {0, 0, 0, 1, 1, 1});
                           }).string());
    ASSERT_TRUE(weights) << weights.error();
    EXPECT_TRUE(weights->animations[0].channels.empty());
    bool warned = false;
    for (const auto& w : weights->warnings) {
        warned |= w.find("morph-target weights") != std::string::npos;
    }
    EXPECT_TRUE(warned);
    fs::remove_all(d);
}

// An orthographic glTF camera frames the scene with an orthographic projection: ymag is half the
// view's height, the viewport's aspect gives the width, and sizes do not shrink with distance.
TEST(GltfTest, OrthographicCamerasProjectOrthographically) {
    const auto d = fx::dir("ortho");
    auto g = tangent::load_gltf(
        fx::write(d, "ortho", {}, [](nlohmann::json& j) {
            j["cameras"][0] = {
                {"type", "orthographic"},
                {"orthographic", {{"xmag", 3.0}, {"ymag", 2.0}, {"znear", 0.5}, {"zfar", 50.0}}}};
        }).string());
    ASSERT_TRUE(g) << g.error();
    const tangent::GltfNode& eye = g->nodes[2];
    ASSERT_TRUE(eye.camera);
    EXPECT_TRUE(eye.camera->orthographic);
    EXPECT_EQ(eye.camera->ymag, 2.0);
    tangent::Scene scene;
    const tangent::NodeHandle n = scene.create_node({}, "eye");
    ASSERT_TRUE(scene.set_camera(n, *eye.camera));
    scene.update();
    const tangent::CameraDesc cam = scene.frame(400, 200).camera;
    const glm::dmat4 vp = cam.projection * cam.view;
    auto ndc = [&](glm::dvec3 p) {
        const glm::dvec4 c = vp * glm::dvec4(p, 1.0);
        return glm::dvec3(c) / c.w;
    };
    EXPECT_NEAR(ndc({0, 2, -10}).y, 1.0, 1e-9);  // ymag up
    EXPECT_NEAR(ndc({4, 0, -10}).x, 1.0, 1e-9);  // ymag x aspect 2 across
    EXPECT_NEAR(ndc({4, 0, -40}).x, 1.0, 1e-9);  // the same size further away
    fs::remove_all(d);
}

// KHR_lights_punctual spots keep their cone; inner > outer is clamped to outer with a warning
// naming the light, a bad outer angle takes glTF's default with a warning.
TEST(GltfTest, SpotLightsKeepTheirConeAndBadConesAreClampedWithAWarning) {
    const auto d = fx::dir("spot");
    auto load = [&](double inner, double outer) {
        return tangent::load_gltf(
            fx::write(d, "spot", {}, [&](nlohmann::json& j) {
                auto& l = j["extensions"]["KHR_lights_punctual"]["lights"][0];
                l = {{"type", "spot"},
                     {"name", "torch"},
                     {"spot", {{"innerConeAngle", inner}, {"outerConeAngle", outer}}}};
            }).string());
    };
    auto ok = load(0.1, 0.4);
    ASSERT_TRUE(ok) << ok.error();
    ASSERT_TRUE(ok->nodes[1].light && ok->nodes[1].light->spot);
    EXPECT_EQ(ok->nodes[1].light->spot->inner, 0.1);
    EXPECT_EQ(ok->nodes[1].light->spot->outer, 0.4);
    auto swapped = load(0.5, 0.3);
    ASSERT_TRUE(swapped) << swapped.error();
    EXPECT_EQ(swapped->nodes[1].light->spot->inner, 0.3);
    auto warned = [](const tangent::GltfScene& g, const char* what) {
        for (const auto& w : g.warnings) {
            if (w.find("light 'torch'") != std::string::npos && w.find(what) != std::string::npos) {
                return true;
            }
        }
        return false;
    };
    EXPECT_TRUE(warned(*swapped, "clamped to it"));
    auto wide = load(0.1, 3.0);
    ASSERT_TRUE(wide) << wide.error();
    EXPECT_NEAR(wide->nodes[1].light->spot->outer, 0.785398, 1e-5);
    EXPECT_TRUE(warned(*wide, "outside (0, pi/2]"));
    fs::remove_all(d);
}

// alphaMode: MASK keeps its cutoff and the base texture's alpha through resolve_pbr; BLEND and
// unknown modes are drawn OPAQUE with a warning; a bad cutoff is 0.5 with a warning.
TEST(GltfTest, AlphaModesLoadWithTheirCutoff) {
    const auto d = fx::dir("alpha");
    write_rgba(d / "base.png", 8, 4);
    auto load = [&](nlohmann::json mode) {
        return tangent::load_gltf(
            fx::write(d, "alpha", {}, [&](nlohmann::json& j) {
                j["images"].push_back({{"uri", "base.png"}});
                j["textures"].push_back({{"source", 1}});
                auto& m = j["materials"][0];
                m["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 1}};
                m.update(mode);
            }).string());
    };
    auto mask = load({{"alphaMode", "MASK"}, {"alphaCutoff", 0.25}});
    ASSERT_TRUE(mask) << mask.error();
    const tangent::MaterialDesc& m = mask->materials[0];
    EXPECT_EQ(m.alpha_mode, tangent::AlphaMode::Mask);
    EXPECT_EQ(m.alpha_cutoff, 0.25f);
    ASSERT_EQ(m.diffuse_texture->channels, 4);  // kd keeps the coverage
    EXPECT_EQ(m.diffuse_texture->at(0, 0)[3], 0);
    EXPECT_EQ(m.diffuse_texture->at(7, 0)[3], 255);
    auto opaque = load({{"alphaMode", "OPAQUE"}});
    ASSERT_TRUE(opaque) << opaque.error();
    EXPECT_EQ(opaque->materials[0].diffuse_texture->channels, 3);
    auto blend =
        load({{"alphaMode", "BLEND"},
              {"pbrMetallicRoughness",
               {{"baseColorTexture", {{"index", 1}}}, {"baseColorFactor", {1, 1, 1, 0.5}}}}});
    ASSERT_TRUE(blend) << blend.error();
    EXPECT_EQ(blend->materials[0].alpha_mode, tangent::AlphaMode::Blend);
    EXPECT_EQ(blend->materials[0].alpha, 0.5f);
    ASSERT_EQ(blend->materials[0].diffuse_texture->channels, 4);  // kd keeps the coverage
    EXPECT_TRUE(blend->warnings.empty()) << blend->warnings.front();
    const struct {
        const char* mode;
        const char* says;
    } warned_cases[] = {{R"({"alphaMode": "SOFT"})", "'SOFT'"},
                        {R"({"alphaMode": "MASK", "alphaCutoff": -1})", "alphaCutoff"}};
    for (const auto& [mode, says] : warned_cases) {
        auto g = load(nlohmann::json::parse(mode));
        ASSERT_TRUE(g) << g.error();
        bool warned = false;
        for (const auto& w : g->warnings) {
            warned |= w.find(says) != std::string::npos;
        }
        EXPECT_TRUE(warned) << says;
    }
    fs::remove_all(d);
}

// textureInfo as glTF reads it: texCoord, KHR_texture_transform (which may override texCoord) and
// the texture's sampler, per texture; TEXCOORD_1 is read when the primitive has it.
TEST(GltfTest, TextureTransformsSamplersAndTexcoord1Load) {
    const auto d = fx::dir("mapping");
    write_rgba(d / "base.png", 8, 4);
    auto load = [&](const std::function<void(nlohmann::json&)>& edit) {
        return tangent::load_gltf(
            fx::write(d, "mapping", {}, [&](nlohmann::json& j) {
                j["images"].push_back({{"uri", "base.png"}});
                j["textures"].push_back({{"source", 1}, {"sampler", 0}});
                j["samplers"] = {
                    {{"wrapS", 33071}, {"wrapT", 33648}, {"magFilter", 9728}, {"minFilter", 9729}}};
                auto& prim = j["meshes"][0]["primitives"][0];
                prim["attributes"]["TEXCOORD_1"] = 2;
                prim["attributes"]["COLOR_0"] = 1;
                auto& m = j["materials"][0];
                m["occlusionTexture"] = {{"index", 1}, {"texCoord", 1}};
                m["emissiveTexture"] = {{"index", 1},
                                        {"extensions",
                                         {{"KHR_texture_transform",
                                           {{"offset", {0.5, -0.25}},
                                            {"rotation", 1.5},
                                            {"scale", {2, 3}},
                                            {"texCoord", 1}}}}}};
                if (edit) {
                    edit(j);
                }
            }).string());
    };
    auto g = load({});
    ASSERT_TRUE(g) << g.error();
    const tangent::MaterialDesc& m = g->materials[0];
    EXPECT_EQ(m.occlusion_uv.texcoord, 1);
    EXPECT_TRUE(m.occlusion_uv.identity());
    EXPECT_EQ(m.occlusion_uv.wrap_s, tangent::Wrap::ClampToEdge);
    EXPECT_EQ(m.occlusion_uv.wrap_t, tangent::Wrap::MirroredRepeat);
    EXPECT_TRUE(m.occlusion_uv.nearest_mag);
    EXPECT_FALSE(m.occlusion_uv.mipmaps);  // minFilter LINEAR
    EXPECT_EQ(m.emissive_uv.texcoord, 1);
    EXPECT_EQ(m.emissive_uv.offset, glm::vec2(0.5f, -0.25f));
    EXPECT_EQ(m.emissive_uv.rotation, 1.5f);
    EXPECT_EQ(m.emissive_uv.scale, glm::vec2(2.0f, 3.0f));
    EXPECT_TRUE(m.normal_uv.identity());  // the normal texture has no sampler: REPEAT, mipmaps
    EXPECT_EQ(m.normal_uv.wrap_s, tangent::Wrap::Repeat);
    EXPECT_TRUE(m.normal_uv.mipmaps);
    const tangent::Mesh& mesh = g->primitives[0].mesh->mesh;
    ASSERT_EQ(mesh.uvs1.size(), mesh.positions.size());
    EXPECT_EQ(mesh.uvs1, mesh.uvs);
    ASSERT_EQ(mesh.colors.size(), mesh.positions.size());  // COLOR_0: the normals' VEC3, alpha 1
    EXPECT_EQ(mesh.colors[0], glm::vec4(0.0f, 0.0f, 1.0f, 1.0f));

    // Bad input: one warning naming the element, and the documented default.
    const struct {
        const char* ext;
        const char* says;
    } warned[] = {{R"({"offset": [1, "x"]})", "offset is not two finite numbers"},
                  {R"({"scale": [1]})", "scale is not two finite numbers"},
                  {R"({"rotation": "left"})", "rotation is not a finite number"},
                  {R"({"texCoord": 4})", "texCoord 4 not supported"}};
    for (const auto& [ext, says] : warned) {
        auto b = load([&](nlohmann::json& j) {
            j["materials"][0]["emissiveTexture"]["extensions"]["KHR_texture_transform"] =
                nlohmann::json::parse(ext);
        });
        ASSERT_TRUE(b) << b.error();
        bool found = false;
        for (const auto& w : b->warnings) {
            found |=
                w.find(says) != std::string::npos && w.find("emissiveTexture") != std::string::npos;
        }
        EXPECT_TRUE(found) << says;
        const tangent::TextureMapping& e = b->materials[0].emissive_uv;
        EXPECT_TRUE(std::isfinite(e.offset.x) && std::isfinite(e.scale.x) && e.texcoord <= 1);
    }
    auto sampler = load([](nlohmann::json& j) { j["samplers"][0]["wrapS"] = 1234; });
    ASSERT_TRUE(sampler) << sampler.error();
    EXPECT_EQ(sampler->materials[0].occlusion_uv.wrap_s, tangent::Wrap::Repeat);
    // TEXCOORD_1 with the wrong count is an error naming it.
    auto short_uv1 = load([](nlohmann::json& j) {
        j["accessors"].push_back(
            {{"bufferView", 2}, {"componentType", 5126}, {"count", 2}, {"type", "VEC2"}});
        j["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_1"] = 4;
    });
    ASSERT_FALSE(short_uv1);
    EXPECT_NE(short_uv1.error().find("TEXCOORD_1 has 2 elements"), std::string::npos)
        << short_uv1.error();
    auto short_colour = load([](nlohmann::json& j) {
        j["accessors"].push_back(
            {{"bufferView", 1}, {"componentType", 5126}, {"count", 2}, {"type", "VEC3"}});
        j["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = 4;
    });
    ASSERT_FALSE(short_colour);
    EXPECT_NE(short_colour.error().find("COLOR_0 has 2 elements"), std::string::npos)
        << short_colour.error();
    fs::remove_all(d);
}

// MSFT_lod: node 0 names node 4, whose mesh is the quad's left half (2 of its 4 triangles), as its
// coarser copy. Node 0 draws a primitive carrying it as an authored level (its own vertices after
// the quad's), node 4 draws nothing, node 3 (the same mesh, no MSFT_lod) the plain quad, and no
// primitive is left that no node draws; ids that name no other node with a mesh are said and
// ignored.
TEST(GltfTest, MsftLodNodesBecomeTheLevelsOfDetailOfTheNodeThatNamesThem) {
    const auto d = fx::dir("msft-lod");
    const auto path = fx::write(d, "lod", {}, [](nlohmann::json& j) {
        j["accessors"].push_back(
            {{"bufferView", 3}, {"componentType", 5123}, {"count", 6}, {"type", "SCALAR"}});
        j["meshes"].push_back(
            {{"name", "half"},
             {"primitives",
              {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}},
                {"indices", 4},
                {"material", 0}}}}});
        j["nodes"].push_back({{"name", "quad, coarser"}, {"mesh", 1}});
        j["nodes"][0]["extensions"]["MSFT_lod"] = {{"ids", {4, 99, 1}}};  // 1: the lamp
        j["extensionsUsed"].push_back("MSFT_lod");
    });
    auto g = tangent::load_gltf(path.string());
    ASSERT_TRUE(g) << g.error();
    ASSERT_EQ(g->nodes.size(), 5u);
    EXPECT_TRUE(g->nodes[4].primitives.empty());
    ASSERT_EQ(g->nodes[0].primitives.size(), 1u);
    ASSERT_EQ(g->nodes[3].primitives.size(), 1u);
    ASSERT_EQ(g->primitives.size(), 2u);
    const tangent::Mesh& plain = g->primitives[std::size_t(g->nodes[3].primitives[0])].mesh->mesh;
    const tangent::Mesh& with = g->primitives[std::size_t(g->nodes[0].primitives[0])].mesh->mesh;
    EXPECT_TRUE(plain.lods.empty());
    ASSERT_EQ(with.lods.size(), 1u);
    EXPECT_EQ(with.indices, plain.indices);
    ASSERT_EQ(with.lods[0].size(), 6u);
    for (std::size_t k = 0; k < 6; ++k) {
        const std::uint32_t v = with.lods[0][k];
        ASSERT_GE(v, plain.vertex_count());
        EXPECT_EQ(with.positions[v], plain.positions[plain.indices[k]]) << k;
    }
    EXPECT_EQ(g->primitives[std::size_t(g->nodes[0].primitives[0])].material, 0);
    ASSERT_EQ(g->warnings.size(), 2u);
    EXPECT_EQ(g->warnings[0],
              path.string() + ": node 0: MSFT_lod: id 99 is not another node; ignored");
    EXPECT_EQ(g->warnings[1], path.string() + ": node 0: MSFT_lod: node 1 has no mesh; ignored");
    // Two nodes naming each other: both still draw, each with the other as its level.
    const auto both = fx::write(d, "cycle", {}, [](nlohmann::json& j) {
        j["nodes"][0]["extensions"]["MSFT_lod"] = {{"ids", {3}}};
        j["nodes"][3]["extensions"]["MSFT_lod"] = {{"ids", {0}}};
    });
    auto c = tangent::load_gltf(both.string());
    ASSERT_TRUE(c) << c.error();
    for (const int n : {0, 3}) {
        ASSERT_EQ(c->nodes[std::size_t(n)].primitives.size(), 1u) << n;
        EXPECT_EQ(c->primitives[std::size_t(c->nodes[std::size_t(n)].primitives[0])]
                      .mesh->mesh.lods.size(),
                  1u)
            << n;
    }
    fs::remove_all(d);
}

// Sparse accessors (glTF 2.0 3.6.2.3): the values replace the elements at their indices, over the
// accessor's buffer view or over zeros where it has none; a bad index or count is one error
// naming the accessor.
TEST(GltfTest, SparseAccessorsReplaceTheirElements) {
    const auto d = fx::dir("sparse");
    // Indices (unsigned short 2, 5; unsigned byte 0) and values (two VEC3s, one VEC2), in a
    // second buffer.
    std::vector<unsigned char> extra;
    auto put = [&](const void* p, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        extra.insert(extra.end(), b, b + n);
    };
    const std::uint16_t at[2] = {2, 5};
    const float moved[6] = {-1, -1, 0.5f, 1, -1, -0.5f};
    const std::uint8_t uv_at[4] = {1, 0, 0, 0};
    const float uv[2] = {0.25f, 0.75f};
    put(at, 4);
    put(moved, 24);
    put(uv_at, 4);
    put(uv, 8);
    auto sparse = [&](int count, int index_type) {
        return [=](nlohmann::json& j) {
            j["buffers"].push_back(
                {{"uri", "data:application/octet-stream;base64," + fx::base64(extra)},
                 {"byteLength", extra.size()}});
            auto& views = j["bufferViews"];
            views.push_back({{"buffer", 1}, {"byteOffset", 0}, {"byteLength", 4}});
            views.push_back({{"buffer", 1}, {"byteOffset", 4}, {"byteLength", 24}});
            views.push_back({{"buffer", 1}, {"byteOffset", 28}, {"byteLength", 4}});
            views.push_back({{"buffer", 1}, {"byteOffset", 32}, {"byteLength", 8}});
            j["accessors"][0]["sparse"] = {
                {"count", count},
                {"indices", {{"bufferView", 4}, {"componentType", index_type}}},
                {"values", {{"bufferView", 5}}}};
            j["accessors"][0]["min"] = {-1, -1, -0.5};
            j["accessors"][0]["max"] = {1, 1, 0.5};
            // TEXCOORD_0 without a buffer view: zeros, one element set.
            j["accessors"][2].erase("bufferView");
            j["accessors"][2]["sparse"] = {
                {"count", 1},
                {"indices", {{"bufferView", 6}, {"componentType", 5121}}},
                {"values", {{"bufferView", 7}}}};
        };
    };
    auto g = tangent::load_gltf(fx::write(d, "sparse", {}, sparse(2, 5123)).string());
    ASSERT_TRUE(g) << g.error();
    const tangent::Mesh& mesh = g->primitives[0].mesh->mesh;
    const fx::Quad q;
    for (std::size_t i = 0; i < 6; ++i) {
        const glm::vec3 want = i == 2   ? glm::vec3(-1, -1, 0.5f)
                               : i == 5 ? glm::vec3(1, -1, -0.5f)
                                        : glm::vec3(q.positions[3 * i], q.positions[3 * i + 1],
                                                    q.positions[3 * i + 2]);
        EXPECT_EQ(mesh.positions[i], want) << i;
    }
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(mesh.uvs[i], i == 1 ? glm::vec2(0.25f, 0.75f) : glm::vec2(0.0f)) << i;
    }
    expect_error(fx::write(d, "count", {}, sparse(7, 5123)),
                 {"POSITION", "accessor 0", "sparse count 7 is not in 1..6"});
    expect_error(fx::write(d, "type", {}, sparse(2, 5126)),
                 {"accessor 0", "indices' component type 5126"});
    expect_error(fx::write(d, "index", {},
                           [&](nlohmann::json& j) {
                               sparse(2, 5123)(j);
                               // The indices read from the values: 0.5f as an unsigned int.
                               j["accessors"][0]["sparse"]["indices"] = {
                                   {"bufferView", 5}, {"byteOffset", 8}, {"componentType", 5125}};
                           }),
                 {"accessor 0", "sparse index 1056964608 (entry 0) is not below"});
    expect_error(fx::write(d, "short", {},
                           [&](nlohmann::json& j) {
                               sparse(2, 5123)(j);
                               j["bufferViews"][5]["byteLength"] = 12;  // one value of two
                           }),
                 {"accessor 0", "sparse values", "do not fit buffer view 5"});
    fs::remove_all(d);
}

// Skins and morph targets are not drawn yet (issue 30): a file that has them loads, drawn in the
// bind pose and as its base mesh, and says so, one warning each.
TEST(GltfTest, SkinsAndMorphTargetsAreSaidNotSilentlyDropped) {
    const fs::path dir = fs::path(TANGENT_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / "gltf";
    auto has = [](const tangent::GltfScene& g, const std::string& what) {
        return std::any_of(g.warnings.begin(), g.warnings.end(),
                           [&](const std::string& w) { return w.find(what) != std::string::npos; });
    };
    auto skin = tangent::load_gltf((dir / "made-skin.gltf").string());
    ASSERT_TRUE(skin) << skin.error();
    EXPECT_TRUE(has(*skin, "1 skin(s) not supported yet: skinned meshes are drawn in their bind"));
    auto morph = tangent::load_gltf((dir / "made-morph.gltf").string());
    ASSERT_TRUE(morph) << morph.error();
    EXPECT_TRUE(has(*morph, "has morph targets, not supported yet: its base mesh is drawn"));
    EXPECT_FALSE(has(*morph, "skin(s)"));
}
