#include "gltf_meshopt.hpp"

#include "gltf_bytes.hpp"

#include <OpenImageIO/strutil.h>
#include <meshoptimizer.h>
#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <map>
#include <string_view>

namespace tangent::io {
namespace {

using json = nlohmann::json;

constexpr const char* kExt = "EXT_meshopt_compression";

std::uint32_t le32(const std::uint8_t* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
           std::uint32_t(p[3]) << 24;
}

void put_le32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) {
        out.push_back(std::uint8_t(v >> (8 * k)));
    }
}

std::uint64_t number(const json& o, const char* key, std::uint64_t fallback = 0) {
    if (!o.is_object()) {
        return fallback;
    }
    const auto it = o.find(key);
    return it != o.end() && it->is_number_unsigned() ? it->get<std::uint64_t>() : fallback;
}

// A string property, or `fallback` where it is absent or not a string.
std::string text_of(const json& o, const char* key, const std::string& fallback = "") {
    if (!o.is_object()) {
        return fallback;
    }
    const auto it = o.find(key);
    return it != o.end() && it->is_string() ? it->get<std::string>() : fallback;
}

// check_gltf_bytes' limit: a deeper document is left to it (which refuses it) before anything
// here recurses through it.
constexpr int kMaxDepth = 64;

// The file split into its JSON and (a .glb's) BIN chunk; check_gltf_bytes has the container's
// rules, this only finds the two.
struct Parts {
    json doc;
    std::span<const std::uint8_t> bin;
};
Result<Parts> split(std::span<const std::uint8_t> b, bool glb, const std::string& name) {
    std::span<const std::uint8_t> text = b;
    Parts p;
    if (glb) {
        if (b.size() < 20 || le32(&b[12]) > b.size() - 20) {
            return Error{name + ": Invalid glTF binary: no JSON chunk"};
        }
        text = b.subspan(20, le32(&b[12]));
        const std::size_t end = 20 + text.size();
        if (end + 8 <= b.size() && le32(&b[end + 4]) == 0x004E4942u &&
            le32(&b[end]) <= b.size() - end - 8) {
            p.bin = b.subspan(end + 8, le32(&b[end]));
        }
    }
    int depth = 0;
    p.doc = json::parse(
        text.begin(), text.end(),
        [&](int d, json::parse_event_t, json&) {
            depth = std::max(depth, d);
            return depth <= kMaxDepth;
        },
        false);
    if (depth > kMaxDepth || p.doc.is_discarded() || !p.doc.is_object()) {
        return Error{name + ": not a readable glTF file (its JSON does not parse)"};
    }
    return p;
}

// One compressed view decoded into `dst` (its `count` x `stride` bytes).
Status decode_view(const json& ext, std::span<const std::uint8_t> src, std::uint8_t* dst,
                   std::uint64_t count, std::uint64_t stride, const std::string& what) {
    const std::string mode = text_of(ext, "mode");
    const std::string filter = text_of(ext, "filter", "NONE");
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

// The bytes of buffer `index` as the file has them: the BIN chunk, a data URI, or an external file.
class Buffers {
  public:
    Buffers(const json& buffers, std::span<const std::uint8_t> bin, bool glb, const BufferReader& r)
        : buffers_(buffers), bin_(bin), glb_(glb), read_(r) {}
    Result<std::span<const std::uint8_t>> of(std::uint64_t index, const std::string& what) {
        if (!buffers_.is_array() || index >= buffers_.size()) {
            return Error{what + ": buffer " + std::to_string(index) + " out of range"};
        }
        if (auto it = held_.find(index); it != held_.end()) {
            return std::span<const std::uint8_t>(it->second);
        }
        const json& b = buffers_[index];
        const std::string uri = text_of(b, "uri");
        if (uri.empty()) {
            if (glb_ && index == 0) {
                return bin_;
            }
            return Error{what + ": buffer " + std::to_string(index) + " has no data"};
        }
        std::vector<std::uint8_t> bytes;
        if (tinygltf::IsDataURI(uri)) {
            std::string mime;
            if (!tinygltf::DecodeDataURI(&bytes, mime, uri, 0, false)) {
                return Error{what + ": buffer " + std::to_string(index) + "'s data URI is bad"};
            }
        } else {
            auto read = read_(uri);
            if (!read) {
                return Error{what + ": buffer " + std::to_string(index) + ": " + read.error()};
            }
            bytes = std::move(read).value();
        }
        return std::span<const std::uint8_t>(held_[index] = std::move(bytes));
    }

  private:
    const json& buffers_;
    std::span<const std::uint8_t> bin_;
    bool glb_;
    const BufferReader& read_;
    std::map<std::uint64_t, std::vector<std::uint8_t>> held_;
};

// The fallback buffers being filled, and their bytes together (held to the decoded-bytes budget).
struct Fallback {
    std::map<std::uint64_t, std::vector<std::uint8_t>> buffers;
    std::uint64_t total = 0;
};

// The compressed view `v` (bufferViews[i]) decoded into its fallback buffer's bytes.
Status decode_into(const json& v, std::size_t i, Buffers& buffers, Fallback& fallback,
                   const json& doc_buffers, bool glb, const GltfBudgets& budgets,
                   const std::string& name) {
    const std::string what = name + ": bufferViews[" + std::to_string(i) + "] (" + kExt + ")";
    const json& ext = v["extensions"][kExt];
    if (!ext.is_object()) {
        return Error{what + ": the extension is not an object"};
    }
    const std::uint64_t count = number(ext, "count"), stride = number(ext, "byteStride");
    const std::uint64_t off = number(ext, "byteOffset"), len = number(ext, "byteLength");
    auto src = buffers.of(number(ext, "buffer", UINT64_MAX), what);
    if (!src) {
        return Error{src.error()};
    }
    if (off > src->size() || len > src->size() - off) {
        return Error{what + ": bytes " + std::to_string(off) + "+" + std::to_string(len) +
                     " are outside its source buffer's " + std::to_string(src->size())};
    }
    std::uint64_t size = 0;
    const std::uint64_t target = number(v, "buffer", UINT64_MAX), at = number(v, "byteOffset");
    if (mul_overflows(count, stride, &size) || size > budgets.decoded_bytes ||
        size > number(v, "byteLength")) {
        return Error{what + ": " + std::to_string(count) + " x " + std::to_string(stride) +
                     " decoded bytes do not fit the view's byteLength (or the budget)"};
    }
    if (!doc_buffers.is_array() || target >= doc_buffers.size() ||
        !doc_buffers[target].is_object() || doc_buffers[target].contains("uri") ||
        (glb && target == 0)) {
        return Error{what + ": its target buffer " + std::to_string(target) +
                     " is not a fallback buffer without data"};
    }
    const std::uint64_t capacity = number(doc_buffers[target], "byteLength");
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

// A .glb of `doc` and the BIN chunk `bin` (each chunk padded to 4 bytes), or `doc`'s text.
std::vector<std::uint8_t> assemble(const json& doc, std::span<const std::uint8_t> bin, bool glb) {
    std::string text = doc.dump();
    if (!glb) {
        return {text.begin(), text.end()};
    }
    text.append((4 - text.size() % 4) % 4, ' ');
    std::vector<std::uint8_t> out;
    const std::size_t bin_chunk = bin.empty() ? 0 : 8 + bin.size();
    out.insert(out.end(), {'g', 'l', 'T', 'F'});
    put_le32(out, 2);
    put_le32(out, std::uint32_t(12 + 8 + text.size() + bin_chunk));
    put_le32(out, std::uint32_t(text.size()));
    put_le32(out, 0x4E4F534Au);
    out.insert(out.end(), text.begin(), text.end());
    if (!bin.empty()) {
        put_le32(out, std::uint32_t(bin.size()));
        put_le32(out, 0x004E4942u);
        out.insert(out.end(), bin.begin(), bin.end());
    }
    return out;
}

bool uses_meshopt(const json& doc) {
    const auto it = doc.find("extensionsUsed");
    if (it == doc.end() || !it->is_array()) {
        return false;
    }
    for (const json& e : *it) {
        if (e.is_string() && e.get<std::string>() == kExt) {
            return true;
        }
    }
    return false;
}

}  // namespace

namespace {

Result<std::optional<std::vector<std::uint8_t>>> decode(std::span<const std::uint8_t> bytes,
                                                        bool glb, const std::string& name,
                                                        const GltfBudgets& budgets,
                                                        const BufferReader& read) {
    auto parts = split(bytes, glb, name);
    if (!parts || !uses_meshopt(parts->doc)) {
        return std::optional<std::vector<std::uint8_t>>{};  // the pre-pass says what is wrong
    }
    json& doc = parts->doc;
    json& views = doc["bufferViews"];
    const json buffers_json = doc.contains("buffers") ? doc["buffers"] : json::array();
    if (!views.is_array() || !buffers_json.is_array()) {
        return std::optional<std::vector<std::uint8_t>>{};  // the pre-pass says what is wrong
    }
    Buffers buffers(buffers_json, parts->bin, glb, read);
    Fallback fallback;
    for (std::size_t i = 0; i < views.size(); ++i) {
        json& v = views[i];
        if (!v.is_object() || !v.contains("extensions") || !v["extensions"].is_object() ||
            !v["extensions"].contains(kExt)) {
            continue;
        }
        if (Status st = decode_into(v, i, buffers, fallback, buffers_json, glb, budgets, name);
            !st) {
            return Error{st.error()};
        }
        v["extensions"].erase(kExt);
    }
    for (auto& [index, data] : fallback.buffers) {
        json& b = doc["buffers"][index];
        b["uri"] = "data:application/octet-stream;base64," +
                   OIIO::Strutil::base64_encode(
                       std::string_view(reinterpret_cast<const char*>(data.data()), data.size()));
        if (b.contains("extensions") && b["extensions"].is_object()) {
            b["extensions"].erase(kExt);
        }
    }
    if (doc.contains("extensionsRequired") && doc["extensionsRequired"].is_array()) {
        auto& req = doc["extensionsRequired"];
        req.erase(std::remove(req.begin(), req.end(), json(kExt)), req.end());
    }
    return std::optional<std::vector<std::uint8_t>>(assemble(doc, parts->bin, glb));
}

}  // namespace

Result<std::optional<std::vector<std::uint8_t>>> decode_meshopt(std::span<const std::uint8_t> bytes,
                                                                bool glb, const std::string& name,
                                                                const GltfBudgets& budgets,
                                                                const BufferReader& read) {
    try {  // nothing of a malformed file escapes as an exception
        return decode(bytes, glb, name, budgets, read);
    } catch (const std::bad_alloc&) {
        return Error{name + ": " + kExt + ": the decoded buffers do not fit in memory"};
    } catch (const std::exception& e) {
        return Error{name + ": " + kExt + ": " + e.what()};
    }
}

}  // namespace tangent::io
