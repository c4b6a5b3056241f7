#pragma once
// Writes small glTF files for the tests: a quad whose right half has mirrored UVs, a normal-map
// image, a light, a camera and a negatively scaled node; every field can be broken on purpose.
#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace gltf_fixture {

namespace fs = std::filesystem;

inline fs::path dir(const std::string& name) {
    const fs::path d =
        fs::temp_directory_path() / ("tangent-gltf-" + name + "-" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
}

struct Quad {
    std::vector<float> positions = {-1, 1, 0, 0, 1, 0, -1, -1, 0, 0, -1, 0, 1, 1, 0, 1, -1, 0};
    std::vector<float> normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    // Left quad upright, right quad mirrored in u.
    std::vector<float> uvs = {0, 0, 1, 0, 0, 1, 1, 1, 0, 0, 0, 1};
    std::vector<std::uint16_t> indices = {0, 2, 1, 1, 2, 3, 1, 3, 4, 4, 3, 5};
};

// Writes `name`.gltf with `scene.bin` and `normal.png` beside it; `edit` may break the JSON.
inline fs::path write(const fs::path& d, const std::string& name, const Quad& q = {},
                      const std::function<void(nlohmann::json&)>& edit = {},
                      bool with_image = true) {
    std::vector<unsigned char> bin;
    auto append = [&](const void* p, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        bin.insert(bin.end(), b, b + n);
        while (bin.size() % 4) {
            bin.push_back(0);
        }
    };
    const std::size_t pos_off = 0;
    append(q.positions.data(), q.positions.size() * 4);
    const std::size_t nrm_off = bin.size();
    append(q.normals.data(), q.normals.size() * 4);
    const std::size_t uv_off = bin.size();
    append(q.uvs.data(), q.uvs.size() * 4);
    const std::size_t idx_off = bin.size();
    append(q.indices.data(), q.indices.size() * 2);
    std::ofstream(d / "scene.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
    if (with_image) {
        const int w = 4, h = 4;
        std::vector<unsigned char> px(w * h * 3);
        for (int i = 0; i < w * h; ++i) {
            px[3 * i] = 128, px[3 * i + 1] = 128, px[3 * i + 2] = 255;
        }
        auto out = OIIO::ImageOutput::create((d / "normal.png").string());
        OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::UINT8);
        out->open((d / "normal.png").string(), spec);
        out->write_image(OIIO::TypeDesc::UINT8, px.data());
        out->close();
    }
    const std::size_t nv = q.positions.size() / 3;
    nlohmann::json j = {
        {"asset", {{"version", "2.0"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0, 1, 2}}}}},
        {"extensionsUsed", {"KHR_lights_punctual"}},
        {"extensions",
         {{"KHR_lights_punctual",
           {{"lights",
             {{{"type", "point"},
               {"color", {1, 0.9, 0.8}},
               {"intensity", 2.0},
               {"range", 50.0}}}}}}}},
        {"nodes",
         {{{"name", "quad"}, {"mesh", 0}, {"children", {3}}},
          {{"name", "lamp"},
           {"translation", {0, 0, 3}},
           {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
          {{"name", "eye"}, {"translation", {0, 0, 6}}, {"camera", 0}},
          {{"name", "mirrored"}, {"mesh", 0}, {"translation", {0, -3, 0}}, {"scale", {-1, 1, 1}}}}},
        {"cameras",
         {{{"type", "perspective"},
           {"perspective", {{"yfov", 0.8}, {"znear", 0.1}, {"zfar", 100.0}}}}}},
        {"meshes",
         {{{"name", "quad"},
           {"primitives",
            {{{"attributes", {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}}},
              {"indices", 3},
              {"material", 0}}}}}}},
        {"materials",
         {{{"name", "tile"},
           {"pbrMetallicRoughness",
            {{"baseColorFactor", {0.8, 0.5, 0.3, 1.0}},
             {"metallicFactor", 0.0},
             {"roughnessFactor", 0.5}}},
           {"normalTexture", {{"index", 0}, {"scale", 0.7}}}}}},
        {"textures", {{{"source", 0}}}},
        {"images", {{{"uri", "normal.png"}}}},
        {"buffers", {{{"uri", "scene.bin"}, {"byteLength", bin.size()}}}},
        {"bufferViews",
         {{{"buffer", 0}, {"byteOffset", pos_off}, {"byteLength", nrm_off - pos_off}},
          {{"buffer", 0}, {"byteOffset", nrm_off}, {"byteLength", uv_off - nrm_off}},
          {{"buffer", 0}, {"byteOffset", uv_off}, {"byteLength", idx_off - uv_off}},
          {{"buffer", 0}, {"byteOffset", idx_off}, {"byteLength", q.indices.size() * 2}}}},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", 5126},
           {"count", nv},
           {"type", "VEC3"},
           {"min", {-1, -1, 0}},
           {"max", {1, 1, 0}}},
          {{"bufferView", 1}, {"componentType", 5126}, {"count", nv}, {"type", "VEC3"}},
          {{"bufferView", 2}, {"componentType", 5126}, {"count", nv}, {"type", "VEC2"}},
          {{"bufferView", 3},
           {"componentType", 5123},
           {"count", q.indices.size()},
           {"type", "SCALAR"}}}},
    };
    if (edit) {
        edit(j);
    }
    const fs::path path = d / (name + ".gltf");
    std::ofstream(path) << j.dump(2);
    return path;
}

// Standard base64 of `bytes` (for data URIs in test files).
inline std::string base64(const std::vector<unsigned char>& bytes) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        const unsigned v = unsigned(bytes[i]) << 16 |
                           (i + 1 < bytes.size() ? unsigned(bytes[i + 1]) << 8 : 0u) |
                           (i + 2 < bytes.size() ? unsigned(bytes[i + 2]) : 0u);
        out += k[(v >> 18) & 63];
        out += k[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? k[v & 63] : '=';
    }
    return out;
}

// Adds an animation channel on `node` (`path`: translation, rotation or scale) with its keys in a
// new data-URI buffer; `interpolation` as written (may be bad on purpose); animation 0 is created
// or extended.
inline void add_channel(nlohmann::json& j, int node, const std::string& path,
                        const std::vector<float>& times, const std::vector<float>& values,
                        const std::string& interpolation = "LINEAR") {
    std::vector<unsigned char> bin(
        reinterpret_cast<const unsigned char*>(times.data()),
        reinterpret_cast<const unsigned char*>(times.data()) + times.size() * 4);
    bin.insert(bin.end(), reinterpret_cast<const unsigned char*>(values.data()),
               reinterpret_cast<const unsigned char*>(values.data()) + values.size() * 4);
    const std::size_t buffer = j["buffers"].size(), view = j["bufferViews"].size();
    j["buffers"].push_back({{"byteLength", bin.size()},
                            {"uri", "data:application/octet-stream;base64," + base64(bin)}});
    j["bufferViews"].push_back(
        {{"buffer", buffer}, {"byteOffset", 0}, {"byteLength", times.size() * 4}});
    j["bufferViews"].push_back(
        {{"buffer", buffer}, {"byteOffset", times.size() * 4}, {"byteLength", values.size() * 4}});
    const int comps = path == "rotation" ? 4 : 3;
    const std::size_t input = j["accessors"].size();
    j["accessors"].push_back({{"bufferView", view},
                              {"componentType", 5126},
                              {"count", times.size()},
                              {"type", "SCALAR"},
                              {"min", {times.empty() ? 0.0f : times.front()}},
                              {"max", {times.empty() ? 0.0f : times.back()}}});
    j["accessors"].push_back({{"bufferView", view + 1},
                              {"componentType", 5126},
                              {"count", values.size() / std::size_t(comps)},
                              {"type", comps == 4 ? "VEC4" : "VEC3"}});
    if (!j.contains("animations")) {
        j["animations"] = {
            {{"channels", nlohmann::json::array()}, {"samplers", nlohmann::json::array()}}};
    }
    auto& a = j["animations"][0];
    a["channels"].push_back(
        {{"sampler", a["samplers"].size()}, {"target", {{"node", node}, {"path", path}}}});
    a["samplers"].push_back(
        {{"input", input}, {"output", input + 1}, {"interpolation", interpolation}});
}

}  // namespace gltf_fixture
