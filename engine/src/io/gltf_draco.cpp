// KHR_draco_mesh_compression (the pre-pass of gltf_json_pass.hpp): each Draco primitive's
// bufferView decoded with libdraco; its attributes (as the extension's ids name them) and its
// triangles written, in the types their accessors declare, into one new buffer that goes to
// tinygltf as a data URI, each accessor given a view of its part.
#include "gltf_bytes.hpp"
#include "gltf_json_pass.hpp"

#include <draco/compression/decode.h>

#include <cstring>
#include <memory>

namespace tangent::io {
namespace {

constexpr const char* kExt = "KHR_draco_mesh_compression";

// The bytes of one component of `type` (5121 unsigned byte ... 5126 float); 0 for others.
std::size_t component_size(std::uint64_t type) {
    switch (type) {
        case 5120:
        case 5121:
            return 1;
        case 5122:
        case 5123:
            return 2;
        case 5125:
        case 5126:
            return 4;
        default:
            return 0;
    }
}

std::size_t components(const std::string& type) {
    return type == "SCALAR" ? 1
           : type == "VEC2" ? 2
           : type == "VEC3" ? 3
           : type == "VEC4" ? 4
           : type == "MAT4" ? 16
                            : 0;
}

// Point i's value of `a` as `n` components of `type`, appended to `out`.
template <class T>
bool append_value(const draco::PointAttribute& a, draco::PointIndex i, std::size_t n,
                  std::vector<std::uint8_t>& out) {
    T v[16] = {};
    if (!a.ConvertValue<T>(a.mapped_index(i), std::int8_t(n), v)) {
        return false;
    }
    const std::size_t at = out.size();
    out.resize(at + n * sizeof(T));
    std::memcpy(out.data() + at, v, n * sizeof(T));
    return true;
}

bool append_point(const draco::PointAttribute& a, draco::PointIndex i, std::size_t n,
                  std::uint64_t type, std::vector<std::uint8_t>& out) {
    switch (type) {
        case 5120:
            return append_value<std::int8_t>(a, i, n, out);
        case 5121:
            return append_value<std::uint8_t>(a, i, n, out);
        case 5122:
            return append_value<std::int16_t>(a, i, n, out);
        case 5123:
            return append_value<std::uint16_t>(a, i, n, out);
        case 5125:
            return append_value<std::uint32_t>(a, i, n, out);
        default:
            return append_value<float>(a, i, n, out);
    }
}

// What one primitive's decode adds: the new buffer's bytes (views 4-byte aligned) and the views.
struct Output {
    std::vector<std::uint8_t> bytes;
    json views = json::array();
    std::uint64_t buffer = 0;  // the new buffer's index
    std::uint64_t first_view = 0;
};

// Appends `data` as a view of the new buffer; returns the view's index.
std::uint64_t add_view(Output& out, const std::vector<std::uint8_t>& data) {
    out.bytes.resize((out.bytes.size() + 3) / 4 * 4, 0);
    out.views.push_back(
        {{"buffer", out.buffer}, {"byteOffset", out.bytes.size()}, {"byteLength", data.size()}});
    out.bytes.insert(out.bytes.end(), data.begin(), data.end());
    return out.first_view + out.views.size() - 1;
}

// The accessor `index` of doc, checked to be one this decode may fill.
Result<json*> accessor(json& doc, const json& index, const std::string& what) {
    if (!doc.contains("accessors")) {
        return Error{what + ": the file has no accessors"};
    }
    json& accessors = doc["accessors"];
    if (!index.is_number_unsigned() || !accessors.is_array() ||
        index.get<std::uint64_t>() >= accessors.size() ||
        !accessors[index.get<std::size_t>()].is_object()) {
        return Error{what + ": accessor " + index.dump() + " out of range"};
    }
    return &accessors[index.get<std::size_t>()];
}

// The primitive's triangles into its indices accessor.
Status write_indices(const draco::Mesh& mesh, json& acc, Output& out, const std::string& what) {
    const std::uint64_t type = json_unsigned(acc, "componentType");
    const std::size_t size = type == 5121 ? 1 : type == 5123 ? 2 : type == 5125 ? 4 : 0;
    const std::uint64_t count = std::uint64_t(mesh.num_faces()) * 3;
    if (size == 0 || json_unsigned(acc, "count") != count) {
        return Error{what + " indices: the accessor (count " +
                     std::to_string(json_unsigned(acc, "count")) + ", componentType " +
                     std::to_string(type) + ") does not hold the decoded " + std::to_string(count) +
                     " unsigned indices"};
    }
    std::vector<std::uint8_t> data(count * size);
    for (draco::FaceIndex f(0); f < mesh.num_faces(); ++f) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.face(f)[k].value();
            if (v >= mesh.num_points()) {
                return Error{what + " indices: index " + std::to_string(v) + " is beyond the " +
                             std::to_string(mesh.num_points()) + " decoded points"};
            }
            if (size < 4 && v >> (8 * size) != 0) {
                return Error{what + " indices: index " + std::to_string(v) +
                             " does not fit componentType " + std::to_string(type)};
            }
            std::memcpy(data.data() + (std::size_t(f.value()) * 3 + std::size_t(k)) * size, &v,
                        size);  // little-endian
        }
    }
    acc["bufferView"] = add_view(out, data);
    acc.erase("byteOffset");
    return Ok{};
}

// One attribute (`id` in the Draco mesh) into its accessor.
Status write_attribute(const draco::Mesh& mesh, int id, json& acc, Output& out,
                       const std::string& what) {
    const draco::PointAttribute* a = mesh.GetAttributeByUniqueId(std::uint32_t(id));
    const std::uint64_t type = json_unsigned(acc, "componentType");
    const std::size_t n = components(json_string(acc, "type"));
    // A normalized integer accessor takes only a Draco attribute of its own integers.
    const bool normalized = acc.contains("normalized") && acc["normalized"].is_boolean() &&
                            acc["normalized"].get<bool>();
    if (a && normalized && a->data_type() == draco::DT_FLOAT32) {
        return Error{what + ": the Draco attribute " + std::to_string(id) +
                     " holds floats, its accessor normalized integers"};
    }
    if (a && a->size() == 0) {
        return Error{what + ": the Draco attribute " + std::to_string(id) + " has no values"};
    }
    if (!a || component_size(type) == 0 || n == 0 || n > 16 ||
        json_unsigned(acc, "count") != mesh.num_points()) {
        return Error{what + ": the Draco attribute " + std::to_string(id) +
                     (a ? " does not match its accessor (count " +
                              std::to_string(json_unsigned(acc, "count")) + ", " +
                              std::to_string(mesh.num_points()) + " decoded points)"
                        : " is not in the decoded mesh")};
    }
    std::vector<std::uint8_t> data;
    data.reserve(std::size_t(mesh.num_points()) * n * component_size(type));
    for (draco::PointIndex i(0); i < mesh.num_points(); ++i) {
        if (a->mapped_index(i).value() >= a->size() || !append_point(*a, i, n, type, data)) {
            return Error{what + ": the Draco attribute " + std::to_string(id) +
                         " cannot be read as its accessor's " + std::to_string(n) + " components"};
        }
    }
    acc["bufferView"] = add_view(out, data);
    acc.erase("byteOffset");
    return Ok{};
}

// Primitive `where` (its extension object `ext`) decoded into `out`.
Status decode_primitive(json& doc, json& prim, const json& ext, GltfBuffers& buffers, Output& out,
                        const GltfBudgets& budgets, const std::string& what) {
    const std::uint64_t view = json_unsigned(ext, "bufferView", UINT64_MAX);
    if (!doc.contains("bufferViews") || !doc["bufferViews"].is_array() ||
        view >= doc["bufferViews"].size() || !doc["bufferViews"][view].is_object()) {
        return Error{what + ": bufferView " + std::to_string(view) + " out of range"};
    }
    const json& v = doc["bufferViews"][view];
    auto src = buffers.of(json_unsigned(v, "buffer", UINT64_MAX), what);
    if (!src) {
        return Error{src.error()};
    }
    const std::uint64_t off = json_unsigned(v, "byteOffset"), len = json_unsigned(v, "byteLength");
    if (off > src->size() || len > src->size() - off) {
        return Error{what + ": bufferView " + std::to_string(view) + " is outside its buffer"};
    }
    draco::DecoderBuffer in;
    in.Init(reinterpret_cast<const char*>(src->data() + off), std::size_t(len));
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    if (!decoded.ok()) {
        return Error{what + ": the Draco data does not decode (" +
                     decoded.status().error_msg_string() + ")"};
    }
    const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
    // At most 64 bytes a point and 12 a triangle are written; all primitives' output together is
    // held to the budget.
    const std::uint64_t bound = std::uint64_t(mesh->num_points()) * 64 +
                                std::uint64_t(mesh->num_faces()) * 12 + out.bytes.size();
    if (bound > budgets.decoded_bytes) {
        return Error{what + ": " + std::to_string(mesh->num_points()) + " points and " +
                     std::to_string(mesh->num_faces()) +
                     " triangles pass the decoded-bytes budget of " +
                     bytes_text(budgets.decoded_bytes)};
    }
    if (!prim.contains("indices") && mesh->num_faces() > 0) {
        return Error{what + ": the primitive has no indices accessor for its " +
                     std::to_string(mesh->num_faces()) + " decoded triangles"};
    }
    if (prim.contains("indices")) {
        auto acc = accessor(doc, prim["indices"], what + " indices");
        if (!acc) {
            return Error{acc.error()};
        }
        if (Status st = write_indices(*mesh, **acc, out, what); !st) {
            return st;
        }
    }
    const json& attributes = ext.contains("attributes") ? ext["attributes"] : json::object();
    for (const auto& [semantic, id] : attributes.items()) {
        const std::string at = what + " " + semantic;
        const json& attrs = prim.contains("attributes") ? prim["attributes"] : json::object();
        if (!id.is_number_integer() || !attrs.is_object() || !attrs.contains(semantic)) {
            return Error{at +
                         ": not an attribute of the primitive, or its Draco id is not a "
                         "number"};
        }
        auto acc = accessor(doc, attrs[semantic], at);
        if (!acc) {
            return Error{acc.error()};
        }
        if (Status st = write_attribute(*mesh, id.get<int>(), **acc, out, at); !st) {
            return st;
        }
    }
    return Ok{};
}

}  // namespace

Status decode_draco_primitives(json& doc, GltfBuffers& buffers, const GltfBudgets& budgets,
                               const std::string& name) {
    if (!doc.contains("meshes") || !doc["meshes"].is_array() || !doc.contains("buffers") ||
        !doc["buffers"].is_array()) {
        return Ok{};  // the pre-pass says what is wrong (no key is added to the file)
    }
    json& meshes = doc["meshes"];
    Output out;
    out.buffer = doc["buffers"].size();
    if (!doc.contains("bufferViews") || !doc["bufferViews"].is_array()) {
        doc["bufferViews"] = json::array();
    }
    out.first_view = doc["bufferViews"].size();
    for (std::size_t m = 0; m < meshes.size(); ++m) {
        if (!meshes[m].is_object() || !meshes[m].contains("primitives")) {
            continue;
        }
        json& prims = meshes[m]["primitives"];
        for (std::size_t p = 0; prims.is_array() && p < prims.size(); ++p) {
            json& prim = prims[p];
            if (!prim.is_object() || !prim.contains("extensions") ||
                !prim["extensions"].is_object() || !prim["extensions"].contains(kExt)) {
                continue;
            }
            const std::string what = name + ": mesh " + std::to_string(m) + " primitive " +
                                     std::to_string(p) + " (" + kExt + ")";
            const json ext = prim["extensions"][kExt];
            if (!ext.is_object()) {
                return Error{what + ": the extension is not an object"};
            }
            if (Status st = decode_primitive(doc, prim, ext, buffers, out, budgets, what); !st) {
                return st;
            }
            prim["extensions"].erase(kExt);
        }
    }
    if (out.views.empty()) {
        return Ok{};
    }
    doc["buffers"].push_back({{"byteLength", out.bytes.size()}, {"uri", data_uri(out.bytes)}});
    for (json& v : out.views) {
        doc["bufferViews"].push_back(std::move(v));
    }
    return Ok{};
}

}  // namespace tangent::io
