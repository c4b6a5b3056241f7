#include "gltf_json_pass.hpp"

#include "gltf_bytes.hpp"

#include <OpenImageIO/strutil.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <string_view>

namespace tangent::io {
namespace {

void put_le32(std::vector<std::uint8_t>& out, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) {
        out.push_back(std::uint8_t(v >> (8 * k)));
    }
}

// The file split into its JSON and (a .glb's) BIN chunk, the container checked as
// check_gltf_bytes checks it; a document deeper than kMaxJsonDepth is left to it (which refuses
// it) before anything here recurses through it.
struct Parts {
    json doc;
    std::span<const std::uint8_t> bin;
};
Result<Parts> split(std::span<const std::uint8_t> b, bool glb, const std::string& name) {
    std::span<const std::uint8_t> text = b;
    Parts p;
    if (glb) {
        std::uint64_t bin_size = 0;
        if (Status st = check_glb(b, name, &text, &bin_size); !st) {
            return Error{st.error()};
        }
        p.bin = b.subspan(20 + text.size() + 8 * (bin_size > 0), std::size_t(bin_size));
    }
    int depth = 0;
    p.doc = json::parse(
        text.begin(), text.end(),
        [&](int d, json::parse_event_t, json&) {
            depth = std::max(depth, d);
            return depth <= kMaxJsonDepth;
        },
        false);
    if (depth > kMaxJsonDepth || p.doc.is_discarded() || !p.doc.is_object()) {
        return Error{name + ": not a readable glTF file (its JSON does not parse)"};
    }
    return p;
}

// A .glb of `doc` and the BIN chunk `bin` (each chunk padded to 4 bytes), or `doc`'s text.
std::vector<std::uint8_t> assemble(const json& doc, std::span<const std::uint8_t> bin, bool glb) {
    std::string text = doc.dump();
    if (text.size() + bin.size() > std::size_t(UINT32_MAX) - 64) {
        throw std::length_error("the decoded file passes 4 GiB");  // decode_compressed says it
    }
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

bool uses(const json& doc, const char* ext) {
    const auto it = doc.find("extensionsUsed");
    if (it == doc.end() || !it->is_array()) {
        return false;
    }
    return std::any_of(it->begin(), it->end(),
                       [&](const json& e) { return e.is_string() && e.get<std::string>() == ext; });
}

void drop_required(json& doc, const char* ext) {
    if (doc.contains("extensionsRequired") && doc["extensionsRequired"].is_array()) {
        auto& req = doc["extensionsRequired"];
        req.erase(std::remove(req.begin(), req.end(), json(ext)), req.end());
    }
}

Result<std::optional<std::vector<std::uint8_t>>> decode(std::span<const std::uint8_t> bytes,
                                                        bool glb, const std::string& name,
                                                        const GltfBudgets& budgets,
                                                        const BufferReader& read) {
    auto parts = split(bytes, glb, name);
    constexpr const char* kMeshopt = "EXT_meshopt_compression";
    constexpr const char* kDraco = "KHR_draco_mesh_compression";
    if (!parts || !(uses(parts->doc, kMeshopt) || uses(parts->doc, kDraco))) {
        return std::optional<std::vector<std::uint8_t>>{};  // the pre-pass says what is wrong
    }
    json& doc = parts->doc;
    const json buffers_json = doc.contains("buffers") ? doc["buffers"] : json::array();
    if (!buffers_json.is_array()) {
        return std::optional<std::vector<std::uint8_t>>{};
    }
    GltfBuffers buffers(buffers_json, parts->bin, glb, read);
    if (uses(doc, kMeshopt)) {
        if (Status st = decode_meshopt_views(doc, buffers, budgets, name); !st) {
            return Error{st.error()};
        }
        drop_required(doc, kMeshopt);
    }
    if (uses(doc, kDraco)) {
        if (Status st = decode_draco_primitives(doc, buffers, budgets, name); !st) {
            return Error{st.error()};
        }
        drop_required(doc, kDraco);
    }
    return std::optional<std::vector<std::uint8_t>>(assemble(doc, parts->bin, glb));
}

}  // namespace

std::uint64_t json_unsigned(const json& o, const char* key, std::uint64_t fallback) {
    if (!o.is_object()) {
        return fallback;
    }
    const auto it = o.find(key);
    return it != o.end() && it->is_number_unsigned() ? it->get<std::uint64_t>() : fallback;
}

std::string json_string(const json& o, const char* key, const std::string& fallback) {
    if (!o.is_object()) {
        return fallback;
    }
    const auto it = o.find(key);
    return it != o.end() && it->is_string() ? it->get<std::string>() : fallback;
}

std::string data_uri(std::span<const std::uint8_t> bytes) {
    return "data:application/octet-stream;base64," +
           OIIO::Strutil::base64_encode(
               std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

Result<std::span<const std::uint8_t>> GltfBuffers::of(std::uint64_t index,
                                                      const std::string& what) {
    if (!buffers_.is_array() || index >= buffers_.size()) {
        return Error{what + ": buffer " + std::to_string(index) + " out of range"};
    }
    if (auto it = held_.find(index); it != held_.end()) {
        return std::span<const std::uint8_t>(it->second);
    }
    const std::string uri = json_string(buffers_[index], "uri");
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

Result<std::optional<std::vector<std::uint8_t>>> decode_compressed(
    std::span<const std::uint8_t> bytes, bool glb, const std::string& name,
    const GltfBudgets& budgets, const BufferReader& read) {
    try {
        return decode(bytes, glb, name, budgets, read);
    } catch (const std::bad_alloc&) {
        return Error{name + ": the decoded buffers do not fit in memory"};
    } catch (const std::exception& e) {
        return Error{name + ": while decoding its compressed data: " + e.what()};
    }
}

}  // namespace tangent::io
