// EXT_meshopt_compression (the pre-pass of gltf_json_pass.hpp): each compressed bufferView
// decoded with meshoptimizer's decoders and filters into the fallback buffer it names, which goes
// to tinygltf as a data URI.
#include "gltf_bytes.hpp"
#include "gltf_json_pass.hpp"

#include <meshoptimizer.h>

#include <algorithm>

namespace tangent::io {
namespace {

constexpr const char* kExt = "EXT_meshopt_compression";

// One compressed view decoded into `dst` (its `count` x `stride` bytes).
Status decode_view(const json& ext, std::span<const std::uint8_t> src, std::uint8_t* dst,
                   std::uint64_t count, std::uint64_t stride, const std::string& what) {
    const std::string mode = json_string(ext, "mode");
    const std::string filter = json_string(ext, "filter", "NONE");
    int rc = -1;
    if (mode == "ATTRIBUTES") {
        if (stride == 0 || stride % 4 != 0 || stride > 256) {
            return Error{what + ": byteStride " + std::to_string(stride) +
                         " is not a multiple of 4 up to 256"};
        }
        rc = meshopt_decodeVertexBuffer(dst, count, stride, src.data(), src.size());
    } else if (mode == "TRIANGLES" || mode == "INDICES") {
        if (stride != 2 && stride != 4) {
            return Error{what + ": byteStride " + std::to_string(stride) + " is not 2 or 4"};
        }
        if (mode == "TRIANGLES" && count % 3 != 0) {
            return Error{what + ": " + std::to_string(count) + " indices are not whole triangles"};
        }
        rc = mode == "TRIANGLES"
                 ? meshopt_decodeIndexBuffer(dst, count, stride, src.data(), src.size())
                 : meshopt_decodeIndexSequence(dst, count, stride, src.data(), src.size());
    } else {
        return Error{what + ": unknown mode '" + mode + "'"};
    }
    if (rc != 0) {
        return Error{what + ": the " + mode + " payload does not decode (meshopt error " +
                     std::to_string(rc) + ")"};
    }
    if (filter == "OCTAHEDRAL" && (stride == 4 || stride == 8) && mode == "ATTRIBUTES") {
        meshopt_decodeFilterOct(dst, count, stride);
    } else if (filter == "QUATERNION" && stride == 8 && mode == "ATTRIBUTES") {
        meshopt_decodeFilterQuat(dst, count, stride);
    } else if (filter == "EXPONENTIAL" && mode == "ATTRIBUTES") {
        meshopt_decodeFilterExp(dst, count, stride);
    } else if (filter != "NONE") {
        return Error{what + ": filter '" + filter + "' does not apply to mode " + mode +
                     " with byteStride " + std::to_string(stride)};
    }
    return Ok{};
}

// The fallback buffers being filled, and their bytes together (held to the decoded-bytes budget).
struct Fallback {
    std::map<std::uint64_t, std::vector<std::uint8_t>> buffers;
    std::uint64_t total = 0;
};

// The compressed view `v` (bufferViews[i]) decoded into its fallback buffer's bytes.
Status decode_into(const json& v, std::size_t i, GltfBuffers& buffers, Fallback& fallback,
                   const json& doc_buffers, bool glb, const GltfBudgets& budgets,
                   const std::string& name) {
    const std::string what = name + ": bufferViews[" + std::to_string(i) + "] (" + kExt + ")";
    const json& ext = v["extensions"][kExt];
    if (!ext.is_object()) {
        return Error{what + ": the extension is not an object"};
    }
    const std::uint64_t count = json_unsigned(ext, "count"),
                        stride = json_unsigned(ext, "byteStride");
    const std::uint64_t off = json_unsigned(ext, "byteOffset"),
                        len = json_unsigned(ext, "byteLength");
    auto src = buffers.of(json_unsigned(ext, "buffer", UINT64_MAX), what);
    if (!src) {
        return Error{src.error()};
    }
    if (off > src->size() || len > src->size() - off) {
        return Error{what + ": bytes " + std::to_string(off) + "+" + std::to_string(len) +
                     " are outside its source buffer's " + std::to_string(src->size())};
    }
    std::uint64_t size = 0;
    const std::uint64_t target = json_unsigned(v, "buffer", UINT64_MAX),
                        at = json_unsigned(v, "byteOffset");
    if (mul_overflows(count, stride, &size) || size > budgets.decoded_bytes ||
        size > json_unsigned(v, "byteLength")) {
        return Error{what + ": " + std::to_string(count) + " x " + std::to_string(stride) +
                     " decoded bytes do not fit the view's byteLength (or the budget)"};
    }
    if (!doc_buffers.is_array() || target >= doc_buffers.size() ||
        !doc_buffers[target].is_object() || doc_buffers[target].contains("uri") ||
        (glb && target == 0)) {
        return Error{what + ": its target buffer " + std::to_string(target) +
                     " is not a fallback buffer without data"};
    }
    const std::uint64_t capacity = json_unsigned(doc_buffers[target], "byteLength");
    if (at > capacity || size > capacity - at) {
        return Error{what + ": decoded bytes " + std::to_string(at) + "+" + std::to_string(size) +
                     " are outside buffer " + std::to_string(target) + "'s byteLength " +
                     std::to_string(capacity)};
    }
    std::vector<std::uint8_t>& dst = fallback.buffers[target];
    if (dst.empty()) {
        if (capacity > budgets.decoded_bytes - std::min(budgets.decoded_bytes, fallback.total)) {
            return Error{what + ": the fallback buffers' " + bytes_text(fallback.total + capacity) +
                         " pass the decoded-bytes budget of " + bytes_text(budgets.decoded_bytes)};
        }
        fallback.total += capacity;
        dst.resize(std::size_t(capacity));
    }
    return decode_view(ext, src->subspan(off, len), dst.data() + at, count, stride, what);
}

}  // namespace

Status decode_meshopt_views(json& doc, GltfBuffers& buffers, const GltfBudgets& budgets,
                            const std::string& name) {
    if (!doc.contains("bufferViews") || !doc["bufferViews"].is_array()) {
        return Ok{};  // the pre-pass says what is wrong (no key is added to the file)
    }
    json& views = doc["bufferViews"];
    const json& buffers_json = buffers.json_buffers();
    Fallback fallback;
    for (std::size_t i = 0; i < views.size(); ++i) {
        json& v = views[i];
        if (!v.is_object() || !v.contains("extensions") || !v["extensions"].is_object() ||
            !v["extensions"].contains(kExt)) {
            continue;
        }
        if (Status st =
                decode_into(v, i, buffers, fallback, buffers_json, buffers.glb(), budgets, name);
            !st) {
            return st;
        }
        v["extensions"].erase(kExt);
    }
    for (auto& [index, data] : fallback.buffers) {
        json& b = doc["buffers"][index];
        b["uri"] = data_uri(data);
        if (b.contains("extensions") && b["extensions"].is_object()) {
            b["extensions"].erase(kExt);
        }
    }
    return Ok{};
}

}  // namespace tangent::io
