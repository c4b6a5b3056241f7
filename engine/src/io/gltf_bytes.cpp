#include "gltf_bytes.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <optional>
#include <vector>

namespace tangent {

const std::vector<std::string>& supported_gltf_extensions() {
    static const std::vector<std::string> kExtensions = {"KHR_lights_punctual",
                                                         "KHR_materials_specular",
                                                         "KHR_materials_pbrSpecularGlossiness",
                                                         "KHR_materials_emissive_strength",
                                                         "KHR_texture_transform",
                                                         "KHR_mesh_quantization",
                                                         "EXT_meshopt_compression",
                                                         "KHR_draco_mesh_compression",
                                                         "MSFT_lod"};
    return kExtensions;
}

}  // namespace tangent

namespace tangent::io {

bool add_overflows(std::uint64_t a, std::uint64_t b, std::uint64_t* sum) {
    return __builtin_add_overflow(a, b, sum);
}

bool mul_overflows(std::uint64_t a, std::uint64_t b, std::uint64_t* product) {
    return __builtin_mul_overflow(a, b, product);
}

std::string bytes_text(std::uint64_t bytes) {
    const char* units[] = {"KiB", "MiB", "GiB", "TiB"};
    if (bytes < 1024) {
        return std::to_string(bytes) + " bytes";
    }
    double v = double(bytes) / 1024.0;
    int u = 0;
    while (v >= 1024.0 && u < 3) {
        v /= 1024.0;
        ++u;
    }
    char text[32];
    std::snprintf(text, sizeof text, v == double(std::uint64_t(v)) ? "%.0f %s" : "%.1f %s", v,
                  units[u]);
    return text;
}

bool implemented_extension(const std::string& name) {
    const auto& all = supported_gltf_extensions();
    return std::find(all.begin(), all.end(), name) != all.end();
}

std::string ignored_extension_loss(const std::string& name) {
    static const std::pair<const char*, const char*> kLoss[] = {
        {"KHR_materials_clearcoat", "the clear coat layer"},
        {"KHR_materials_transmission", "transmission (drawn opaque)"},
        {"KHR_materials_volume", "the volume's thickness and attenuation"},
        {"KHR_materials_ior", "the index of refraction (1.5 assumed)"},
        {"KHR_materials_sheen", "the sheen layer"},
        {"KHR_materials_iridescence", "iridescence"},
        {"KHR_materials_anisotropy", "anisotropy (drawn isotropic)"},
        {"KHR_materials_dispersion", "dispersion"},
        {"KHR_materials_unlit", "unlit shading (drawn lit)"},
        {"KHR_materials_variants", "the variants (the default materials drawn)"},
        {"KHR_texture_basisu", "its KTX2 textures (their fallbacks, where any, are read)"},
        {"EXT_texture_webp", "its WebP textures (their fallbacks, where any, are read)"},
        {"EXT_texture_avif", "its AVIF textures (their fallbacks, where any, are read)"},
        {"EXT_mesh_gpu_instancing", "its instances (each mesh drawn once, at its node)"},
        {"KHR_animation_pointer", "animations of anything but node transforms"},
        {"KHR_xmp_json_ld", "its metadata"},
        {"KHR_mesh_quantization", "nothing it needs (quantized attributes are read)"},
    };
    for (const auto& [ext, loss] : kLoss) {
        if (name == ext) {
            return loss;
        }
    }
    return "whatever it adds";
}

namespace {

using nlohmann::json;

Status check_required(const json& doc, const std::string& name) {
    auto it = doc.find("extensionsRequired");
    if (it == doc.end() || !it->is_array()) {
        return Ok{};
    }
    for (const json& e : *it) {
        if (e.is_string() && !implemented_extension(e.get<std::string>())) {
            return Error{name + ": requires the unsupported extension " + e.get<std::string>()};
        }
    }
    return Ok{};
}

std::uint32_t le32(const std::uint8_t* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
           std::uint32_t(p[3]) << 24;
}

// tinygltf's reading of an unsigned property: present and a non-negative integer, else nullopt
// (tinygltf then takes the default, or refuses the file where the property is required).
std::optional<std::uint64_t> unsigned_of(const json& o, const char* key) {
    auto it = o.find(key);
    if (it == o.end() || !it->is_number_unsigned()) {
        return std::nullopt;
    }
    return it->get<std::uint64_t>();
}

// tinygltf's reading of an index: any integer, cut to int as tinygltf cuts it; -1 when absent.
int index_of(const json& o, const char* key) {
    auto it = o.find(key);
    if (it == o.end() || !it->is_number_integer()) {
        return -1;
    }
    return it->get<int>();
}

// The array `key` of the document: empty where absent; an error where it is not an array of
// objects (tinygltf refuses such an element too, or skips the member).
Result<const json*> objects(const json& doc, const char* key, const std::string& name) {
    static const json empty = json::array();
    auto it = doc.find(key);
    if (it == doc.end() || !it->is_array()) {
        return &empty;
    }
    for (std::size_t i = 0; i < it->size(); ++i) {
        if (!(*it)[i].is_object()) {
            return Error{name + ": " + key + "[" + std::to_string(i) + "] is not a JSON object"};
        }
    }
    return &*it;
}

// How many bytes a data URI's base64 payload decodes to; nullopt where `uri` is not base64 data.
std::optional<std::uint64_t> data_uri_bytes(const std::string& uri) {
    if (uri.rfind("data:", 0) != 0) {
        return std::nullopt;
    }
    const std::size_t comma = uri.find(";base64,");
    if (comma == std::string::npos) {
        return std::nullopt;
    }
    std::uint64_t chars = uri.size() - (comma + 8);
    for (std::size_t k = uri.size(); k > comma + 8 && uri[k - 1] == '='; --k) {
        --chars;
    }
    return chars * 3 / 4;
}

// Every buffer against the bytes present; fills `lengths` with their declared byteLengths.
Status check_buffers(const json& buffers, bool glb, std::uint64_t bin_size, const std::string& name,
                     std::vector<std::uint64_t>& lengths) {
    for (std::size_t i = 0; i < buffers.size(); ++i) {
        const json& b = buffers[i];
        const std::string what = name + ": buffers[" + std::to_string(i) + "]";
        const auto length = unsigned_of(b, "byteLength");
        if (!length || *length == 0) {
            return Error{what + ": byteLength is missing or not a positive integer"};
        }
        lengths.push_back(*length);
        auto uri = b.find("uri");
        const bool has_uri =
            uri != b.end() && uri->is_string() && !uri->get_ref<const std::string&>().empty();
        // tinygltf copies the BIN chunk into every buffer without a uri: the spec allows one.
        if (!has_uri && glb && i > 0) {
            return Error{what + ": has no uri; in a .glb only buffers[0] is the BIN chunk"};
        }
        if (!has_uri && glb && *length > bin_size) {
            return Error{what + ": byteLength " + std::to_string(*length) + " is past the " +
                         (bin_size ? "BIN chunk's " + std::to_string(bin_size) + " bytes"
                                   : std::string("GLB, which has no BIN chunk"))};
        }
        if (has_uri) {
            if (const auto held = data_uri_bytes(uri->get_ref<const std::string&>());
                held && *held != *length) {
                return Error{what + ": its data URI holds " + std::to_string(*held) +
                             " bytes, not the byteLength " + std::to_string(*length)};
            }
        }
    }
    return Ok{};
}

// Every bufferView within its buffer's declared byteLength.
Status check_views(const json& views, const std::vector<std::uint64_t>& lengths,
                   const std::string& name) {
    for (std::size_t i = 0; i < views.size(); ++i) {
        const json& v = views[i];
        const std::string what = name + ": bufferViews[" + std::to_string(i) + "]";
        const int buffer = index_of(v, "buffer");
        if (buffer < 0 || std::size_t(buffer) >= lengths.size()) {
            return Error{what + ": buffer " + std::to_string(buffer) + " out of range (" +
                         std::to_string(lengths.size()) + " buffers)"};
        }
        const std::uint64_t offset = unsigned_of(v, "byteOffset").value_or(0);
        const auto length = unsigned_of(v, "byteLength");
        if (!length || *length == 0) {
            return Error{what + ": byteLength is missing or not a positive integer"};
        }
        std::uint64_t end = 0;
        if (add_overflows(offset, *length, &end) || end > lengths[std::size_t(buffer)]) {
            return Error{what + ": byteOffset " + std::to_string(offset) + " + byteLength " +
                         std::to_string(*length) + " is past buffers[" + std::to_string(buffer) +
                         "]'s byteLength " + std::to_string(lengths[std::size_t(buffer)])};
        }
    }
    return Ok{};
}

// Calls fn(i, element) for each object in the array o[key] (nothing where it is absent or not an
// array: tinygltf refuses or skips such members itself).
template <class F>
void each(const json& o, const char* key, F&& fn) {
    auto it = o.find(key);
    if (it == o.end() || !it->is_array()) {
        return;
    }
    for (std::size_t i = 0; i < it->size(); ++i) {
        if ((*it)[i].is_object()) {
            fn(i, (*it)[i]);
        }
    }
}

std::uint64_t components_of(const std::string& type) {
    static const std::pair<const char*, std::uint64_t> kTypes[] = {
        {"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4},
        {"MAT2", 4},   {"MAT3", 9}, {"MAT4", 16}};
    for (const auto& [name, n] : kTypes) {
        if (type == name) {
            return n;
        }
    }
    return 0;
}

// The budgets that the JSON's own counts can be held to, counted before tinygltf allocates
// anything: nodes, skin joints, morph-target elements, animation samples, and the decoded bytes of
// every accessor use.
class BudgetCounter {
  public:
    BudgetCounter(const json& doc, const GltfBudgets& budgets, const std::string& name)
        : doc_(doc), budgets_(budgets), name_(name) {
        auto it = doc.find("accessors");
        if (it != doc.end() && it->is_array()) {
            accessors_ = &*it;
        }
    }

    Status count() {
        auto nodes = doc_.find("nodes");
        if (nodes != doc_.end() && nodes->is_array() && nodes->size() > budgets_.nodes) {
            return over("nodes", nodes->size(), budgets_.nodes, "nodes", "GltfBudgets::nodes");
        }
        each(doc_, "skins", [&](std::size_t i, const json& s) { skin(i, s); });
        each(doc_, "meshes", [&](std::size_t i, const json& m) {
            each(m, "primitives", [&](std::size_t p, const json& prim) { primitive(i, p, prim); });
        });
        each(doc_, "animations", [&](std::size_t i, const json& a) { animation(i, a); });
        return status_;
    }
    std::uint64_t accessor_bytes() const { return bytes_; }
    // The buffers tinygltf allocates, each its byteLength, counted first.
    Status buffers(const std::vector<std::uint64_t>& lengths) {
        for (std::size_t i = 0; i < lengths.size(); ++i) {
            add(bytes_, lengths[i], budgets_.decoded_bytes, "buffers[" + std::to_string(i) + "]",
                "decoded bytes", "GltfBudgets::decoded_bytes");
        }
        return status_;
    }

  private:
    void skin(std::size_t i, const json& s) {
        const std::string what = "skins[" + std::to_string(i) + "]";
        auto joints = s.find("joints");
        if (joints != s.end() && joints->is_array()) {
            add(joints_, joints->size(), budgets_.skin_joints, what + "'s joints", "skin joints",
                "GltfBudgets::skin_joints");
        }
        use(index_of(s, "inverseBindMatrices"), what + " inverseBindMatrices");
    }

    void primitive(std::size_t m, std::size_t p, const json& prim) {
        const std::string what =
            "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) + "]";
        each_attribute(prim, [&](const std::string& attr, int a) { use(a, what + " " + attr); });
        use(index_of(prim, "indices"), what + " indices");
        each(prim, "targets", [&](std::size_t t, const json& target) {
            const std::string tw = what + ".targets[" + std::to_string(t) + "]";
            for (auto it = target.begin(); it != target.end(); ++it) {
                const int a = it->is_number_integer() ? it->get<int>() : -1;
                add(morph_, count(a), budgets_.morph_target_elements, tw + " " + it.key(),
                    "morph-target elements", "GltfBudgets::morph_target_elements");
                use(a, tw + " " + it.key());
            }
        });
    }

    template <class F>
    void each_attribute(const json& prim, F&& fn) {
        auto attrs = prim.find("attributes");
        if (attrs == prim.end() || !attrs->is_object()) {
            return;
        }
        for (auto it = attrs->begin(); it != attrs->end(); ++it) {
            fn(it.key(), it->is_number_integer() ? it->get<int>() : -1);
        }
    }

    // Each channel reads its sampler's input and output (two channels naming one sampler read
    // them twice), so the counts go by channel.
    void animation(std::size_t i, const json& a) {
        auto samplers = a.find("samplers");
        each(a, "channels", [&](std::size_t c, const json& channel) {
            const int s = index_of(channel, "sampler");
            if (samplers == a.end() || !samplers->is_array() || s < 0 ||
                std::size_t(s) >= samplers->size() || !(*samplers)[std::size_t(s)].is_object()) {
                return;  // the importer names a bad sampler reference
            }
            const json& sampler = (*samplers)[std::size_t(s)];
            const std::string what =
                "animations[" + std::to_string(i) + "].channels[" + std::to_string(c) + "]";
            for (const char* key : {"input", "output"}) {
                const int acc = index_of(sampler, key);
                add(samples_, count(acc), budgets_.animation_samples, what + " " + key,
                    "animation samples", "GltfBudgets::animation_samples");
                use(acc, what + " " + key);
            }
        });
    }

    const json* accessor(int a) const {
        if (!accessors_ || a < 0 || std::size_t(a) >= accessors_->size() ||
            !(*accessors_)[std::size_t(a)].is_object()) {
            return nullptr;
        }
        return &(*accessors_)[std::size_t(a)];
    }
    std::uint64_t count(int a) const {
        const json* acc = accessor(a);
        return acc ? unsigned_of(*acc, "count").value_or(0) : 0;
    }

    // Accessor `a` read once more: count x components x 4 bytes against the decoded budget.
    void use(int a, const std::string& what) {
        const json* acc = accessor(a);
        if (!acc) {
            return;  // out of range: the reader that uses it says so
        }
        auto type = acc->find("type");
        const std::uint64_t comps =
            type != acc->end() && type->is_string() ? components_of(type->get<std::string>()) : 0;
        std::uint64_t bytes = 0;
        if (mul_overflows(count(a), comps * 4, &bytes)) {
            bytes = UINT64_MAX;
        }
        add(bytes_, bytes, budgets_.decoded_bytes, what + " (accessor " + std::to_string(a) + ")",
            "decoded bytes", "GltfBudgets::decoded_bytes");
    }

    // total += n, or the first error naming `what` where the total passes `budget`.
    void add(std::uint64_t& total, std::uint64_t n, std::uint64_t budget, const std::string& what,
             const char* kind, const char* field) {
        if (!status_) {
            return;
        }
        if (add_overflows(total, n, &total)) {
            total = UINT64_MAX;
        }
        if (total > budget) {
            status_ = over(what, total, budget, kind, field);
        }
    }

    Error over(const std::string& what, std::uint64_t total, std::uint64_t budget, const char* kind,
               const char* field) const {
        const bool in_bytes = std::strcmp(kind, "decoded bytes") == 0;
        return Error{name_ + ": " + what + " brings the file's " + kind + " to " +
                     (in_bytes ? bytes_text(total) : std::to_string(total)) +
                     ", over the budget of " +
                     (in_bytes ? bytes_text(budget) : std::to_string(budget)) + " (" + field + ")"};
    }

    const json& doc_;
    const GltfBudgets& budgets_;
    const std::string& name_;
    const json* accessors_ = nullptr;
    std::uint64_t bytes_ = 0, joints_ = 0, morph_ = 0, samples_ = 0;
    Status status_ = Ok{};
};

}  // namespace

Status check_glb(std::span<const std::uint8_t> b, const std::string& name,
                 std::span<const std::uint8_t>* json_text, std::uint64_t* bin_size) {
    auto bad = [&](const std::string& what) {
        return Error{name + ": Invalid glTF binary: " + what};
    };
    if (b.size() < 20) {
        return bad(std::to_string(b.size()) + " bytes, too short for a GLB header");
    }
    if (std::memcmp(b.data(), "glTF", 4) != 0) {
        return bad("no 'glTF' magic");
    }
    const std::uint64_t length = le32(&b[8]), chunk0 = le32(&b[12]);
    const std::uint64_t json_end = 20 + chunk0;
    if (length > b.size()) {
        return bad("the header's length " + std::to_string(length) + " is past the file's " +
                   std::to_string(b.size()) + " bytes");
    }
    if (chunk0 < 1 || json_end > length || le32(&b[16]) != 0x4E4F534Au) {
        return bad("no JSON chunk within the header's length " + std::to_string(length));
    }
    *json_text = b.subspan(20, chunk0);
    *bin_size = 0;
    if (json_end == length) {
        return Ok{};
    }
    if (json_end + 12 > length) {
        return bad("the bytes after the JSON chunk are too few for a BIN chunk");
    }
    const std::uint64_t chunk1 = le32(&b[json_end]);
    if (chunk1 < 4 || chunk1 % 4 != 0 || le32(&b[json_end + 4]) != 0x004E4942u) {
        return bad("the second chunk is not a BIN chunk of a multiple of 4 bytes");
    }
    if (json_end + 8 + chunk1 > length) {
        return bad("the BIN chunk's " + std::to_string(chunk1) + " bytes end at byte " +
                   std::to_string(json_end + 8 + chunk1) + ", past the header's length " +
                   std::to_string(length));
    }
    *bin_size = chunk1;
    return Ok{};
}

Result<GltfBytes> check_gltf_bytes(std::span<const std::uint8_t> bytes, bool glb,
                                   const std::string& name, const GltfBudgets& budgets,
                                   bool required_extensions) {
    GltfBytes out;
    out.glb = glb;
    std::span<const std::uint8_t> text = bytes;
    if (glb) {
        if (auto st = check_glb(bytes, name, &text, &out.bin_size); !st) {
            return Error{st.error()};
        }
    }
    if (text.empty()) {
        return Error{name + ": File is empty"};
    }
    json doc;
    int depth = 0;  // tinygltf reads extras and extensions recursively: deep nesting is refused
    try {
        doc = json::parse(text.begin(), text.end(), [&](int d, json::parse_event_t, json&) {
            depth = std::max(depth, d);
            return true;
        });
    } catch (const json::exception& e) {
        return Error{name + ": " + e.what()};
    }
    if (depth > kMaxJsonDepth) {
        return Error{name + ": the JSON nests " + std::to_string(depth) + " deep, more than " +
                     std::to_string(kMaxJsonDepth)};
    }
    if (!doc.is_object()) {
        return out;  // tinygltf refuses it, and reads nothing
    }
    if (auto st = required_extensions ? check_required(doc, name) : Status(Ok{}); !st) {
        return Error{st.error()};
    }
    auto buffers = objects(doc, "buffers", name);
    auto views = objects(doc, "bufferViews", name);
    if (!buffers || !views) {
        return Error{!buffers ? buffers.error() : views.error()};
    }
    std::vector<std::uint64_t> lengths;
    if (auto st = check_buffers(**buffers, glb, out.bin_size, name, lengths); !st) {
        return Error{st.error()};
    }
    if (auto st = check_views(**views, lengths, name); !st) {
        return Error{st.error()};
    }
    BudgetCounter counter(doc, budgets, name);
    if (auto st = counter.buffers(lengths); !st) {
        return Error{st.error()};
    }
    if (auto st = counter.count(); !st) {
        return Error{st.error()};
    }
    out.accessor_bytes = counter.accessor_bytes();
    return out;
}

}  // namespace tangent::io
