// tangent-make-asset: writes a deterministic "typical game asset" glTF the way Blender or Substance
// exports one: a UV sphere with five square textures (base colour, metal/rough, normal, occlusion,
// emissive), metallicFactor 1 and roughnessFactor 1 so the textures carry the values. Used to
// measure what a heavy asset costs in memory (tools/bench-frames, README) and by the tests at small
// sizes.
//   tangent-make-asset OUT_DIR [--size N] [--segments S]
// Writes OUT_DIR/asset.gltf, asset.bin and five PNGs. Exit 0, or 2 with a message on bad flags.
#include "args.hpp"
#include "paint.hpp"

#include <tangent/image.hpp>
#include <tangent/mesh.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using tangent::Image8;

struct Args {
    fs::path out;
    int size = 2048;
    int segments = 128;
};

bool parse(int argc, char** argv, Args& a) {
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        const bool has_value = i + 1 < argc;
        if (flag == "--size" && has_value) {
            if (!tools::parse_int(argv[++i], 4, 8192, a.size)) {
                std::fprintf(stderr, "tangent-make-asset: --size wants 4..8192, got '%s'\n",
                             argv[i]);
                return false;
            }
        } else if (flag == "--segments" && has_value) {
            if (!tools::parse_int(argv[++i], 3, 2048, a.segments)) {
                std::fprintf(stderr, "tangent-make-asset: --segments wants 3..2048, got '%s'\n",
                             argv[i]);
                return false;
            }
        } else if (a.out.empty() && !flag.starts_with("-")) {
            a.out = flag;
        } else {
            std::fprintf(stderr, "tangent-make-asset: unknown or incomplete argument '%s'\n",
                         flag.c_str());
            return false;
        }
    }
    if (a.out.empty()) {
        std::fprintf(stderr, "usage: tangent-make-asset OUT_DIR [--size N] [--segments S]\n");
        return false;
    }
    return true;
}

using tools::paint;

// Painted panels: each 1/8 x 1/8 cell is a metal or a painted dielectric, with a groove around it.
struct Panels {
    static int cell(double t) { return int(std::floor(t * 8.0)); }
    static bool metal(double u, double v) { return (cell(u) * 3 + cell(v) * 5) % 4 == 0; }
    // Distance to the nearest groove, in cells (0 on the groove, 0.5 at a cell's centre).
    static double edge(double u, double v) {
        const double fu = u * 8.0 - std::floor(u * 8.0), fv = v * 8.0 - std::floor(v * 8.0);
        return std::min(std::min(fu, 1.0 - fu), std::min(fv, 1.0 - fv));
    }
};

void base_colour(double u, double v, double* c) {
    const int k = (Panels::cell(u) + 2 * Panels::cell(v)) % 4;
    static const double paint[4][3] = {
        {0.80, 0.20, 0.15}, {0.15, 0.45, 0.80}, {0.90, 0.75, 0.20}, {0.25, 0.65, 0.30}};
    const double* p = Panels::metal(u, v) ? nullptr : paint[k];
    for (int i = 0; i < 3; ++i) {
        c[i] = p ? p[i] : 0.95 - 0.1 * i;  // metals: a warm steel
    }
}

void metal_rough(double u, double v, double* c) {
    c[0] = 0.0;                                                              // unused
    c[1] = 0.25 + 0.5 * std::fabs(std::sin(40.0 * u) * std::sin(40.0 * v));  // roughness
    c[2] = Panels::metal(u, v) ? 1.0 : 0.0;                                  // metalness
}

void normal(double u, double v, double* c) {
    // The groove is a bevel: the normal tilts away from the cell's centre within 0.08 of an edge.
    const double e = Panels::edge(u, v), t = e < 0.08 ? (0.08 - e) / 0.08 * 0.6 : 0.0;
    const double fu = u * 8.0 - std::floor(u * 8.0) - 0.5, fv = v * 8.0 - std::floor(v * 8.0) - 0.5;
    const bool along_u = std::fabs(fu) > std::fabs(fv);
    const double nx = along_u ? std::copysign(t, fu) : 0.0,
                 ny = along_u ? 0.0 : -std::copysign(t, fv);
    const double nz = std::sqrt(std::max(0.0, 1.0 - nx * nx - ny * ny));
    c[0] = nx * 0.5 + 0.5, c[1] = ny * 0.5 + 0.5, c[2] = nz * 0.5 + 0.5;
}

void occlusion(double u, double v, double* c) {
    const double e = Panels::edge(u, v);
    c[0] = c[1] = c[2] = e < 0.1 ? 0.3 + 7.0 * e : 1.0;
}

void emissive(double u, double v, double* c) {
    const bool lamp =
        Panels::cell(u) % 4 == 1 && Panels::cell(v) % 4 == 2 && Panels::edge(u, v) > 0.2;
    c[0] = lamp ? 1.0 : 0.0, c[1] = lamp ? 0.8 : 0.0, c[2] = lamp ? 0.4 : 0.0;
}

struct Bin {
    std::vector<unsigned char> bytes;
    nlohmann::json views = nlohmann::json::array();
    template <class T>
    int add(const std::vector<T>& data, int target) {
        const std::size_t off = bytes.size();
        const auto* p = reinterpret_cast<const unsigned char*>(data.data());
        bytes.insert(bytes.end(), p, p + data.size() * sizeof(T));
        while (bytes.size() % 4) {
            bytes.push_back(0);
        }
        views.push_back({{"buffer", 0},
                         {"byteOffset", off},
                         {"byteLength", data.size() * sizeof(T)},
                         {"target", target}});
        return int(views.size() - 1);
    }
};

nlohmann::json accessors(const tangent::Mesh& m, Bin& bin) {
    const std::size_t nv = m.vertex_count();
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const glm::vec3& p : m.positions) {
        lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    auto acc = [&](int view, int comp, std::size_t count, const char* type) {
        return nlohmann::json{
            {"bufferView", view}, {"componentType", comp}, {"count", count}, {"type", type}};
    };
    nlohmann::json a = nlohmann::json::array();
    a.push_back(acc(bin.add(m.positions, 34962), 5126, nv, "VEC3"));
    a[0]["min"] = {lo.x, lo.y, lo.z};
    a[0]["max"] = {hi.x, hi.y, hi.z};
    a.push_back(acc(bin.add(m.normals, 34962), 5126, nv, "VEC3"));
    a.push_back(acc(bin.add(m.uvs, 34962), 5126, nv, "VEC2"));
    a.push_back(acc(bin.add(m.tangents, 34962), 5126, nv, "VEC4"));
    a.push_back(acc(bin.add(m.indices, 34963), 5125, m.indices.size(), "SCALAR"));
    return a;
}

nlohmann::json material() {
    return {{"name", "panels"},
            {"pbrMetallicRoughness",
             {{"baseColorTexture", {{"index", 0}}},
              {"metallicRoughnessTexture", {{"index", 1}}},
              {"metallicFactor", 1.0},
              {"roughnessFactor", 1.0}}},
            {"normalTexture", {{"index", 2}, {"scale", 1.0}}},
            {"occlusionTexture", {{"index", 3}, {"strength", 1.0}}},
            {"emissiveTexture", {{"index", 4}}},
            {"emissiveFactor", {1.0, 1.0, 1.0}}};
}

nlohmann::json document(const tangent::Mesh& mesh, Bin& bin) {
    nlohmann::json j = {
        {"asset", {{"version", "2.0"}, {"generator", "tangent-make-asset"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0, 1, 2}}}}},
        {"extensionsUsed", {"KHR_lights_punctual"}},
        {"extensions",
         {{"KHR_lights_punctual",
           {{"lights", {{{"type", "point"}, {"color", {1, 1, 1}}, {"intensity", 1.0}}}}}}}},
        {"nodes",
         {{{"name", "asset"}, {"mesh", 0}},
          {{"name", "lamp"},
           {"translation", {2.5, 2.0, 3.0}},
           {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}},
          {{"name", "eye"}, {"translation", {0, 0, 3.2}}, {"camera", 0}}}},
        {"cameras",
         {{{"type", "perspective"},
           {"perspective", {{"yfov", 0.8}, {"znear", 0.1}, {"zfar", 100.0}}}}}},
        {"materials", {material()}},
        {"textures", nlohmann::json::array()},
        {"images", nlohmann::json::array()},
    };
    j["accessors"] = accessors(mesh, bin);
    nlohmann::json attributes = {{"POSITION", 0}, {"NORMAL", 1}, {"TEXCOORD_0", 2}, {"TANGENT", 3}};
    nlohmann::json primitive = {{"attributes", attributes}, {"indices", 4}, {"material", 0}};
    j["meshes"] = nlohmann::json::array();
    j["meshes"].push_back({{"name", "sphere"}, {"primitives", nlohmann::json::array({primitive})}});
    j["bufferViews"] = bin.views;
    j["buffers"] = nlohmann::json::array();
    j["buffers"].push_back({{"uri", "asset.bin"}, {"byteLength", bin.bytes.size()}});
    return j;
}

}  // namespace

int main(int argc, char** argv) {
    Args a;
    if (!parse(argc, argv, a)) {
        return 2;
    }
    std::error_code ec;
    fs::create_directories(a.out, ec);
    const tangent::Mesh mesh = tangent::make_uv_sphere(1.0f, a.segments, a.segments / 2);
    Bin bin;
    nlohmann::json j = document(mesh, bin);
    const struct {
        const char* name;
        int channels;
        void (*f)(double, double, double*);
    } maps[] = {{"base_color.png", 3, base_colour},
                {"metal_rough.png", 3, metal_rough},
                {"normal.png", 3, normal},
                {"occlusion.png", 1, occlusion},
                {"emissive.png", 3, emissive}};
    for (const auto& m : maps) {
        const fs::path p = a.out / m.name;
        if (auto st = tangent::save_image(paint(a.size, m.channels, m.f), p.string()); !st) {
            std::fprintf(stderr, "tangent-make-asset: %s\n", st.error().c_str());
            return 1;
        }
        j["textures"].push_back({{"source", j["images"].size()}});
        j["images"].push_back({{"uri", m.name}});
    }
    std::ofstream(a.out / "asset.bin", std::ios::binary)
        .write(reinterpret_cast<const char*>(bin.bytes.data()), std::streamsize(bin.bytes.size()));
    std::ofstream(a.out / "asset.gltf") << j.dump(2);
    std::printf("wrote %s (%zu triangles, five %dx%d textures)\n",
                (a.out / "asset.gltf").string().c_str(), mesh.triangle_count(), a.size, a.size);
    return 0;
}
