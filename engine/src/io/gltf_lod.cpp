#include "gltf_lod.hpp"

#include <tangent/frame_prep.hpp>

#include <map>
#include <string>
#include <vector>

namespace tangent {
namespace {

// The node indices a node's MSFT_lod names (-1 for an entry that is not a number); none when it
// has no such extension.
std::vector<int> lod_ids(const tinygltf::Node& n) {
    const auto it = n.extensions.find("MSFT_lod");
    if (it == n.extensions.end() || !it->second.Has("ids") || !it->second.Get("ids").IsArray()) {
        return {};
    }
    const tinygltf::Value& ids = it->second.Get("ids");
    std::vector<int> out;
    for (std::size_t k = 0; k < ids.ArrayLen(); ++k) {
        const tinygltf::Value& v = ids.Get(int(k));
        out.push_back(v.IsInt() || v.IsNumber() ? v.GetNumberAsInt() : -1);
    }
    return out;
}

// The ids of node i that name another node with a mesh, each said and left out otherwise.
std::vector<int> level_nodes(const tinygltf::Model& model, std::size_t i, const GltfScene& out,
                             std::vector<std::string>& warnings) {
    std::vector<int> levels;
    const std::string what = out.path + ": node " + std::to_string(i) + ": MSFT_lod";
    for (const int id : lod_ids(model.nodes[i])) {
        if (id < 0 || std::size_t(id) >= model.nodes.size() || std::size_t(id) == i) {
            warnings.push_back(what + ": id " + std::to_string(id) +
                               " is not another node; ignored");
        } else if (out.nodes[std::size_t(id)].primitives.empty()) {
            warnings.push_back(what + ": node " + std::to_string(id) + " has no mesh; ignored");
        } else {
            levels.push_back(id);
        }
    }
    return levels;
}

// Keeps only the primitives some node draws, renumbering the nodes' lists.
void drop_undrawn_primitives(GltfScene& out) {
    std::vector<int> renumbered(out.primitives.size(), -1);
    for (const GltfNode& n : out.nodes) {
        for (const int p : n.primitives) {
            renumbered[std::size_t(p)] = 0;
        }
    }
    std::vector<GltfPrimitive> kept;
    for (std::size_t p = 0; p < out.primitives.size(); ++p) {
        if (renumbered[p] == 0) {
            renumbered[p] = int(kept.size());
            kept.push_back(std::move(out.primitives[p]));
        }
    }
    out.primitives = std::move(kept);
    for (GltfNode& n : out.nodes) {
        for (int& p : n.primitives) {
            p = renumbered[std::size_t(p)];
        }
    }
}

}  // namespace

void apply_msft_lod(const tinygltf::Model& model, GltfScene& out) {
    std::map<std::vector<int>, int> made;  // base primitive and its levels' -> the one with levels
    std::vector<bool> is_level(out.nodes.size(), false), is_base(out.nodes.size(), false);
    bool any = false;
    for (std::size_t i = 0; i < out.nodes.size() && i < model.nodes.size(); ++i) {
        const std::vector<int> levels = level_nodes(model, i, out, out.warnings);
        is_base[i] = !levels.empty();
        for (std::size_t k = 0; k < out.nodes[i].primitives.size() && !levels.empty(); ++k) {
            const int base = out.nodes[i].primitives[k];
            std::vector<int> key{base};
            for (const int id : levels) {
                is_level[std::size_t(id)] = true;
                const std::vector<int>& lp = out.nodes[std::size_t(id)].primitives;
                if (k < lp.size() && out.primitives[std::size_t(lp[k])].material ==
                                         out.primitives[std::size_t(base)].material) {
                    key.push_back(lp[k]);
                } else {
                    out.warnings.push_back(out.path + ": node " + std::to_string(i) +
                                           ": MSFT_lod: node " + std::to_string(id) +
                                           " has no primitive " + std::to_string(k) +
                                           " of the same material; that level is left out of it");
                }
            }
            if (key.size() == 1) {
                continue;
            }
            const auto [it, fresh] = made.emplace(key, int(out.primitives.size()));
            if (fresh) {
                std::vector<Mesh> meshes;
                for (std::size_t q = 1; q < key.size(); ++q) {
                    meshes.push_back(out.primitives[std::size_t(key[q])].mesh->mesh);
                }
                const GltfPrimitive& b = out.primitives[std::size_t(base)];
                auto mesh = prepare_mesh_with_lods(b.mesh->mesh, std::move(meshes),
                                                   out.path + ": node " + std::to_string(i));
                out.warnings.insert(out.warnings.end(), mesh->warnings.begin(),
                                    mesh->warnings.end());
                const int material = b.material;
                out.primitives.push_back({std::move(mesh), material});
            }
            out.nodes[i].primitives[k] = it->second;
            any = true;
        }
    }
    for (std::size_t i = 0; i < out.nodes.size(); ++i) {
        // Drawn as a level of the node that names it, unless it names levels itself (two nodes
        // naming each other both draw).
        if (is_level[i] && !is_base[i]) {
            out.nodes[i].primitives.clear();
        }
    }
    if (any) {
        drop_undrawn_primitives(out);
    }
}

}  // namespace tangent
