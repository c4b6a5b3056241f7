#pragma once
// Material files: one JSON object per material, kept beside a scene (or under assets/materials/),
// edited by hand or saved from the panel, and reloaded live while the program runs.
//
// A file overrides the scene's material field by field; a key left out keeps the scene's value:
//
//   { "tangent_material": 1, "name": "bump_specular",
//     "diffuse": [0.8, 0.7, 0.6], "diffuse_texture": "bricks.png",
//     "specular": [0.6, 0.6, 0.6], "shininess": 32,
//     "normal_map": "bricks_n.png", "normal_scale": 1.0, "double_sided": false,
//     "diffuse_pass": true, "specular_pass": true, "technique": "auto",
//     "emissive": [0, 0, 0], "occlusion_strength": 1.0, "metallic": 1.0, "roughness": 0.5 }
//
// "metallic" and "roughness" edit a glTF material's metal/rough inputs (MaterialDesc::pbr, which
// is then resolved again: tangent/pbr.hpp); on a material without them they are ignored with a
// warning. Saving a glTF material writes them instead of the diffuse, specular and shininess that
// are resolved from them.
//
// Texture paths are relative to the file; "" means no texture. Unknown keys are errors (a typo
// must not silently do nothing). Every error names the file, line and column.
#include <tangent/material.hpp>
#include <tangent/result.hpp>
#include <tangent/tier.hpp>

#include <glm/glm.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tangent {

inline constexpr int kMaterialFileVersion = 1;

struct MaterialFile {
    std::string name;  // informational; the binding decides which material a file drives
    std::optional<glm::vec3> diffuse;
    std::optional<std::string> diffuse_texture;  // relative to the file; "" = none
    std::optional<glm::vec3> specular;
    std::optional<float> shininess;
    std::optional<std::string> normal_map;  // relative to the file; "" = none
    std::optional<float> normal_scale;
    std::optional<bool> double_sided;
    std::optional<bool> diffuse_pass;
    std::optional<bool> specular_pass;
    std::optional<glm::vec3> emissive;
    std::optional<float> occlusion_strength;  // [0, 1]
    std::optional<float> metallic;            // [0, 1], glTF materials only
    std::optional<float> roughness;           // [0, 1], glTF materials only
    std::optional<AlphaMode> alpha_mode;      // "opaque", "mask" or "blend"
    std::optional<float> alpha;               // [0, 1]: multiplies the diffuse texture's alpha
    std::optional<float> alpha_cutoff;        // [0, 1], MASK
    // "linear" or "srgb": how the colour maps' bytes encode colour (MaterialDesc::color_encoding).
    std::optional<ColorEncoding> color_encoding;
    bool has_technique = false;     // "technique" present
    std::optional<Tier> technique;  // nullopt with has_technique: "auto"
};

// `path` only names the input in errors ("scene/materials/brick.json:4:17: ...").
Result<MaterialFile> parse_material_file(std::string_view text, std::string_view path);
Result<MaterialFile> read_material_file(const std::string& path);
// Pretty JSON with every present key, in the order of the example above.
std::string material_file_json(const MaterialFile& file);
// Writes through a temporary file and a rename, so a watcher never reads half a file.
Status write_material_file(const MaterialFile& file, const std::string& path);

// `base` with the file's overrides; textures are loaded relative to `dir` (OpenImageIO). A texture
// that cannot be read becomes the visible default (checker / flat) with a warning, as DESIGN §8
// asks of every missing texture.
MaterialDesc apply_material_file(const MaterialDesc& base, const MaterialFile& file,
                                 const std::filesystem::path& dir,
                                 std::vector<std::string>& warnings);

// "bump+spec" -> "bump_spec": a file name stem from a material name.
std::string material_file_stem(std::string_view material_name);

// One material's file, watched for changes. Pure CPU: the host applies `desc` / `technique` to its
// renderer when poll() says a binding changed (tangent/material_library.hpp does that).
struct MaterialBinding {
    std::string path;
    MaterialDesc base;  // the scene's material, before any file
    MaterialDesc desc;  // what is live: base + the last file that loaded
    std::optional<Tier> technique;
    std::string diffuse_texture;  // the file's texture paths as written (relative), kept for Save
    std::string normal_map;
    std::string error;  // the last load's error ("" = none); the previous desc stays live
    std::vector<std::string> warnings;
    bool from_file = false;  // desc came from a file at least once
    // What the watcher saw last.
    bool exists = false;
    std::filesystem::file_time_type mtime{};
    std::uintmax_t size = 0;
};

class MaterialWatcher {
  public:
    // How often poll() looks at the files; edits show within this (the panel promises 1 s).
    std::chrono::milliseconds interval{250};

    // Adds a binding and loads the file if it exists. Returns its index.
    std::size_t add(std::string path, MaterialDesc base);
    // Looks at every file (if `interval` has passed since the last look, or `force`); loads the
    // ones whose modification time or size changed. Returns the indices whose `desc` or
    // `technique` changed; a failed load changes only `error`.
    std::vector<std::size_t> poll(bool force = false);
    // Writes `desc` / `technique` (what the panel edited) to the binding's file and remembers it as
    // loaded, so the write does not come back as a reload.
    Status save(std::size_t index, const MaterialDesc& desc, std::optional<Tier> technique);
    // Sets a texture path for Save (relative to the file's directory when it is inside it).
    void set_texture_path(std::size_t index, bool normal_map, const std::string& path);

    // Drops a binding (its file is no longer watched); later indices move down by one.
    void remove(std::size_t index);

    std::size_t size() const { return bindings_.size(); }
    const MaterialBinding& at(std::size_t i) const { return bindings_.at(i); }
    std::uint64_t reloads() const { return reloads_; }
    std::uint64_t failed_reloads() const { return failed_; }

  private:
    bool load(MaterialBinding& b);  // true when desc/technique changed
    std::vector<MaterialBinding> bindings_;
    std::chrono::steady_clock::time_point last_poll_{};
    std::uint64_t reloads_ = 0;
    std::uint64_t failed_ = 0;
};

}  // namespace tangent
