// Untrusted glTF files (mods, downloads): a file's declared sizes never make the importer read
// outside its bytes, and its numbers never make it allocate past GltfBudgets. Every crash input a
// fuzzer finds gets its regression test here, the input built by the test itself.
#include <tangent/gltf.hpp>
#include <tangent/image.hpp>
#include <tangent/map_image.hpp>
#include <tangent/texture_io.hpp>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/strutil.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
using Bytes = std::vector<std::uint8_t>;

void append(Bytes& to, const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    to.insert(to.end(), b, b + n);
    while (to.size() % 4) {
        to.push_back(0);
    }
}

// A 4x4 RGB PNG, encoded by OpenImageIO into memory.
Bytes png_bytes() {
    std::vector<unsigned char> px(4 * 4 * 3, 200);
    std::vector<unsigned char> file;
    OIIO::Filesystem::IOVecOutput vec(file);
    auto out = OIIO::ImageOutput::create("x.png");
    OIIO::ImageSpec spec(4, 4, 3, OIIO::TypeDesc::UINT8);
    OIIO::Filesystem::IOProxy* proxy = &vec;
    spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    EXPECT_TRUE(out && out->open("x.png", spec));
    out->write_image(OIIO::TypeDesc::UINT8, px.data());
    out->close();
    return Bytes(file.begin(), file.end());
}

// A textured triangle whose PNG lives in bufferView 1, and an animated node: the shape of the
// files the fuzzer found the out-of-bounds read with.
struct Asset {
    json doc;
    Bytes bin;

    Asset() {
        const float pos[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
        const float uv[] = {0, 0, 1, 0, 0, 1};
        const float times[] = {0, 1};
        const float moves[] = {0, 0, 0, 1, 0, 0};
        auto view = [&](const void* p, std::size_t n) {
            const std::size_t off = bin.size();
            append(bin, p, n);
            doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", off}, {"byteLength", n}});
            return doc["bufferViews"].size() - 1;
        };
        auto accessor = [&](std::size_t v, int count, const char* type) {
            doc["accessors"].push_back(
                {{"bufferView", v}, {"componentType", 5126}, {"count", count}, {"type", type}});
        };
        doc["asset"] = {{"version", "2.0"}};
        accessor(view(pos, sizeof pos), 3, "VEC3");
        const Bytes png = png_bytes();
        doc["images"] = {{{"bufferView", view(png.data(), png.size())}, {"mimeType", "image/png"}}};
        accessor(view(uv, sizeof uv), 3, "VEC2");
        accessor(view(times, sizeof times), 2, "SCALAR");
        doc["accessors"][2]["min"] = {0.0};
        doc["accessors"][2]["max"] = {1.0};
        accessor(view(moves, sizeof moves), 2, "VEC3");
        doc["textures"] = {{{"source", 0}}};
        doc["materials"] = {{{"pbrMetallicRoughness",
                              {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0}}}}};
        doc["meshes"] = {
            {{"primitives",
              {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"material", 0}}}}}};
        doc["nodes"] = {{{"mesh", 0}}, {{"name", "mover"}}};
        doc["scenes"] = {{{"nodes", {0, 1}}}};
        doc["animations"] = {
            {{"samplers", {{{"input", 2}, {"output", 3}}}},
             {"channels", {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "translation"}}}}}}}};
        doc["buffers"] = {{{"byteLength", bin.size()}}};
    }
    const json& image_view() const { return doc["bufferViews"][1]; }
};

// `doc` and `bin` as a .glb: header, JSON chunk, BIN chunk (whose declared length may differ from
// the bytes that follow it: `bin_extra`).
Bytes glb(const json& doc, const Bytes& bin, int bin_extra = 0) {
    std::string text = doc.dump();
    while (text.size() % 4) {
        text += ' ';
    }
    Bytes out(12, 0);
    auto u32 = [&](std::uint32_t v) { append(out, &v, 4); };
    u32(std::uint32_t(text.size()));
    u32(0x4E4F534Au);
    out.insert(out.end(), text.begin(), text.end());
    u32(std::uint32_t(int(bin.size()) + bin_extra));
    u32(0x004E4942u);
    out.insert(out.end(), bin.begin(), bin.end());
    const std::uint32_t header[] = {0x46546C67u, 2, std::uint32_t(out.size())};
    std::memcpy(out.data(), header, sizeof header);
    return out;
}

// `doc` as a .gltf whose buffer 0 is a data URI of `bin`.
Bytes gltf(json doc, const Bytes& bin) {
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," +
                               OIIO::Strutil::base64_encode(std::string_view(
                                   reinterpret_cast<const char*>(bin.data()), bin.size()));
    const std::string text = doc.dump();
    return Bytes(text.begin(), text.end());
}

tangent::Result<tangent::GltfScene> load(const Bytes& b, const tangent::GltfBudgets& budgets = {}) {
    tangent::GltfLoadOptions options;
    options.budgets = budgets;
    // An allocation of exactly the file's size, so that ASan sees a read one byte past it.
    const std::unique_ptr<std::uint8_t[]> exact(new std::uint8_t[b.size()]);
    std::memcpy(exact.get(), b.data(), b.size());
    return tangent::load_gltf_from_memory({exact.get(), b.size()}, "mod.glb",
                                          "/nonexistent-tangent-mod", options);
}

std::string error_of(const Bytes& b, const tangent::GltfBudgets& budgets = {}) {
    auto r = load(b, budgets);
    return r ? std::string("(loaded)") : r.error();
}

}  // namespace

TEST(UntrustedGltfTest, TheFixtureLoadsAndItsImageDecodes) {
    const Asset a;
    for (const Bytes& file : {glb(a.doc, a.bin), gltf(a.doc, a.bin)}) {
        auto r = load(file);
        ASSERT_TRUE(r) << r.error();
        ASSERT_EQ(r->materials.size(), 1u);
        const tangent::Image8* img = r->materials[0].diffuse_texture.get();
        ASSERT_NE(img, nullptr);
        EXPECT_EQ(img->width, 4);
        EXPECT_EQ(img->pixels[0], 200);
    }
}

// The fuzzer's finding: buffers[0].byteLength short of the end of the image's bufferView, the BIN
// chunk as it was. tinygltf 2.7 handed the image callback the view's range past the buffer (a
// heap-buffer-overflow read under ASan; libpng fed the heap bytes after it in a release build).
TEST(UntrustedGltfTest, AnImageViewPastItsBufferIsRefusedNamingBoth) {
    const Asset a;
    const std::uint64_t end = a.image_view()["byteOffset"].get<std::uint64_t>() +
                              a.image_view()["byteLength"].get<std::uint64_t>();
    const std::uint64_t view_length = a.image_view()["byteLength"];
    for (std::uint64_t shortfall : {std::uint64_t(1), view_length / 2, view_length}) {
        json doc = a.doc;
        doc["buffers"][0]["byteLength"] = end - shortfall;
        // The .glb keeps its BIN chunk as it was; the .gltf's data URI holds just byteLength.
        const Bytes held(a.bin.begin(), a.bin.begin() + std::ptrdiff_t(end - shortfall));
        for (const Bytes& file : {glb(doc, a.bin), gltf(doc, held)}) {
            const std::string e = error_of(file);
            EXPECT_NE(e.find("mod.glb: bufferViews[1]: byteOffset"), std::string::npos) << e;
            EXPECT_NE(e.find("is past buffers[0]'s byteLength " + std::to_string(end - shortfall)),
                      std::string::npos)
                << e;
        }
    }
}

TEST(UntrustedGltfTest, AViewWhoseEndOverflowsIsRefused) {
    Asset a;
    a.doc["bufferViews"][1]["byteOffset"] = UINT64_MAX;
    const std::string e = error_of(glb(a.doc, a.bin));
    EXPECT_NE(e.find("bufferViews[1]: byteOffset 18446744073709551615 + byteLength"),
              std::string::npos)
        << e;
}

TEST(UntrustedGltfTest, ABufferPastTheBinChunkIsRefused) {
    Asset a;
    a.doc["buffers"][0]["byteLength"] = a.bin.size() + 4;
    a.doc["bufferViews"][1]["byteLength"] = a.image_view()["byteLength"].get<int>() + 4;
    const std::string e = error_of(glb(a.doc, a.bin));
    EXPECT_NE(e.find("buffers[0]: byteLength " + std::to_string(a.bin.size() + 4) +
                     " is past the BIN chunk's " + std::to_string(a.bin.size()) + " bytes"),
              std::string::npos)
        << e;
}

// tinygltf 2.7 checks a BIN chunk's length against the file without its 8-byte chunk header, so a
// chunk that says it is 8 bytes longer than what follows read 8 bytes past the file.
TEST(UntrustedGltfTest, ABinChunkRunningPastTheFileIsRefused) {
    Asset a;
    a.doc["buffers"][0]["byteLength"] = a.bin.size() + 8;
    const std::string e = error_of(glb(a.doc, a.bin, 8));
    EXPECT_NE(e.find("mod.glb: Invalid glTF binary: the BIN chunk's " +
                     std::to_string(a.bin.size() + 8) + " bytes end at byte"),
              std::string::npos)
        << e;
}

TEST(UntrustedGltfTest, ADataUriShorterThanItsByteLengthIsRefused) {
    Asset a;
    Bytes shorter(a.bin.begin(), a.bin.end() - 3);
    const std::string e = error_of(gltf(a.doc, shorter));
    EXPECT_NE(e.find("buffers[0]: its data URI holds " + std::to_string(shorter.size()) +
                     " bytes, not the byteLength " + std::to_string(a.bin.size())),
              std::string::npos)
        << e;
}

TEST(UntrustedGltfTest, AZeroLengthBufferIsRefused) {
    Asset a;
    // No view uses it: tinygltf 2.7 threw std::out_of_range out of buffer.data.at(0).
    a.doc["buffers"].push_back({{"byteLength", 0}});
    const std::string e = error_of(glb(a.doc, a.bin));
    EXPECT_NE(e.find("buffers[1]: byteLength is missing or not a positive integer"),
              std::string::npos)
        << e;
}

namespace {

// The standard CRC-32 of PNG chunks.
std::uint32_t crc32(const std::uint8_t* p, std::size_t n) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (std::size_t i = 0; i < n; ++i) {
        c ^= p[i];
        for (int k = 0; k < 8; ++k) {
            c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
        }
    }
    return ~c;
}

// A 4x4 PNG whose header says `side` x `side` (its IHDR CRC made right): a tiny file asking for a
// big decode.
Bytes png_claiming(std::uint32_t side) {
    Bytes png = png_bytes();
    const std::uint8_t be[4] = {std::uint8_t(side >> 24), std::uint8_t(side >> 16),
                                std::uint8_t(side >> 8), std::uint8_t(side)};
    std::memcpy(&png[16], be, 4);
    std::memcpy(&png[20], be, 4);
    const std::uint32_t crc = crc32(&png[12], 17);
    const std::uint8_t crc_be[4] = {std::uint8_t(crc >> 24), std::uint8_t(crc >> 16),
                                    std::uint8_t(crc >> 8), std::uint8_t(crc)};
    std::memcpy(&png[29], crc_be, 4);
    return png;
}

}  // namespace

TEST(UntrustedGltfTest, ATinyPngAskingForAGibibyteIsRefusedByTheDefaultBudget) {
    Asset a;
    const Bytes big = png_claiming(16384);  // 16384^2 x 4 = 1 GiB, plus the mesh's accessors
    Bytes bin = a.bin;
    const std::size_t off = bin.size();
    append(bin, big.data(), big.size());
    a.doc["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", off}, {"byteLength", big.size()}});
    a.doc["images"][0]["bufferView"] = a.doc["bufferViews"].size() - 1;
    a.doc["buffers"][0]["byteLength"] = bin.size();
    const std::string e = error_of(glb(a.doc, bin));
    EXPECT_NE(e.find("image 0: 16384x16384 brings the file's decoded bytes to 1.0 GiB, over the "
                     "budget of 1 GiB (GltfBudgets::decoded_bytes)"),
              std::string::npos)
        << e;
}

// Each budget at its edge: the file's own count loads, one less refuses it by name.
TEST(UntrustedGltfTest, EachBudgetLoadsAtItsEdgeAndRefusesOneBelow) {
    Asset a;
    a.doc["skins"] = {{{"joints", {1, 0}}}};
    a.doc["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", 0}}};
    a.doc["meshes"][0]["weights"] = {0.0};
    const Bytes file = glb(a.doc, a.bin);
    auto full = load(file);
    ASSERT_TRUE(full) << full.error();
    // The buffer; POSITION, TEXCOORD_0, the target's POSITION, the channel's input and output;
    // the image's encoded bytes and its pixels.
    const std::uint64_t decoded =
        a.bin.size() + (9 + 6 + 9 + 2 + 6) * 4 + png_bytes().size() + 4 * 4 * 4;
    EXPECT_EQ(full->decoded_bytes, decoded);
    struct Edge {
        std::uint64_t tangent::GltfBudgets::*budget;
        std::uint64_t count;
        const char* says;
    };
    const Edge edges[] = {
        {&tangent::GltfBudgets::decoded_bytes, decoded, "image 0: 4x4 brings the file's decoded "},
        {&tangent::GltfBudgets::nodes, 2,
         "nodes brings the file's nodes to 2, over the budget of 1 (GltfBudgets::nodes)"},
        {&tangent::GltfBudgets::skin_joints, 2,
         "skins[0]'s joints brings the file's skin joints to 2, over the budget of 1"},
        {&tangent::GltfBudgets::morph_target_elements, 3,
         "meshes[0].primitives[0].targets[0] POSITION brings the file's morph-target elements to "
         "3, over the budget of 2 (GltfBudgets::morph_target_elements)"},
        {&tangent::GltfBudgets::animation_samples, 4,
         "animations[0].channels[0] output brings the file's animation samples to 4, over the "
         "budget of 3 (GltfBudgets::animation_samples)"},
    };
    for (const Edge& edge : edges) {
        tangent::GltfBudgets at;
        at.*edge.budget = edge.count;
        auto r = load(file, at);
        EXPECT_TRUE(r) << r.error();
        tangent::GltfBudgets below;
        below.*edge.budget = edge.count - 1;
        const std::string e = error_of(file, below);
        EXPECT_NE(e.find(std::string("mod.glb: ") + edge.says), std::string::npos) << e;
    }
    // The budget of the decoded bytes named by the image, with both numbers.
    tangent::GltfBudgets one_less;
    one_less.decoded_bytes = decoded - 1;
    EXPECT_NE(
        error_of(file, one_less)
            .find("decoded bytes to " + std::to_string(decoded) + " bytes, over the budget of " +
                  std::to_string(decoded - 1) + " bytes (GltfBudgets::decoded_bytes)"),
        std::string::npos);
    // The buffer and accessor uses alone over the budget: refused before tinygltf reads a byte.
    tangent::GltfBudgets tiny;
    tiny.decoded_bytes = a.bin.size() + 40;
    const std::string e = error_of(file, tiny);
    EXPECT_NE(e.find("meshes[0].primitives[0] TEXCOORD_0 (accessor 1) brings the file's decoded "
                     "bytes to " +
                     std::to_string(a.bin.size() + 60) + " bytes, over the budget of " +
                     std::to_string(a.bin.size() + 40) + " bytes"),
              std::string::npos)
        << e;
    tiny.decoded_bytes = a.bin.size() - 1;
    EXPECT_NE(error_of(file, tiny).find("mod.glb: buffers[0] brings the file's decoded bytes"),
              std::string::npos);
}

TEST(UntrustedGltfTest, AnAccessorWhoseEndOverflowsIsRefused) {
    Asset a;
    a.doc["accessors"][0]["byteOffset"] = UINT64_MAX - 4;
    const std::string e = error_of(glb(a.doc, a.bin));
    EXPECT_NE(e.find("POSITION (accessor 0): 3 elements need more than 2^64 bytes, buffer view 0 "
                     "has 36"),
              std::string::npos)
        << e;
}

// The fuzz seeds (tools/make-fuzz-corpus and the hand-written ones), run through the importer here
// too, so that the unit tests under ASan read each: the made packagings and the pipeline tools'
// variants (gltfpack's quantized and meshopt ones, draco_transcoder's) all load.
TEST(UntrustedGltfTest, EverySeedLoadsOrNamesWhatItLacks) {
    namespace fs = std::filesystem;
    const fs::path dir = fs::path(TANGENT_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / "gltf";
    int made = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string file = e.path().filename().string();
        auto r = tangent::load_gltf(e.path().string());
        made += file.rfind("made-", 0) == 0;
        if (file.rfind("made-", 0) != 0) {  // hand-written: some name files they leave out
            EXPECT_TRUE(r || r.error().rfind(e.path().string() + ": ", 0) == 0) << r.error();
            continue;
        }
        EXPECT_TRUE(r) << r.error();
    }
    EXPECT_GE(made, 20);
}

// The reviewer's findings (each an amplification a small file could ask for): a second buffer
// without a uri (tinygltf copied the BIN chunk into each), many images sharing one view (each
// copies it), many channels naming one sampler (each reads it), deep JSON (tinygltf reads extras
// recursively).
TEST(UntrustedGltfTest, AmplificationsAreRefusedOrCounted) {
    Asset a;
    json doc = a.doc;
    doc["buffers"].push_back({{"byteLength", a.bin.size()}});
    std::string e = error_of(glb(doc, a.bin));
    EXPECT_NE(e.find("buffers[1]: has no uri; in a .glb only buffers[0] is the BIN chunk"),
              std::string::npos)
        << e;

    doc = a.doc;
    for (int i = 0; i < 200; ++i) {
        doc["images"].push_back(doc["images"][0]);
    }
    tangent::GltfBudgets budget;
    budget.decoded_bytes = 16 * 1024;  // the file itself is well under it
    e = error_of(glb(doc, a.bin), budget);
    EXPECT_NE(e.find("brings the file's decoded bytes to"), std::string::npos) << e;
    EXPECT_TRUE(load(glb(a.doc, a.bin), budget));

    doc = a.doc;
    for (int i = 0; i < 100; ++i) {
        doc["animations"][0]["channels"].push_back(doc["animations"][0]["channels"][0]);
    }
    tangent::GltfBudgets samples;
    samples.animation_samples = 100;
    e = error_of(glb(doc, a.bin), samples);
    EXPECT_NE(e.find("animations[0].channels[25] input brings the file's animation samples to 102"),
              std::string::npos)
        << e;

    doc = a.doc;
    json deep = json::array();
    for (int i = 0; i < 100; ++i) {
        deep = json::array({deep});
    }
    doc["nodes"][0]["extras"] = deep;
    e = error_of(glb(doc, a.bin));
    EXPECT_NE(e.find("the JSON nests"), std::string::npos) << e;
    EXPECT_NE(e.find("more than 64"), std::string::npos) << e;
}

// fuzz_image's finding: a 21-byte file that OpenImageIO reads as a WebP whose header says
// 8193x11037 (a 362 MB decode; 36 s under ASan). Refused before the decode by the ratio rule
// (io::check_decode_size), by every image loader.
TEST(UntrustedImageTest, ATinyFileClaimingAHugeImageIsRefusedBeforeItsDecode) {
    const unsigned char bytes[] = {0x2f, 0x00, 0x20, 0xc7, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x74, 0x65,
                                   0x0d, 0x49, 0x4c, 0x00, 0x80, 0x38, 0x7f, 0xff, 0x94, 0x65};
    const auto path = std::filesystem::temp_directory_path() /
                      ("tangent-webp-" + std::to_string(getpid()) + ".png");
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes), sizeof bytes);
    auto img = tangent::load_image8(path.string());
    ASSERT_FALSE(img);
    EXPECT_NE(
        img.error().find(
            "8193x11037 at 4 bytes a texel would decode to 361704564 bytes from a file of 21"),
        std::string::npos)
        << img.error();
    auto map = tangent::load_map_image(path.string());
    ASSERT_FALSE(map);
    EXPECT_NE(map.error().find("would decode to"), std::string::npos) << map.error();
    // The second run's finding: the same header read by the height-map loader (its own reader).
    auto height = tangent::load_height_map(path.string());
    ASSERT_FALSE(height);
    EXPECT_NE(height.error().find("8193x11037 at 4 bytes a texel would decode to"),
              std::string::npos)
        << height.error();
    std::filesystem::remove(path);
}

namespace {

// A .glb's JSON and BIN chunk (a well-formed one: the made seeds).
std::pair<json, Bytes> split_glb(const Bytes& b) {
    std::uint32_t json_len = 0, bin_len = 0;
    std::memcpy(&json_len, &b[12], 4);
    json doc = json::parse(b.begin() + 20, b.begin() + 20 + json_len);
    const std::size_t bin_at = 20 + json_len;
    std::memcpy(&bin_len, &b[bin_at], 4);
    return {doc, Bytes(b.begin() + long(bin_at) + 8, b.begin() + long(bin_at + 8 + bin_len))};
}

Bytes read_bytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), {});
}

// The bounds of a scene's vertices through their (root) nodes' transforms: what a pipeline tool
// must keep, where it quantizes into the node transform or orders the vertices its own way.
std::pair<glm::dvec3, glm::dvec3> world_bounds(const tangent::GltfScene& g) {
    glm::dvec3 lo(1e30), hi(-1e30);
    for (const tangent::GltfNode& n : g.nodes) {
        for (int p : n.primitives) {
            for (const glm::vec3& v : g.primitives[std::size_t(p)].mesh->mesh.positions) {
                const glm::dvec3 w(n.local * glm::dvec4(glm::dvec3(v), 1.0));
                lo = glm::min(lo, w), hi = glm::max(hi, w);
            }
        }
    }
    return {lo, hi};
}

}  // namespace

// EXT_meshopt_compression decoded before tinygltf: gltfpack -cc's file loads as its plain twin
// does; each broken compressed view is one error naming it (no read outside its source buffer).
TEST(UntrustedGltfTest, MeshoptViewsDecodeAndBrokenOnesNameTheView) {
    const auto dir =
        std::filesystem::path(TANGENT_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / "gltf";
    auto plain = tangent::load_gltf((dir / "made-tile-gltfpack.glb").string());
    const Bytes file = read_bytes(dir / "made-tile-meshopt.glb");
    auto packed = load(file);
    ASSERT_TRUE(plain) << plain.error();
    ASSERT_TRUE(packed) << packed.error();
    const auto& used = packed->extensions_used;
    EXPECT_NE(std::find(used.begin(), used.end(), "EXT_meshopt_compression"), used.end());
    // The same surface: as many vertices and triangles, and the same world-space bounds (each
    // variant dequantizes in its node's transform; meshopt orders the vertices its own way).
    ASSERT_EQ(packed->primitives.size(), plain->primitives.size());
    const auto [alo, ahi] = world_bounds(*plain);
    const auto [blo, bhi] = world_bounds(*packed);
    EXPECT_LT(glm::length(alo - blo) + glm::length(ahi - bhi), 1e-3);
    EXPECT_EQ(plain->primitives[0].mesh->mesh.positions.size(),
              packed->primitives[0].mesh->mesh.positions.size());
    EXPECT_EQ(plain->primitives[0].mesh->mesh.indices.size(),
              packed->primitives[0].mesh->mesh.indices.size());
    auto [doc, bin] = split_glb(file);
    std::size_t k = 0;  // the first compressed view
    while (!doc["bufferViews"][k].contains("extensions")) {
        ++k;
    }
    const std::string view = "mod.glb: bufferViews[" + std::to_string(k) + "] (EXT_meshopt";
    auto broken = [&, doc = doc](const char* key, const json& value) {
        json d = doc;
        d["bufferViews"][k]["extensions"]["EXT_meshopt_compression"][key] = value;
        return error_of(glb(d, bin));
    };
    std::string e = broken("byteLength", 1 << 20);
    EXPECT_NE(e.find(view), std::string::npos) << e;
    EXPECT_NE(e.find("are outside its source buffer"), std::string::npos) << e;
    e = broken("mode", "BOGUS");
    EXPECT_NE(e.find("unknown mode 'BOGUS'"), std::string::npos) << e;
    e = broken("count", 1 << 24);
    EXPECT_NE(e.find("do not fit the view's byteLength"), std::string::npos) << e;
    e = broken("filter", "OCTAHEDRAL_PLUS");
    EXPECT_NE(e.find("filter 'OCTAHEDRAL_PLUS' does not apply"), std::string::npos) << e;
    e = broken("buffer", 7);
    EXPECT_NE(e.find("buffer 7 out of range"), std::string::npos) << e;
    // The reviewer's: a zero stride (meshoptimizer divides by it), a mode of the wrong type, the
    // BIN chunk as the decoded view's target, a budget the fallback buffers pass.
    e = broken("byteStride", 0);
    EXPECT_NE(e.find("byteStride 0 is not a multiple of 4"), std::string::npos) << e;
    e = broken("mode", 5);
    EXPECT_NE(e.find("unknown mode ''"), std::string::npos) << e;
    e = broken("filter", json::array());
    EXPECT_EQ(e, "(loaded)");  // not a string: no filter, as absent
    {
        json d = doc;
        d["bufferViews"][k]["buffer"] = 0;
        e = error_of(glb(d, bin));
        EXPECT_NE(e.find("its target buffer 0 is not a fallback buffer"), std::string::npos) << e;
        tangent::GltfBudgets small;
        small.decoded_bytes = 1024;
        e = error_of(glb(doc, bin), small);
        EXPECT_NE(e.find("pass the decoded-bytes budget of 1 KiB"), std::string::npos) << e;
    }
    // The payload's header byte broken: meshoptimizer refuses it.
    Bytes bad = bin;
    const auto& ext = doc["bufferViews"][k]["extensions"]["EXT_meshopt_compression"];
    bad[ext.value("byteOffset", std::size_t(0))] ^= 0xFF;
    e = error_of(glb(doc, bad));
    EXPECT_NE(e.find("payload does not decode"), std::string::npos) << e;
}

// KHR_draco_mesh_compression decoded in the same pre-pass: draco_transcoder's file loads as its
// original does; a broken payload or an accessor that does not match the decoded mesh is one
// error naming the mesh, primitive and attribute.
TEST(UntrustedGltfTest, DracoPrimitivesDecodeAndBrokenOnesNameThePrimitive) {
    const auto dir =
        std::filesystem::path(TANGENT_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / "gltf";
    auto plain = tangent::load_gltf((dir / "made-tile.glb").string());
    const Bytes file = read_bytes(dir / "made-tile-draco.glb");
    auto packed = load(file);
    ASSERT_TRUE(plain) << plain.error();
    ASSERT_TRUE(packed) << packed.error();
    const tangent::Mesh& a = plain->primitives[0].mesh->mesh;
    const tangent::Mesh& b = packed->primitives[0].mesh->mesh;
    EXPECT_EQ(a.indices.size(), b.indices.size());
    const auto [alo, ahi] = world_bounds(*plain);
    const auto [blo, bhi] = world_bounds(*packed);
    EXPECT_LT(glm::length(alo - blo) + glm::length(ahi - bhi), 1e-2);  // Draco's quantization
    auto [doc, bin] = split_glb(file);
    const std::string where = "mod.glb: mesh 0 primitive 0 (KHR_draco_mesh_compression)";
    // The payload broken (its "DRACO" magic): libdraco refuses it.
    const auto& ext = doc["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"];
    const auto& view = doc["bufferViews"][ext["bufferView"].get<std::size_t>()];
    Bytes bad = bin;
    bad[view.value("byteOffset", std::size_t(0))] ^= 0xFF;
    std::string e = error_of(glb(doc, bad));
    EXPECT_NE(e.find(where + ": the Draco data does not decode"), std::string::npos) << e;
    // POSITION's accessor with another count than the decoded points.
    json d = doc;
    const auto pos = d["meshes"][0]["primitives"][0]["attributes"]["POSITION"].get<std::size_t>();
    d["accessors"][pos]["count"] = 3;
    e = error_of(glb(d, bin));
    EXPECT_NE(e.find(where + " POSITION: the Draco attribute"), std::string::npos) << e;
    EXPECT_NE(e.find("does not match its accessor (count 3"), std::string::npos) << e;
    // An attribute id the mesh does not have, and a view out of range.
    d = doc;
    d["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["attributes"]
     ["POSITION"] = 99;
    e = error_of(glb(d, bin));
    EXPECT_NE(e.find("the Draco attribute 99 is not in the decoded mesh"), std::string::npos) << e;
    d = doc;
    d["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"] = 999;
    e = error_of(glb(d, bin));
    EXPECT_NE(e.find(where + ": bufferView 999 out of range"), std::string::npos) << e;
}
