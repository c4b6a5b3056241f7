#pragma once
// Keeps a renderer's materials and their material files (tangent/material_file.hpp) in step: loads
// the files that exist when a material is bound, applies edits made on disk within a second, and
// saves what the panel edited. A file that fails to load leaves the live material as it was and
// its error (file:line:column) in binding(h)->error.
#include <tangent/material_file.hpp>
#include <tangent/renderer.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace tangent {

class MaterialLibrary {
  public:
    // Binds every material of `renderer` to `dir/<material_file_stem(name)>.json` (a second
    // material with the same stem gets "_2", ...). Files that exist are applied now.
    void bind_all(Renderer& renderer, const std::filesystem::path& dir);
    void bind(Renderer& renderer, MaterialHandle material, std::string path);
    // Forgets a material's file (a level change): it is no longer watched, reloaded or saved. An
    // error when the material has no binding.
    Status unbind(MaterialHandle material);
    // Forgets the files of every material `renderer` no longer has (removed, or its handle stale).
    // Returns how many bindings went.
    std::size_t unbind_removed(const Renderer& renderer);
    std::size_t size() const { return handles_.size(); }  // bindings

    // Looks at the files (at most every watcher().interval unless `force`) and applies the ones
    // that changed. Returns one line per reload or failed reload.
    std::vector<std::string> poll(Renderer& renderer, bool force = false);

    // Writes the material as the renderer has it now (with its forced tier) to its file.
    Status save(Renderer& renderer, MaterialHandle material);
    Status save_all(Renderer& renderer);
    // Records the path a texture was loaded from, so Save writes it.
    void set_texture_path(MaterialHandle material, bool normal_map, const std::string& path);

    const MaterialBinding* binding(MaterialHandle material) const;
    MaterialWatcher& watcher() { return watcher_; }
    const MaterialWatcher& watcher() const { return watcher_; }
    // Lines from binding (files applied, texture warnings) not yet taken.
    std::vector<std::string> take_log();

  private:
    void apply(Renderer& renderer, std::size_t binding);
    int find(MaterialHandle material) const;
    MaterialWatcher watcher_;
    std::vector<MaterialHandle> handles_;  // per binding
    std::vector<std::string> log_;
};

}  // namespace tangent
