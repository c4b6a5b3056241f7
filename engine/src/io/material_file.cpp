// Material files (tangent/material_file.hpp). nlohmann-json parses; a first SAX pass over a
// position-counting iterator records where each top-level key starts, so errors about a value can
// name the line and column of its key (nlohmann 3.11 keeps no positions in its DOM).
#include <tangent/material_file.hpp>
#include <tangent/pbr.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <system_error>
#include <type_traits>

namespace tangent {
namespace {

using json = nlohmann::json;

// A char iterator that publishes how far the parser has read.
struct CountingIterator {
    using iterator_category = std::forward_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = const char&;
    const char* p = nullptr;
    const char** read = nullptr;
    reference operator*() const { return *p; }
    CountingIterator& operator++() {
        ++p;
        *read = p;
        return *this;
    }
    CountingIterator operator++(int) {
        CountingIterator t = *this;
        ++*this;
        return t;
    }
    bool operator==(const CountingIterator& o) const { return p == o.p; }
};

struct Position {
    std::size_t line = 1;
    std::size_t column = 1;
};

Position position_of(std::string_view text, std::size_t offset) {
    Position pos;
    for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
        if (text[i] == '\n') {
            ++pos.line;
            pos.column = 1;
        } else {
            ++pos.column;
        }
    }
    return pos;
}

std::string at(std::string_view path, std::string_view text, std::size_t offset) {
    const Position p = position_of(text, offset);
    std::string s(path);
    s.append(":").append(std::to_string(p.line)).append(":").append(std::to_string(p.column));
    return s;
}

// Records the offset at which each top-level key starts and the first syntax error.
struct KeyPositions : nlohmann::json_sax<json> {
    std::string_view text;
    const char* begin = nullptr;
    const char* const* read = nullptr;
    int depth = 0;
    std::map<std::string, std::size_t> keys;
    std::string duplicate;
    std::size_t duplicate_at = 0;
    std::size_t error_at = 0;
    std::string error;

    std::size_t consumed() const { return std::size_t(*read - begin); }

    bool null() override { return true; }
    bool boolean(bool) override { return true; }
    bool number_integer(number_integer_t) override { return true; }
    bool number_unsigned(number_unsigned_t) override { return true; }
    bool number_float(number_float_t, const string_t&) override { return true; }
    bool string(string_t&) override { return true; }
    bool binary(binary_t&) override { return true; }
    bool start_object(std::size_t) override {
        ++depth;
        return true;
    }
    bool end_object() override {
        --depth;
        return true;
    }
    bool start_array(std::size_t) override {
        ++depth;
        return true;
    }
    bool end_array() override {
        --depth;
        return true;
    }
    bool key(string_t& k) override {
        if (depth != 1) {
            return true;
        }
        // The lexer stops just after the key's closing quote; walk back to its opening quote.
        std::size_t end = consumed();
        std::size_t start = end >= 2 ? end - 2 : 0;
        while (start > 0) {
            if (text[start] == '"') {
                std::size_t slashes = 0;
                while (start > slashes && text[start - 1 - slashes] == '\\') {
                    ++slashes;
                }
                if (slashes % 2 == 0) {
                    break;
                }
            }
            --start;
        }
        if (keys.count(k) != 0 && duplicate.empty()) {
            duplicate = k;
            duplicate_at = start;
        }
        keys[k] = start;
        return true;
    }
    bool parse_error(std::size_t position, const std::string& last_token,
                     const nlohmann::detail::exception& ex) override {
        // `position` counts the characters read, up to the end of the offending token; its start
        // is what a person looks for.
        error_at = position >= text.size()
                       ? text.size()  // unexpected end of input: the end is where it is
                       : (position >= last_token.size() ? position - last_token.size() : 0);
        std::string what = ex.what();
        // "[json.exception.parse_error.101] parse error at line 1, column 3: syntax error ..."
        if (const std::size_t c = what.find(": "); c != std::string::npos) {
            what = what.substr(c + 2);
        }
        error = what;
        return false;
    }
};

std::size_t first_token(std::string_view text) {
    std::size_t i = 0;
    while (i < text.size() &&
           (text[i] == ' ' || text[i] == '\t' || text[i] == '\n' || text[i] == '\r')) {
        ++i;
    }
    return i;
}

}  // namespace

namespace {

// The position of `v` among `names` where it is a string that is one of them.
std::optional<std::size_t> one_of(const nlohmann::json& v,
                                  std::initializer_list<const char*> names) {
    if (!v.is_string()) {
        return std::nullopt;
    }
    std::size_t k = 0;
    for (const char* n : names) {
        if (v.get<std::string>() == n) {
            return k;
        }
        ++k;
    }
    return std::nullopt;
}

// The keys whose value is a number in [0, 1], and where each goes; null for any other key.
std::optional<float>* unit_key(MaterialFile& f, const std::string& key) {
    const std::pair<const char*, std::optional<float> MaterialFile::*> keys[] = {
        {"occlusion_strength", &MaterialFile::occlusion_strength},
        {"metallic", &MaterialFile::metallic},
        {"roughness", &MaterialFile::roughness},
        {"alpha", &MaterialFile::alpha},
        {"alpha_cutoff", &MaterialFile::alpha_cutoff}};
    for (const auto& [name, member] : keys) {
        if (key == name) {
            return &(f.*member);
        }
    }
    return nullptr;
}

}  // namespace

Result<MaterialFile> parse_material_file(std::string_view text, std::string_view path) {
    KeyPositions sax;
    sax.text = text;
    const char* read = text.data();
    sax.begin = text.data();
    sax.read = &read;
    const CountingIterator first{text.data(), &read}, last{text.data() + text.size(), &read};
    if (!json::sax_parse(first, last, &sax)) {
        return Error{at(path, text, sax.error_at) + ": " + sax.error};
    }
    if (!sax.duplicate.empty()) {
        return Error{at(path, text, sax.duplicate_at) + ": key '" + sax.duplicate +
                     "' appears twice"};
    }
    const json j = json::parse(text.begin(), text.end());
    if (!j.is_object()) {
        return Error{at(path, text, first_token(text)) +
                     ": a material file is one JSON object ({ ... })"};
    }
    auto where = [&](const std::string& key) { return at(path, text, sax.keys[key]); };
    auto fail = [&](const std::string& key, const std::string& what) {
        return Error{where(key) + ": '" + key + "' " + what};
    };
    MaterialFile f;
    for (const auto& [key, v] : j.items()) {
        if (key == "tangent_material") {
            if (!v.is_number_integer() || v.get<long long>() != kMaterialFileVersion) {
                return fail(key, "must be " + std::to_string(kMaterialFileVersion) +
                                     " (the only material file version)");
            }
        } else if (key == "name") {
            if (!v.is_string()) {
                return fail(key, "must be a string");
            }
            f.name = v.get<std::string>();
        } else if (key == "diffuse" || key == "specular" || key == "emissive") {
            if (!v.is_array() || v.size() != 3) {
                return fail(key, "must be an array of 3 numbers [r, g, b]");
            }
            glm::vec3 c(0.0f);
            for (int i = 0; i < 3; ++i) {
                const json& e = v[std::size_t(i)];
                if (!e.is_number() || !std::isfinite(e.get<double>()) || e.get<double>() < 0.0 ||
                    e.get<double>() > 1e4) {
                    return fail(key, "component " + std::to_string(i) +
                                         " must be a finite number in [0, 10000]");
                }
                c[i] = e.get<float>();
            }
            (key == "diffuse" ? f.diffuse : key == "specular" ? f.specular : f.emissive) = c;
        } else if (std::optional<float>* unit = unit_key(f, key)) {
            if (!v.is_number() || !(v.get<double>() >= 0.0 && v.get<double>() <= 1.0)) {
                return fail(key, "must be a number in [0, 1]");
            }
            *unit = v.get<float>();
        } else if (key == "alpha_mode" || key == "color_encoding") {
            // Each name's position is its enumerator's value.
            const bool mode = key == "alpha_mode";
            const auto k =
                mode ? one_of(v, {"opaque", "mask", "blend"}) : one_of(v, {"linear", "srgb"});
            if (!k) {
                return fail(key, mode ? "must be one of opaque, mask, blend"
                                      : "must be one of linear, srgb");
            }
            if (mode) {
                f.alpha_mode = AlphaMode(*k);
            } else {
                f.color_encoding = ColorEncoding(*k);
            }
        } else if (key == "shininess" || key == "normal_scale") {
            if (!v.is_number() || !std::isfinite(v.get<double>()) ||
                std::abs(v.get<double>()) > 1e30) {
                return fail(key, "must be a finite number");
            }
            const float x = v.get<float>();
            if (key == "shininess") {
                if (x < 0.0f) {
                    return fail(key, "must not be negative");
                }
                f.shininess = x;
            } else {
                f.normal_scale = x;
            }
        } else if (key == "diffuse_texture" || key == "normal_map") {
            if (!v.is_string()) {
                return fail(key, "must be a path string (\"\" for none)");
            }
            (key == "diffuse_texture" ? f.diffuse_texture : f.normal_map) = v.get<std::string>();
        } else if (key == "double_sided" || key == "diffuse_pass" || key == "specular_pass") {
            if (!v.is_boolean()) {
                return fail(key, "must be true or false");
            }
            (key == "double_sided"   ? f.double_sided
             : key == "diffuse_pass" ? f.diffuse_pass
                                     : f.specular_pass) = v.get<bool>();
        } else if (key == "technique") {
            if (!v.is_string()) {
                return fail(key, "must be one of auto, perpixel, dot3, gouraud");
            }
            auto t = parse_technique(v.get<std::string>(), "technique");
            if (!t) {
                return Error{where(key) + ": " + t.error()};
            }
            f.has_technique = true;
            f.technique = *t;
        } else {
            return fail(key,
                        "is not a material file key (known: tangent_material, name, diffuse, "
                        "diffuse_texture, specular, shininess, normal_map, normal_scale, "
                        "double_sided, diffuse_pass, specular_pass, technique, emissive, "
                        "occlusion_strength, metallic, roughness, alpha_mode, alpha, "
                        "alpha_cutoff, color_encoding)");
        }
    }
    return f;
}

Result<MaterialFile> read_material_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        return Error{path + ": cannot open material file"};
    }
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad()) {
        return Error{path + ": read error"};
    }
    return parse_material_file(s.str(), path);
}

// The double nearest the float's shortest decimal form: 0.85f is written "0.85", not
// "0.8500000238418579" (nlohmann prints doubles shortest-round-trip).
static double tidy(float x) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    return std::strtod(std::string(buf, r.ptr).c_str(), nullptr);
}

std::string material_file_json(const MaterialFile& f) {
    // nlohmann's ordered_json keeps the documented key order.
    nlohmann::ordered_json j;
    j["tangent_material"] = kMaterialFileVersion;
    j["name"] = f.name;
    // Each present key, colours as [r, g, b], floats in their shortest form.
    auto put = [&j](const char* key, const auto& value) {
        if (!value) {
            return;
        }
        using T = std::decay_t<decltype(*value)>;
        if constexpr (std::is_same_v<T, glm::vec3>) {
            j[key] =
                nlohmann::ordered_json::array({tidy(value->x), tidy(value->y), tidy(value->z)});
        } else if constexpr (std::is_same_v<T, float>) {
            j[key] = tidy(*value);
        } else {
            j[key] = *value;
        }
    };
    put("diffuse", f.diffuse);
    put("diffuse_texture", f.diffuse_texture);
    put("specular", f.specular);
    put("shininess", f.shininess);
    put("normal_map", f.normal_map);
    put("normal_scale", f.normal_scale);
    put("double_sided", f.double_sided);
    put("diffuse_pass", f.diffuse_pass);
    put("specular_pass", f.specular_pass);
    if (f.has_technique) {
        j["technique"] = f.technique ? std::string(tier_name(*f.technique)) : "auto";
    }
    put("emissive", f.emissive);
    put("occlusion_strength", f.occlusion_strength);
    put("metallic", f.metallic);
    put("roughness", f.roughness);
    if (f.alpha_mode) {
        j["alpha_mode"] = *f.alpha_mode == AlphaMode::Mask    ? "mask"
                          : *f.alpha_mode == AlphaMode::Blend ? "blend"
                                                              : "opaque";
    }
    put("alpha", f.alpha);
    put("alpha_cutoff", f.alpha_cutoff);
    if (f.color_encoding) {
        j["color_encoding"] = *f.color_encoding == ColorEncoding::Srgb ? "srgb" : "linear";
    }
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

Status write_material_file(const MaterialFile& file, const std::string& path) {
    const std::filesystem::path target(path);
    std::error_code ec;
    if (target.has_parent_path()) {
        std::filesystem::create_directories(target.parent_path(), ec);
        if (ec) {
            return Error{path + ": cannot create directory: " + ec.message()};
        }
    }
    const std::filesystem::path tmp = target.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << material_file_json(file);
        out.flush();
        if (!out) {
            return Error{path + ": cannot write material file"};
        }
    }
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        return Error{path + ": cannot replace material file"};
    }
    return Ok{};
}

namespace {

// "metallic" / "roughness": the glTF inputs, resolved again (kd, ks and m from them) before the
// file's "diffuse" and "specular", which then multiply the result. `resolve`: resolve again anyway
// (a new alpha mode).
void apply_metal_rough(const MaterialFile& f, MaterialDesc& m, std::vector<std::string>& warnings,
                       bool resolve) {
    if (!f.metallic && !f.roughness && !(resolve && m.pbr)) {
        return;
    }
    if (!m.pbr) {
        warnings.push_back("material '" + m.name +
                           "': metallic / roughness ignored (not a glTF metal/rough material)");
        return;
    }
    m.pbr->metallic = f.metallic.value_or(m.pbr->metallic);
    m.pbr->roughness = f.roughness.value_or(m.pbr->roughness);
    const glm::vec3 diffuse = m.diffuse, specular = m.specular;
    resolve_pbr(m);
    m.diffuse = f.diffuse ? diffuse : m.diffuse;
    m.specular = f.specular ? specular : m.specular;
}

}  // namespace

MaterialDesc apply_material_file(const MaterialDesc& base, const MaterialFile& f,
                                 const std::filesystem::path& dir,
                                 std::vector<std::string>& warnings) {
    MaterialDesc m = base;
    m.diffuse = f.diffuse.value_or(m.diffuse);
    m.specular = f.specular.value_or(m.specular);
    m.shininess = f.shininess.value_or(m.shininess);
    m.normal_scale = f.normal_scale.value_or(m.normal_scale);
    m.double_sided = f.double_sided.value_or(m.double_sided);
    m.diffuse_enabled = f.diffuse_pass.value_or(m.diffuse_enabled);
    m.specular_enabled = f.specular_pass.value_or(m.specular_enabled);
    m.emissive = f.emissive.value_or(m.emissive);
    m.occlusion_strength = f.occlusion_strength.value_or(m.occlusion_strength);
    m.alpha = f.alpha.value_or(m.alpha);
    m.alpha_cutoff = f.alpha_cutoff.value_or(m.alpha_cutoff);
    // kd keeps the base texture's alpha only for MASK and BLEND: a new mode resolves again.
    // ... as does a new encoding (kd and ks are stored in it).
    const bool new_mode = (f.alpha_mode && *f.alpha_mode != m.alpha_mode) ||
                          (f.color_encoding && *f.color_encoding != m.color_encoding);
    m.alpha_mode = f.alpha_mode.value_or(m.alpha_mode);
    m.color_encoding = f.color_encoding.value_or(m.color_encoding);
    apply_metal_rough(f, m, warnings, new_mode);
    auto texture = [&](const std::optional<std::string>& rel, bool normal, MapImage& slot) {
        if (!rel) {
            return;
        }
        if (rel->empty()) {
            slot = nullptr;
            return;
        }
        const std::filesystem::path p =
            std::filesystem::path(*rel).is_absolute() ? std::filesystem::path(*rel) : dir / *rel;
        auto img = load_map_image(p.string());  // its bytes kept: released once uploaded
        if (!img) {
            warnings.push_back(img.error() + (normal ? "; using a flat normal map"
                                                     : "; using the missing-texture checker"));
            slot = normal ? flat_normal_map() : missing_texture_checker();
            return;
        }
        slot = std::move(img).value();
    };
    texture(f.diffuse_texture, false, m.diffuse_texture);
    texture(f.normal_map, true, m.normal_map);
    return m;
}

std::string material_file_stem(std::string_view name) {
    std::string s;
    for (char c : name) {
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '-' || c == '_';
        const char out = ok ? c : '_';
        if (out == '_' && !s.empty() && s.back() == '_') {
            continue;
        }
        s.push_back(out);
    }
    while (!s.empty() && s.back() == '_') {
        s.pop_back();
    }
    while (!s.empty() && s.front() == '_') {
        s.erase(s.begin());
    }
    return s.empty() ? std::string("material") : s;
}

// ---- the watcher ----

void MaterialWatcher::remove(std::size_t index) {
    if (index < bindings_.size()) {
        bindings_.erase(bindings_.begin() + std::ptrdiff_t(index));
    }
}

std::size_t MaterialWatcher::add(std::string path, MaterialDesc base) {
    MaterialBinding b;
    b.path = std::move(path);
    b.desc = base;
    b.base = std::move(base);
    bindings_.push_back(std::move(b));
    MaterialBinding& added = bindings_.back();
    std::error_code ec;
    if (std::filesystem::is_regular_file(added.path, ec)) {
        added.exists = true;
        added.mtime = std::filesystem::last_write_time(added.path, ec);
        added.size = std::filesystem::file_size(added.path, ec);
        (void)load(added);
    }
    return bindings_.size() - 1;
}

bool MaterialWatcher::load(MaterialBinding& b) {
    auto f = read_material_file(b.path);
    if (!f) {
        b.error = f.error();
        ++failed_;
        return false;
    }
    b.error.clear();
    b.warnings.clear();
    const std::filesystem::path dir = std::filesystem::path(b.path).parent_path();
    b.desc = apply_material_file(b.base, *f, dir, b.warnings);
    b.technique = f->has_technique ? f->technique : std::nullopt;
    b.diffuse_texture = f->diffuse_texture.value_or(std::string());
    b.normal_map = f->normal_map.value_or(std::string());
    b.from_file = true;
    ++reloads_;
    return true;
}

std::vector<std::size_t> MaterialWatcher::poll(bool force) {
    std::vector<std::size_t> changed;
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last_poll_ < interval) {
        return changed;
    }
    last_poll_ = now;
    for (std::size_t i = 0; i < bindings_.size(); ++i) {
        MaterialBinding& b = bindings_[i];
        std::error_code ec;
        const bool exists = std::filesystem::is_regular_file(b.path, ec);
        if (!exists) {
            b.exists = false;  // a deleted file leaves the material as it is
            continue;
        }
        const auto mtime = std::filesystem::last_write_time(b.path, ec);
        const auto size = std::filesystem::file_size(b.path, ec);
        if (ec || (b.exists && mtime == b.mtime && size == b.size)) {
            continue;
        }
        b.exists = true;
        b.mtime = mtime;
        b.size = size;
        if (load(b)) {
            changed.push_back(i);
        }
    }
    return changed;
}

void MaterialWatcher::set_texture_path(std::size_t index, bool normal_map,
                                       const std::string& path) {
    MaterialBinding& b = bindings_.at(index);
    std::filesystem::path p(path);
    const std::filesystem::path dir = std::filesystem::path(b.path).parent_path();
    if (p.is_absolute() && !dir.empty()) {
        std::error_code ec;
        const std::filesystem::path rel = std::filesystem::relative(p, dir, ec);
        if (!ec && !rel.empty() && rel.begin()->string() != "..") {
            p = rel;
        }
    }
    (normal_map ? b.normal_map : b.diffuse_texture) = p.string();
}

Status MaterialWatcher::save(std::size_t index, const MaterialDesc& desc,
                             std::optional<Tier> technique) {
    MaterialBinding& b = bindings_.at(index);
    MaterialFile f;
    f.name = desc.name;
    f.diffuse = desc.diffuse;
    f.specular = desc.specular;
    f.shininess = desc.shininess;
    f.normal_scale = desc.normal_scale;
    f.double_sided = desc.double_sided;
    f.diffuse_pass = desc.diffuse_enabled;
    f.specular_pass = desc.specular_enabled;
    f.has_technique = true;
    f.technique = technique;
    f.emissive = desc.emissive;
    f.occlusion_strength = desc.occlusion_strength;
    f.alpha_mode = desc.alpha_mode;
    f.alpha = desc.alpha;
    f.alpha_cutoff = desc.alpha_cutoff;
    f.color_encoding = desc.color_encoding;
    if (desc.pbr) {  // kd, ks and m are resolved from these: they are what is saved
        f.metallic = desc.pbr->metallic;
        f.roughness = desc.pbr->roughness;
        f.diffuse = f.specular = std::nullopt;
        f.shininess = std::nullopt;
    }
    // A texture is written as a path when one is known, as "" when the material has none, and
    // left out (the scene's own, e.g. embedded in a glb) otherwise.
    auto texture = [](const MapImage& now, const MapImage& base,
                      const std::string& known) -> std::optional<std::string> {
        if (!now) {
            return base ? std::optional<std::string>("") : std::nullopt;
        }
        if (!known.empty()) {
            return known;
        }
        return std::nullopt;
    };
    f.diffuse_texture = texture(desc.diffuse_texture, b.base.diffuse_texture, b.diffuse_texture);
    f.normal_map = texture(desc.normal_map, b.base.normal_map, b.normal_map);
    if (auto s = write_material_file(f, b.path); !s) {
        return s;
    }
    std::error_code ec;
    b.exists = true;
    b.mtime = std::filesystem::last_write_time(b.path, ec);
    b.size = std::filesystem::file_size(b.path, ec);
    b.desc = desc;
    b.technique = technique;
    b.error.clear();
    b.from_file = true;
    return Ok{};
}

}  // namespace tangent
