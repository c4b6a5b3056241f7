#include <tangent/material_library.hpp>

#include <set>

namespace tangent {

void MaterialLibrary::bind_all(Renderer& renderer, const std::filesystem::path& dir) {
    std::set<std::string> used;
    for (std::size_t i = 0; i < renderer.material_count(); ++i) {
        const MaterialHandle h = renderer.material_at(i);
        const MaterialDesc* m = renderer.material(h);
        if (!m || find(h) >= 0) {
            continue;
        }
        const std::string stem = material_file_stem(m->name);
        std::string name = stem;
        for (int k = 2; used.count(name) != 0; ++k) {
            name = stem + "_" + std::to_string(k);
        }
        used.insert(name);
        bind(renderer, h, (dir / (name + ".json")).string());
    }
}

void MaterialLibrary::bind(Renderer& renderer, MaterialHandle material, std::string path) {
    const MaterialDesc* m = renderer.material(material);
    if (!m) {
        log_.push_back("material library: stale material handle for " + path);
        return;
    }
    const std::size_t i = watcher_.add(std::move(path), *m);
    handles_.push_back(material);
    const MaterialBinding& b = watcher_.at(i);
    if (!b.error.empty()) {
        log_.push_back(b.error + " (the scene's material stays)");
    } else if (b.from_file) {
        apply(renderer, i);
        log_.push_back("material '" + b.desc.name + "': from " + b.path);
    }
}

Status MaterialLibrary::unbind(MaterialHandle material) {
    const int i = find(material);
    if (i < 0) {
        return Error{"material library: no file is bound to material handle " +
                     std::to_string(material.index) + " (generation " +
                     std::to_string(material.generation) + ")"};
    }
    watcher_.remove(std::size_t(i));
    handles_.erase(handles_.begin() + i);
    return Ok{};
}

std::size_t MaterialLibrary::unbind_removed(const Renderer& renderer) {
    std::size_t removed = 0;
    for (std::size_t i = handles_.size(); i-- > 0;) {
        if (!renderer.material(handles_[i])) {
            watcher_.remove(i);
            handles_.erase(handles_.begin() + std::ptrdiff_t(i));
            ++removed;
        }
    }
    return removed;
}

void MaterialLibrary::apply(Renderer& renderer, std::size_t i) {
    const MaterialBinding& b = watcher_.at(i);
    for (const std::string& w : b.warnings) {
        log_.push_back(w);
    }
    (void)renderer.update_material(handles_[i], b.desc);
    (void)renderer.force_material_tier(handles_[i], b.technique);
}

std::vector<std::string> MaterialLibrary::poll(Renderer& renderer, bool force) {
    const std::uint64_t failed_before = watcher_.failed_reloads();
    std::vector<std::string> lines;
    for (std::size_t i : watcher_.poll(force)) {
        apply(renderer, i);
        lines.push_back("material '" + watcher_.at(i).desc.name + "': reloaded " +
                        watcher_.at(i).path);
    }
    if (watcher_.failed_reloads() != failed_before) {
        for (std::size_t i = 0; i < watcher_.size(); ++i) {
            if (!watcher_.at(i).error.empty()) {
                lines.push_back(watcher_.at(i).error + " (previous material kept)");
            }
        }
    }
    for (std::string& l : take_log()) {
        lines.push_back(std::move(l));
    }
    return lines;
}

Status MaterialLibrary::save(Renderer& renderer, MaterialHandle material) {
    const int i = find(material);
    const MaterialDesc* m = renderer.material(material);
    if (i < 0 || !m) {
        return Error{"save: material is not bound to a file"};
    }
    return watcher_.save(std::size_t(i), *m, renderer.material_forced_tier(material));
}

Status MaterialLibrary::save_all(Renderer& renderer) {
    for (const MaterialHandle h : handles_) {
        if (auto s = save(renderer, h); !s) {
            return s;
        }
    }
    return Ok{};
}

void MaterialLibrary::set_texture_path(MaterialHandle material, bool normal_map,
                                       const std::string& path) {
    if (const int i = find(material); i >= 0) {
        watcher_.set_texture_path(std::size_t(i), normal_map, path);
    }
}

const MaterialBinding* MaterialLibrary::binding(MaterialHandle material) const {
    const int i = find(material);
    return i < 0 ? nullptr : &watcher_.at(std::size_t(i));
}

std::vector<std::string> MaterialLibrary::take_log() {
    std::vector<std::string> out;
    out.swap(log_);
    return out;
}

int MaterialLibrary::find(MaterialHandle material) const {
    for (std::size_t i = 0; i < handles_.size(); ++i) {
        if (handles_[i].index == material.index && handles_[i].generation == material.generation) {
            return int(i);
        }
    }
    return -1;
}

}  // namespace tangent
