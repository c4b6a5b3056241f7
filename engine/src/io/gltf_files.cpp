#include "gltf_files.hpp"

#include <cctype>
#include <system_error>

namespace tangent {

namespace fs = std::filesystem;

namespace {

unsigned char uchar(char c) {
    return static_cast<unsigned char>(c);
}

fs::path canonical_or_empty(const fs::path& p) {
    std::error_code ec;
    fs::path c = fs::weakly_canonical(p, ec);
    return ec ? fs::path() : c;
}

bool inside(const fs::path& p, const GltfFiles& files) {
    if (p.empty()) {
        return false;
    }
    for (const fs::path& root : files.roots) {
        const fs::path rel = p.lexically_relative(root);
        if (!rel.empty() && *rel.begin() != "..") {
            return true;
        }
    }
    return false;
}

// The resolved path when it may be read; else empty, and an existing file refused is recorded.
// tinygltf looks a URI up against the asset's folder and then against the working directory
// ("./uri"): that second look-up is never ours to allow, and a miss there is just a missing file.
fs::path allowed(const std::string& abs, void* user) {
    auto& files = *static_cast<GltfFiles*>(user);
    const fs::path p = canonical_or_empty(abs);
    if (inside(p, files)) {
        return p;
    }
    std::error_code ec;
    if (!abs.starts_with("./") && fs::exists(p, ec)) {
        files.refused.push_back(p.string());
    }
    return {};
}

bool file_exists(const std::string& abs, void* user) {
    const fs::path p = allowed(abs, user);
    std::error_code ec;
    return !p.empty() && fs::is_regular_file(p, ec);
}

// No shell expansion (tinygltf's default runs wordexp: "~" and "$VAR" in a URI would expand).
std::string expand_nothing(const std::string& path, void*) {
    return path;
}

bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& abs,
                     void* user) {
    if (allowed(abs, user).empty()) {
        if (err) {
            *err += "refused: outside the asset's folder";
        }
        return false;
    }
    return tinygltf::ReadWholeFile(out, err, abs, nullptr);
}

std::string percent_decoded(const std::string& uri) {
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uchar(uri[i + 1])) &&
            std::isxdigit(uchar(uri[i + 2]))) {
            out.push_back(char(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
            i += 2;
        } else {
            out.push_back(uri[i]);
        }
    }
    return out;
}

// "file:", "http:", "C:" ...: RFC 3986 scheme characters, then a colon.
bool has_scheme(const std::string& uri) {
    std::size_t i = 0;
    while (i < uri.size() &&
           (std::isalnum(uchar(uri[i])) || uri[i] == '+' || uri[i] == '-' || uri[i] == '.')) {
        ++i;
    }
    return i > 0 && i < uri.size() && uri[i] == ':' && std::isalpha(uchar(uri[0]));
}

Status check_uri(const std::string& uri, const std::string& what, const std::string& path,
                 const GltfFiles& files) {
    if (uri.empty() || uri.starts_with("data:")) {
        return Ok{};
    }
    const std::string head = path + ": " + what + " uri '" + uri + "' ";
    const std::string decoded = percent_decoded(uri);
    if (has_scheme(decoded)) {
        return Error{head + "is not a relative reference (a file:, http: or drive path); refused"};
    }
    if (decoded.starts_with("/") || decoded.starts_with("\\")) {
        return Error{head + "is an absolute path; refused"};
    }
    if (!inside(canonical_or_empty(files.roots.front() / decoded), files)) {
        return Error{head + "leaves the asset's folder '" + files.roots.front().string() +
                     "'; refused (GltfLoadOptions::trusted_roots lists folders it may also read)"};
    }
    return Ok{};
}

}  // namespace

GltfFiles confine_to(const std::string& base_dir, const std::vector<std::string>& trusted) {
    GltfFiles files;
    files.roots.push_back(canonical_or_empty(base_dir.empty() ? "." : base_dir));
    for (const std::string& t : trusted) {
        if (fs::path c = canonical_or_empty(t); !c.empty()) {
            files.roots.push_back(std::move(c));
        }
    }
    return files;
}

tinygltf::FsCallbacks confined_fs(GltfFiles& files) {
    return {&file_exists, &expand_nothing, &read_whole_file, &tinygltf::WriteWholeFile, &files};
}

Status check_uris(const tinygltf::Model& model, const std::string& path, const GltfFiles& files) {
    for (std::size_t i = 0; i < model.buffers.size(); ++i) {
        if (auto st = check_uri(model.buffers[i].uri, "buffer " + std::to_string(i), path, files);
            !st) {
            return st;
        }
    }
    for (std::size_t i = 0; i < model.images.size(); ++i) {
        if (auto st = check_uri(model.images[i].uri, "image " + std::to_string(i), path, files);
            !st) {
            return st;
        }
    }
    if (!files.refused.empty()) {
        return Error{path + ": a URI resolves to '" + files.refused.front() +
                     "', outside the asset's folder '" + files.roots.front().string() +
                     "'; refused"};
    }
    return Ok{};
}

}  // namespace tangent
