// tangent-make-test-assets: writes the small glTF test assets of issue 13, deterministic, each in
// its own folder with its .bin and PNGs (through OpenImageIO), a camera and lights:
//   spheres    a metal and a dielectric sphere, each with a metal/rough texture of bands
//   crevice    a deep V groove whose occlusion texture darkens towards the fold
//   foliage    three crossed double-sided leaf cards, alphaMode MASK
//   pane       an opaque wall behind a blended pane (alphaMode BLEND, RGBA base colour)
//   tile       a tile whose base colour goes through KHR_texture_transform and a mirrored/clamped
//              sampler, with occlusion on TEXCOORD_1 and COLOR_0 vertex colours
//   hierarchy  a parent and a child cube, animated (rotation LINEAR, translation STEP, scale
//              CUBICSPLINE)
//   spot       a floor lit by a spot light (inner and outer cone)
//   skin       a column skinned to two joints (JOINTS_0, WEIGHTS_0, inverse bind matrices), bending
//   morph      a quad with two morph targets (one a sparse accessor), its weights animated
//   grid       the metal/rough spheres grid (as Khronos' MetalRoughSpheres): 5 x 5 spheres,
//              metalness 0 to 1 by row (top to bottom), roughness 0 to 1 by column; no lights
//   lambert    a white Lambertian sphere (base 1, metal 0, roughness 1); no lights
//   bottle     a sphere with a base colour texture and a metal/rough texture of bands
//   bottle_sg  its KHR_materials_pbrSpecularGlossiness twin: diffuseTexture base (1 - metal),
//              specularGlossinessTexture mix(0.04, base, metal) and 1 - roughness, per texel
//   environment  sky.hdr and sky.exr: an equirectangular procedural sky (a gradient over a floor,
//              a sun), 64x32 float RGB through OpenImageIO
//   tangent-make-test-assets OUT_DIR [--size N]
// Exit 0, or 2 with a message on bad arguments.
#include "paint.hpp"

#include <tangent/color.hpp>
#include <tangent/image.hpp>
#include <tangent/mesh.hpp>

#include <OpenImageIO/imageio.h>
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
using nlohmann::json;
using tangent::Image8;
using tangent::Mesh;

constexpr double kPi = 3.14159265358979323846;

using tools::paint;

// One glTF document being built: binary data, meshes, textures, nodes.
class Doc {
  public:
    Doc(fs::path dir, std::string name) : dir_(std::move(dir)), name_(std::move(name)) {
        j_ = {{"asset", {{"version", "2.0"}, {"generator", "tangent-make-test-assets"}}},
              {"scene", 0},
              {"scenes", {{{"nodes", json::array()}}}},
              {"nodes", json::array()},
              {"meshes", json::array()},
              {"materials", json::array()},
              {"accessors", json::array()},
              {"bufferViews", json::array()}};
    }
    json& doc() { return j_; }

    // A mesh of one primitive with `material`; TEXCOORD_1 and COLOR_0 when the mesh has them.
    int mesh(const Mesh& m, int material) {
        json attributes = {{"POSITION", accessor(m.positions, "VEC3", true)},
                           {"NORMAL", accessor(m.normals, "VEC3")},
                           {"TEXCOORD_0", accessor(m.uvs, "VEC2")},
                           {"TANGENT", accessor(m.tangents, "VEC4")}};
        if (!m.uvs1.empty()) {
            attributes["TEXCOORD_1"] = accessor(m.uvs1, "VEC2");
        }
        if (!m.colors.empty()) {
            attributes["COLOR_0"] = accessor(m.colors, "VEC4");
        }
        const int indices = accessor(m.indices, "SCALAR", false, 34963);
        j_["meshes"].push_back(
            {{"primitives",
              {{{"attributes", attributes}, {"indices", indices}, {"material", material}}}}});
        return int(j_["meshes"].size() - 1);
    }
    int material(json m) {
        j_["materials"].push_back(std::move(m));
        return int(j_["materials"].size() - 1);
    }
    // A texture of `img`, written as `file`, with `sampler` (-1: none).
    int texture(const Image8& img, const std::string& file, int sampler = -1) {
        if (auto st = tangent::save_image(img, (dir_ / file).string()); !st) {
            std::fprintf(stderr, "tangent-make-test-assets: %s\n", st.error().c_str());
            ok_ = false;
        }
        j_["images"].push_back({{"uri", file}});
        json t = {{"source", j_["images"].size() - 1}};
        if (sampler >= 0) {
            t["sampler"] = sampler;
        }
        j_["textures"].push_back(t);
        return int(j_["textures"].size() - 1);
    }
    int sampler(int wrap_s, int wrap_t, int mag, int min) {
        j_["samplers"].push_back(
            {{"wrapS", wrap_s}, {"wrapT", wrap_t}, {"magFilter", mag}, {"minFilter", min}});
        return int(j_["samplers"].size() - 1);
    }
    // A node; `root`: listed in the scene.
    int node(json n, bool root = true) {
        j_["nodes"].push_back(std::move(n));
        const int i = int(j_["nodes"].size() - 1);
        if (root) {
            j_["scenes"][0]["nodes"].push_back(i);
        }
        return i;
    }
    void point_light(glm::vec3 at, double intensity = 1.0) {
        light({{"type", "point"}, {"color", {1, 1, 1}}, {"intensity", intensity}}, at);
    }
    void light(json l, glm::vec3 at, json rotation = json()) {
        auto& lights = j_["extensions"]["KHR_lights_punctual"]["lights"];
        lights.push_back(std::move(l));
        json n = {{"name", "light"},
                  {"translation", {at.x, at.y, at.z}},
                  {"extensions", {{"KHR_lights_punctual", {{"light", lights.size() - 1}}}}}};
        if (!rotation.is_null()) {
            n["rotation"] = rotation;
        }
        node(n);
        uses("KHR_lights_punctual");
    }
    void camera(glm::vec3 at, json rotation = json()) {
        j_["cameras"].push_back(
            {{"type", "perspective"},
             {"perspective", {{"yfov", 0.7}, {"znear", 0.1}, {"zfar", 100.0}}}});
        json n = {{"name", "eye"},
                  {"translation", {at.x, at.y, at.z}},
                  {"camera", j_["cameras"].size() - 1}};
        if (!rotation.is_null()) {
            n["rotation"] = rotation;
        }
        node(n);
    }
    void uses(const std::string& ext) {
        auto& used = j_["extensionsUsed"];
        if (std::find(used.begin(), used.end(), ext) == used.end()) {
            used.push_back(ext);
        }
    }
    // Floats (or indices) as a buffer view and accessor; returns the accessor.
    template <class T>
    int accessor(const std::vector<T>& data, const char* type, bool bounds = false,
                 int target = 34962) {
        const std::size_t off = bin_.size();
        const auto* p = reinterpret_cast<const unsigned char*>(data.data());
        bin_.insert(bin_.end(), p, p + data.size() * sizeof(T));
        while (bin_.size() % 4) {
            bin_.push_back(0);
        }
        json view = {{"buffer", 0}, {"byteOffset", off}, {"byteLength", data.size() * sizeof(T)}};
        if (target) {
            view["target"] = target;
        }
        j_["bufferViews"].push_back(view);
        const bool index = std::is_same_v<T, std::uint32_t>;
        const bool u16 = std::is_same_v<T, std::uint16_t>;
        // A flat float (or uint16) vector holds `type`'s components per element (VEC4: 4).
        const std::size_t per = std::strcmp(type, "MAT4") == 0    ? 16
                                : std::is_same_v<T, float> || u16 ? std::size_t(type[3] - '0')
                                                                  : 1;
        json a = {{"bufferView", j_["bufferViews"].size() - 1},
                  {"componentType", index ? 5125
                                    : u16 ? 5123
                                          : 5126},
                  {"count", data.size() / (std::strcmp(type, "SCALAR") == 0 ? 1 : per)},
                  {"type", type}};
        if constexpr (std::is_same_v<T, glm::vec3>) {
            if (bounds) {
                glm::vec3 lo(1e30f), hi(-1e30f);
                for (const glm::vec3& v : data) {
                    lo = glm::min(lo, v), hi = glm::max(hi, v);
                }
                a["min"] = {lo.x, lo.y, lo.z};
                a["max"] = {hi.x, hi.y, hi.z};
            }
        }
        if constexpr (std::is_same_v<T, float>) {  // animation inputs need their bounds
            if (bounds) {
                a["min"] = {*std::min_element(data.begin(), data.end())};
                a["max"] = {*std::max_element(data.begin(), data.end())};
            }
        }
        j_["accessors"].push_back(a);
        return int(j_["accessors"].size() - 1);
    }
    bool write() {
        j_["buffers"] = {{{"uri", name_ + ".bin"}, {"byteLength", bin_.size()}}};
        std::ofstream(dir_ / (name_ + ".bin"), std::ios::binary)
            .write(reinterpret_cast<const char*>(bin_.data()), std::streamsize(bin_.size()));
        std::ofstream(dir_ / (name_ + ".gltf")) << j_.dump(1);
        return ok_;
    }

  private:
    fs::path dir_;
    std::string name_;
    json j_;
    std::vector<unsigned char> bin_;
    bool ok_ = true;
};

// A quaternion (x, y, z, w) turning by `angle` about `axis`, as glTF writes one.
json rotation(double angle, glm::dvec3 axis) {
    const glm::dvec3 a = glm::normalize(axis) * std::sin(angle / 2.0);
    return {a.x, a.y, a.z, std::cos(angle / 2.0)};
}

// Bands along u: metal or rough by stripe (G roughness, B metalness).
void spheres(Doc& d, int size) {
    const Image8 mr = paint(size, 3, [](double u, double, double* c) {
        const int band = int(u * 6.0);
        c[0] = 0.0, c[1] = 0.2 + 0.12 * band, c[2] = band % 2 ? 1.0 : 0.85;
    });
    const int mr_tex = d.texture(mr, "metal_rough.png");
    const int metal = d.material({{"name", "metal"},
                                  {"pbrMetallicRoughness",
                                   {{"baseColorFactor", {0.95, 0.7, 0.3, 1.0}},
                                    {"metallicFactor", 1.0},
                                    {"roughnessFactor", 1.0},
                                    {"metallicRoughnessTexture", {{"index", mr_tex}}}}}});
    const int dielectric = d.material({{"name", "dielectric"},
                                       {"pbrMetallicRoughness",
                                        {{"baseColorFactor", {0.2, 0.45, 0.9, 1.0}},
                                         {"metallicFactor", 0.0},
                                         {"roughnessFactor", 1.0},
                                         {"metallicRoughnessTexture", {{"index", mr_tex}}}}}});
    const Mesh sphere = tangent::make_uv_sphere(0.8f, 32, 16);
    d.node({{"name", "metal"}, {"mesh", d.mesh(sphere, metal)}, {"translation", {-0.9, 0, 0}}});
    d.node({{"name", "dielectric"},
            {"mesh", d.mesh(sphere, dielectric)},
            {"translation", {0.9, 0, 0}}});
    d.point_light({2.0f, 2.0f, 3.0f}, 1.5);
    d.camera({0.0f, 0.0f, 4.0f});
}

// The bottle's texel at (u, v): its base colour (sRGB bytes / 255), metalness and roughness.
struct BottleTexel {
    double base[3], metal, rough;
};
BottleTexel bottle_texel(double u, double v) {
    const int band = int(u * 6.0), ring = int(v * 4.0);
    const double hue[4][3] = {{0.9, 0.3, 0.2}, {0.3, 0.7, 0.3}, {0.95, 0.8, 0.4}, {0.3, 0.4, 0.9}};
    return {{hue[ring][0], hue[ring][1], hue[ring][2]}, band % 2 ? 1.0 : 0.0, 0.25 + 0.1 * band};
}

void bottle_scene(Doc& d, int mat) {
    const Mesh sphere = tangent::make_uv_sphere(0.9f, 48, 24);
    d.node({{"name", "bottle"}, {"mesh", d.mesh(sphere, mat)}});
    d.point_light({2.0f, 2.0f, 3.0f}, 1.5);
    d.camera({0.0f, 0.0f, 3.2f});
}

void bottle(Doc& d, int size) {
    const Image8 base = paint(size, 3, [](double u, double v, double* c) {
        const BottleTexel t = bottle_texel(u, v);
        std::copy_n(t.base, 3, c);
    });
    const Image8 mr = paint(size, 3, [](double u, double v, double* c) {
        const BottleTexel t = bottle_texel(u, v);
        c[0] = 0.0, c[1] = t.rough, c[2] = t.metal;
    });
    const int base_tex = d.texture(base, "base_color.png");
    const int mr_tex = d.texture(mr, "metal_rough.png");
    bottle_scene(d, d.material({{"name", "bottle"},
                                {"pbrMetallicRoughness",
                                 {{"baseColorTexture", {{"index", base_tex}}},
                                  {"metallicRoughnessTexture", {{"index", mr_tex}}}}}}));
}

// Per texel as resolve_pbr maps the metal/rough twin, in linear light, stored sRGB as glTF has
// both textures' colours.
void bottle_sg(Doc& d, int size) {
    auto linear_base = [](const BottleTexel& t, int k) {
        return tangent::srgb_to_linear(t.base[k]);
    };
    const Image8 diffuse = paint(size, 3, [&](double u, double v, double* c) {
        const BottleTexel t = bottle_texel(u, v);
        for (int k = 0; k < 3; ++k) {
            c[k] = tangent::linear_to_srgb(linear_base(t, k) * (1.0 - t.metal));
        }
    });
    const Image8 sg = paint(size, 4, [&](double u, double v, double* c) {
        const BottleTexel t = bottle_texel(u, v);
        for (int k = 0; k < 3; ++k) {
            c[k] = tangent::linear_to_srgb(0.04 + (linear_base(t, k) - 0.04) * t.metal);
        }
        c[3] = 1.0 - t.rough;
    });
    const int diffuse_tex = d.texture(diffuse, "diffuse.png");
    const int sg_tex = d.texture(sg, "specular_glossiness.png");
    d.uses("KHR_materials_pbrSpecularGlossiness");
    bottle_scene(d, d.material({{"name", "bottle"},
                                {"extensions",
                                 {{"KHR_materials_pbrSpecularGlossiness",
                                   {{"diffuseTexture", {{"index", diffuse_tex}}},
                                    {"specularGlossinessTexture", {{"index", sg_tex}}}}}}}}));
}

// No lights: lit by what the host brings (instantiate_gltf's default rig).
void grid(Doc& d, int) {
    const Mesh sphere = tangent::make_uv_sphere(0.4f, 32, 16);
    for (int row = 0; row < 5; ++row) {
        for (int col = 0; col < 5; ++col) {
            const double metal = row / 4.0, rough = col / 4.0;
            const std::string name = "metal" + std::to_string(row) + "_rough" + std::to_string(col);
            const int m = d.material({{"name", name},
                                      {"pbrMetallicRoughness",
                                       {{"baseColorFactor", {0.95, 0.93, 0.88, 1.0}},
                                        {"metallicFactor", metal},
                                        {"roughnessFactor", rough}}}});
            d.node({{"name", name},
                    {"mesh", d.mesh(sphere, m)},
                    {"translation", {(col - 2) * 1.0, (2 - row) * 1.0, 0.0}}});
        }
    }
    d.camera({0.0f, 0.0f, 7.5f});
}

void lambert(Doc& d, int) {
    const int white = d.material({{"name", "white"},
                                  {"pbrMetallicRoughness",
                                   {{"baseColorFactor", {1.0, 1.0, 1.0, 1.0}},
                                    {"metallicFactor", 0.0},
                                    {"roughnessFactor", 1.0}}}});
    d.node({{"name", "white"}, {"mesh", d.mesh(tangent::make_uv_sphere(1.0f, 48, 24), white)}});
    d.camera({0.0f, 0.0f, 3.5f});
}

// A strip folded into a V along v = 0.5, its occlusion darkest at the fold.
void crevice(Doc& d, int size) {
    Mesh m = tangent::make_plane(2.0f, 16);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const float y = m.positions[i].y;
        m.positions[i].z = -std::abs(y) < -0.99f ? -0.99f : -(1.0f - std::abs(y)) * 0.9f;
        m.normals[i] = glm::normalize(glm::vec3(0.0f, y < 0.0f ? -0.9f : 0.9f, 1.0f));
    }
    const Image8 ao = paint(size, 1, [](double, double v, double* c) {
        c[0] = 0.15 + 0.85 * std::min(1.0, std::abs(v - 0.5) * 2.2);
    });
    const Image8 base = paint(size, 3, [](double u, double v, double* c) {
        const bool check = (int(u * 8) + int(v * 8)) % 2 == 0;
        c[0] = check ? 0.8 : 0.6, c[1] = check ? 0.7 : 0.5, c[2] = 0.4;
    });
    const int mat = d.material(
        {{"name", "crevice"},
         {"pbrMetallicRoughness",
          {{"baseColorTexture", {{"index", d.texture(base, "base.png")}}},
           {"metallicFactor", 0.0},
           {"roughnessFactor", 0.7}}},
         {"occlusionTexture", {{"index", d.texture(ao, "occlusion.png")}, {"strength", 1.0}}}});
    d.node({{"name", "crevice"}, {"mesh", d.mesh(m, mat)}});
    d.point_light({0.5f, 0.3f, 3.0f}, 1.0);
    d.camera({0.0f, 0.0f, 3.2f});
}

// Leaf cards: a leaf shape in alpha (an ellipse with a stem), MASK at 0.5, double-sided.
void foliage(Doc& d, int size) {
    const Image8 leaf = paint(size, 4, [](double u, double v, double* c) {
        const double x = (u - 0.5) / 0.35, y = (v - 0.45) / 0.45;
        const bool blade = x * x + y * y < 1.0, stem = std::abs(u - 0.5) < 0.03 && v > 0.5;
        c[0] = 0.2 + 0.3 * v, c[1] = 0.55 + 0.3 * (1.0 - v), c[2] = 0.15;
        c[3] = blade || stem ? 1.0 : 0.0;
    });
    const int mat = d.material({{"name", "leaf"},
                                {"alphaMode", "MASK"},
                                {"alphaCutoff", 0.5},
                                {"doubleSided", true},
                                {"pbrMetallicRoughness",
                                 {{"baseColorTexture", {{"index", d.texture(leaf, "leaf.png")}}},
                                  {"metallicFactor", 0.0},
                                  {"roughnessFactor", 0.6}}}});
    const int card = d.mesh(tangent::make_plane(1.6f, 1), mat);
    for (int k = 0; k < 3; ++k) {
        d.node({{"name", "card " + std::to_string(k)},
                {"mesh", card},
                {"rotation", rotation(kPi / 3.0 * k, {0, 1, 0})}});
    }
    d.point_light({1.5f, 2.0f, 3.0f}, 1.5);
    d.camera({0.0f, 0.2f, 3.2f});
}

// An opaque wall and, in front, a pane with a coverage ramp (RGBA base colour x factor alpha 0.8).
void pane(Doc& d, int size) {
    const Image8 glass = paint(size, 4, [](double u, double v, double* c) {
        c[0] = 0.3, c[1] = 0.6, c[2] = 0.95, c[3] = 0.2 + 0.8 * u * (1.0 - 0.3 * v);
    });
    const int wall = d.material({{"name", "wall"},
                                 {"pbrMetallicRoughness",
                                  {{"baseColorFactor", {0.85, 0.35, 0.2, 1.0}},
                                   {"metallicFactor", 0.0},
                                   {"roughnessFactor", 0.8}}}});
    const int glass_mat =
        d.material({{"name", "glass"},
                    {"alphaMode", "BLEND"},
                    {"pbrMetallicRoughness",
                     {{"baseColorTexture", {{"index", d.texture(glass, "glass.png")}}},
                      {"baseColorFactor", {1.0, 1.0, 1.0, 0.8}},
                      {"metallicFactor", 0.0},
                      {"roughnessFactor", 0.3}}}});
    d.node({{"name", "wall"},
            {"mesh", d.mesh(tangent::make_plane(4.0f, 4), wall)},
            {"translation", {0, 0, -0.6}}});
    d.node({{"name", "pane"}, {"mesh", d.mesh(tangent::make_plane(1.6f, 4), glass_mat)}});
    d.point_light({1.0f, 1.0f, 2.5f}, 1.5);
    d.camera({0.2f, 0.1f, 3.0f});
}

// A transformed, mirrored and clamped base colour; occlusion on TEXCOORD_1; vertex colours.
void tile(Doc& d, int size) {
    const Image8 arrow = paint(size, 3, [](double u, double v, double* c) {
        const bool shaft = std::abs(u - 0.5) < 0.1 && v > 0.35;
        const bool head = v <= 0.35 && v > 0.1 && std::abs(u - 0.5) < (v - 0.1) * 1.4;
        c[0] = shaft || head ? 0.9 : 0.3 + 0.4 * u, c[1] = shaft || head ? 0.8 : 0.3, c[2] = 0.35;
    });
    const Image8 ao = paint(size, 1, [](double u, double v, double* c) {
        c[0] = 0.4 + 0.6 * std::min({u, v, 1.0 - u, 1.0 - v}) * 2.0;
    });
    const int mirrored = d.sampler(33648, 33071, 9729, 9987);  // MIRRORED_REPEAT, CLAMP_TO_EDGE
    json base = {{"index", d.texture(arrow, "arrow.png", mirrored)},
                 {"extensions",
                  {{"KHR_texture_transform",
                    {{"offset", {0.5, 0.1}}, {"rotation", 0.4}, {"scale", {1.5, 1.2}}}}}}};
    d.uses("KHR_texture_transform");
    const int mat = d.material(
        {{"name", "tile"},
         {"pbrMetallicRoughness",
          {{"baseColorTexture", base}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.5}}},
         {"occlusionTexture", {{"index", d.texture(ao, "occlusion.png")}, {"texCoord", 1}}}});
    Mesh m = tangent::make_plane(2.0f, 8);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3 p = m.positions[i];
        m.uvs1.push_back(glm::vec2(0.5f + 0.5f * p.x, 0.5f - 0.5f * p.y));
        m.colors.emplace_back(1.0f, 0.75f + 0.25f * p.x, 0.75f + 0.25f * p.y, 1.0f);
    }
    d.node({{"name", "tile"}, {"mesh", d.mesh(m, mat)}});
    d.point_light({0.5f, 0.8f, 2.5f}, 1.2);
    d.camera({0.0f, 0.0f, 2.6f});
}

// The quaternions of turns by each of `angles` about `axis`, flat (x, y, z, w each): an
// animation's rotation output.
std::vector<float> rotations(std::initializer_list<double> angles, glm::dvec3 axis) {
    std::vector<float> out;
    for (double a : angles) {
        const json q = rotation(a, axis);
        for (int k = 0; k < 4; ++k) {
            out.push_back(q[std::size_t(k)].get<float>());
        }
    }
    return out;
}

// A parent cube turning (LINEAR), its child stepping sideways (STEP) and pulsing (CUBICSPLINE).
void hierarchy(Doc& d, int) {
    const int mat = d.material({{"name", "cube"},
                                {"pbrMetallicRoughness",
                                 {{"baseColorFactor", {0.7, 0.75, 0.8, 1.0}},
                                  {"metallicFactor", 0.0},
                                  {"roughnessFactor", 0.5}}}});
    const int cube = d.mesh(tangent::make_cube(0.6f), mat);
    const int child =
        d.node({{"name", "child"}, {"mesh", cube}, {"translation", {1.0, 0, 0}}}, false);
    const int parent = d.node({{"name", "parent"}, {"mesh", cube}, {"children", {child}}});
    const std::vector<float> t2 = {0.0f, 2.0f}, t3 = {0.0f, 1.0f, 2.0f};
    const std::vector<float> rot = rotations({0.0, kPi}, {0, 1, 0});
    const std::vector<float> steps = {1.0f, 0.0f, 0.0f, 1.4f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f};
    // CUBICSPLINE: in-tangent, value, out-tangent per key.
    std::vector<float> pulse;
    for (float s : {1.0f, 1.5f, 1.0f}) {
        pulse.insert(pulse.end(), {0, 0, 0, s, s, s, 0, 0, 0});
    }
    auto sampler = [&](const std::vector<float>& in, const std::vector<float>& out,
                       const char* type, const char* interpolation) {
        return json{{"input", d.accessor(in, "SCALAR", true, 0)},
                    {"output", d.accessor(out, type, false, 0)},
                    {"interpolation", interpolation}};
    };
    d.doc()["animations"] = {
        {{"name", "turn"},
         {"samplers",
          {sampler(t2, rot, "VEC4", "LINEAR"), sampler(t3, steps, "VEC3", "STEP"),
           sampler(t3, pulse, "VEC3", "CUBICSPLINE")}},
         {"channels",
          {{{"sampler", 0}, {"target", {{"node", parent}, {"path", "rotation"}}}},
           {{"sampler", 1}, {"target", {{"node", child}, {"path", "translation"}}}},
           {{"sampler", 2}, {"target", {{"node", child}, {"path", "scale"}}}}}}}};
    d.point_light({1.5f, 2.0f, 3.0f}, 1.5);
    d.camera({0.5f, 0.6f, 4.0f});
}

// A floor (facing +Y) under a spot light pointing down, inner 0.25 and outer 0.45 rad.
void spot(Doc& d, int size) {
    const Image8 base = paint(size, 3, [](double u, double v, double* c) {
        const bool check = (int(u * 6) + int(v * 6)) % 2 == 0;
        c[0] = c[1] = c[2] = check ? 0.85 : 0.65;
    });
    const int mat = d.material({{"name", "floor"},
                                {"pbrMetallicRoughness",
                                 {{"baseColorTexture", {{"index", d.texture(base, "floor.png")}}},
                                  {"metallicFactor", 0.0},
                                  {"roughnessFactor", 0.6}}}});
    d.node({{"name", "floor"},
            {"mesh", d.mesh(tangent::make_plane(4.0f, 32), mat)},
            {"rotation", rotation(-kPi / 2.0, {1, 0, 0})}});
    d.light({{"type", "spot"},
             {"color", {1.0, 0.95, 0.85}},
             {"intensity", 2.0},
             {"spot", {{"innerConeAngle", 0.25}, {"outerConeAngle", 0.45}}}},
            {0.0f, 2.0f, 0.0f}, rotation(-kPi / 2.0, {1, 0, 0}));
    d.camera({0.0f, 2.6f, 3.0f}, rotation(-0.7, {1, 0, 0}));
}

// A column of four stacked quads skinned to two joints (JOINTS_0 as unsigned shorts, WEIGHTS_0
// blending across the middle), inverse bind matrices, the upper joint bending (LINEAR).
void skin(Doc& d, int) {
    const int mat = d.material({{"name", "skin"},
                                {"pbrMetallicRoughness",
                                 {{"baseColorFactor", {0.8, 0.6, 0.5, 1.0}},
                                  {"metallicFactor", 0.0},
                                  {"roughnessFactor", 0.7}}}});
    Mesh m = tangent::make_plane(1.0f, 1);
    std::vector<glm::vec3> pos;
    std::vector<glm::vec2> uv;
    std::vector<std::uint16_t> joints;
    std::vector<float> weights;
    for (int row = 0; row <= 4; ++row) {
        for (int col = 0; col <= 1; ++col) {
            const float y = float(row) * 0.5f;
            pos.emplace_back(float(col) * 0.5f - 0.25f, y, 0.0f);
            uv.emplace_back(float(col), float(row) / 4.0f);
            const float upper = std::clamp((y - 0.5f) / 1.0f, 0.0f, 1.0f);
            joints.insert(joints.end(), {0, std::uint16_t(upper > 0.0f ? 1 : 0), 0, 0});
            weights.insert(weights.end(), {1.0f - upper, upper, 0.0f, 0.0f});
        }
    }
    m.positions = pos;
    m.uvs = uv;
    m.normals.assign(pos.size(), glm::vec3(0, 0, 1));
    m.tangents.assign(pos.size(), glm::vec4(1, 0, 0, 1));
    m.indices.clear();
    for (std::uint32_t row = 0; row < 4; ++row) {
        const std::uint32_t a = row * 2, b = a + 1, c = a + 2, e = a + 3;
        m.indices.insert(m.indices.end(), {a, b, c, b, e, c});
    }
    const int mesh = d.mesh(m, mat);
    d.doc()["meshes"][std::size_t(mesh)]["primitives"][0]["attributes"]["JOINTS_0"] =
        d.accessor(joints, "VEC4", false);
    d.doc()["meshes"][std::size_t(mesh)]["primitives"][0]["attributes"]["WEIGHTS_0"] =
        d.accessor(weights, "VEC4", false);
    const int upper = d.node({{"name", "upper"}, {"translation", {0, 1.0, 0}}}, false);
    const int root = d.node({{"name", "root"}, {"children", {upper}}});
    // Inverse bind matrices (column-major): the root at the origin, the upper joint at y = 1.
    const std::vector<float> ibm = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0,  0, 1,
                                    1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1};
    d.doc()["skins"] = {{{"joints", {root, upper}},
                         {"skeleton", root},
                         {"inverseBindMatrices", d.accessor(ibm, "MAT4", false, 0)}}};
    d.node({{"name", "column"}, {"mesh", mesh}, {"skin", 0}});
    const std::vector<float> rot = rotations({0.0, 0.6, 0.0}, {0, 0, 1});
    d.doc()["animations"] = {
        {{"name", "bend"},
         {"samplers",
          {{{"input", d.accessor(std::vector<float>{0.0f, 1.0f, 2.0f}, "SCALAR", true, 0)},
            {"output", d.accessor(rot, "VEC4", false, 0)},
            {"interpolation", "LINEAR"}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", upper}, {"path", "rotation"}}}}}}}};
    d.point_light({1.0f, 2.0f, 3.0f}, 1.5);
    d.camera({0.0f, 1.0f, 4.0f});
}

// A quad with two morph targets: the first raises its top edge (a plain accessor), the second
// pushes one corner out through a sparse accessor (no buffer view: zeros, one value replaced);
// the weights animate (LINEAR).
void morph(Doc& d, int) {
    const int mat = d.material({{"name", "morph"},
                                {"pbrMetallicRoughness",
                                 {{"baseColorFactor", {0.5, 0.7, 0.9, 1.0}},
                                  {"metallicFactor", 0.0},
                                  {"roughnessFactor", 0.4}}}});
    const Mesh m = tangent::make_plane(2.0f, 1);
    const int mesh = d.mesh(m, mat);
    std::vector<glm::vec3> raise(m.positions.size(), glm::vec3(0));
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        if (m.positions[i].y > 0.0f) {
            raise[i] = glm::vec3(0, 0.5f, 0);
        }
    }
    const int raised = d.accessor(raise, "VEC3", true);
    const std::vector<std::uint32_t> at = {0};
    const std::vector<glm::vec3> corner = {{0.0f, 0.0f, 0.8f}};
    const int idx = d.accessor(at, "SCALAR", false, 0);
    const int val = d.accessor(corner, "VEC3", false, 0);
    auto& accessors = d.doc()["accessors"];
    const json sparse = {
        {"componentType", 5126},
        {"count", m.positions.size()},
        {"type", "VEC3"},
        {"min", {0.0, 0.0, 0.0}},
        {"max", {0.0, 0.0, 0.8}},
        {"sparse",
         {{"count", 1},
          {"indices",
           {{"bufferView", accessors[std::size_t(idx)]["bufferView"]}, {"componentType", 5125}}},
          {"values", {{"bufferView", accessors[std::size_t(val)]["bufferView"]}}}}}};
    accessors.push_back(sparse);
    auto& mj = d.doc()["meshes"][std::size_t(mesh)];
    mj["primitives"][0]["targets"] = {{{"POSITION", raised}}, {{"POSITION", accessors.size() - 1}}};
    mj["weights"] = {0.5, 0.0};
    const int node = d.node({{"name", "morphing"}, {"mesh", mesh}});
    d.doc()["animations"] = {
        {{"name", "breathe"},
         {"samplers",
          {{{"input", d.accessor(std::vector<float>{0.0f, 1.0f}, "SCALAR", true, 0)},
            {"output", d.accessor(std::vector<float>{0.0f, 0.0f, 1.0f, 1.0f}, "SCALAR", false, 0)},
            {"interpolation", "LINEAR"}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", node}, {"path", "weights"}}}}}}}};
    d.point_light({1.0f, 1.5f, 3.0f}, 1.5);
    d.camera({0.0f, 0.0f, 4.0f});
}

// The sky's radiance at direction d (+Y up): a gradient over a dim floor, and a small sun.
glm::vec3 sky(glm::dvec3 d) {
    const glm::dvec3 sun = glm::normalize(glm::dvec3(-0.4, 0.6, 0.7));
    const double s = std::pow(std::max(0.0, glm::dot(d, sun)), 200.0) * 40.0;
    const glm::dvec3 c =
        d.y >= 0.0 ? glm::mix(glm::dvec3(0.9, 0.9, 1.0), glm::dvec3(0.3, 0.45, 0.9), std::sqrt(d.y))
                   : glm::dvec3(0.25, 0.22, 0.2);
    return glm::vec3(c + s);
}

// sky.hdr and sky.exr in `dir`: w x w/2, longitude along x as tangent::cube_from_equirect reads it.
bool write_environment(const fs::path& dir, int w) {
    const int h = w / 2;
    std::vector<float> px;
    for (int y = 0; y < h; ++y) {
        const double theta = (y + 0.5) / h * kPi;
        for (int x = 0; x < w; ++x) {
            const double phi = ((x + 0.5) / w - 0.5) * 2.0 * kPi;
            const glm::vec3 c = sky({std::sin(theta) * std::sin(phi), std::cos(theta),
                                     -std::sin(theta) * std::cos(phi)});
            px.insert(px.end(), {c.r, c.g, c.b});
        }
    }
    for (const char* name : {"sky.hdr", "sky.exr"}) {
        const std::string path = (dir / name).string();
        auto out = OIIO::ImageOutput::create(path);
        OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
        spec.attribute("DateTime",
                       "2000:01:01 00:00:00");  // else the time of writing: not the same bytes
        if (!out || !out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, px.data()) ||
            !out->close()) {
            std::fprintf(stderr, "tangent-make-test-assets: cannot write %s\n", path.c_str());
            return false;
        }
        std::printf("wrote %s\n", path.c_str());
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    fs::path out;
    int size = 64;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--size" && i + 1 < argc) {
            char* end = nullptr;
            const long v = std::strtol(argv[++i], &end, 10);
            if (end == argv[i] || *end != '\0' || v < 4 || v > 4096) {
                std::fprintf(stderr, "tangent-make-test-assets: --size wants 4..4096, got '%s'\n",
                             argv[i]);
                return 2;
            }
            size = int(v);
        } else if (out.empty() && !a.starts_with("-")) {
            out = a;
        } else {
            std::fprintf(stderr, "tangent-make-test-assets: unknown or incomplete argument '%s'\n",
                         a.c_str());
            return 2;
        }
    }
    if (out.empty()) {
        std::fprintf(stderr, "usage: tangent-make-test-assets OUT_DIR [--size N]\n");
        return 2;
    }
    const std::pair<const char*, void (*)(Doc&, int)> kinds[] = {
        {"spheres", spheres},    {"crevice", crevice},     {"foliage", foliage}, {"pane", pane},
        {"tile", tile},          {"hierarchy", hierarchy}, {"spot", spot},       {"skin", skin},
        {"morph", morph},        {"grid", grid},           {"lambert", lambert}, {"bottle", bottle},
        {"bottle_sg", bottle_sg}};
    for (const auto& [name, make] : kinds) {
        const fs::path dir = out / name;
        std::error_code ec;
        fs::create_directories(dir, ec);
        Doc d(dir, name);
        make(d, size);
        if (!d.write()) {
            return 1;
        }
        std::printf("wrote %s\n", (dir / (std::string(name) + ".gltf")).string().c_str());
    }
    std::error_code ec;
    fs::create_directories(out / "environment", ec);
    return write_environment(out / "environment", 64) ? 0 : 1;
}
