#pragma once
// What a glTF file may read: its own folder (and below it) and the folders a game trusts
// (GltfLoadOptions::trusted_roots). tinygltf reads external buffers and images through these
// callbacks, which refuse any path that resolves (after "..", percent escapes and symlinks)
// outside those roots; check_uris then names the element and its URI in one error. Absolute
// paths and URIs with a scheme other than data: (file:, http:, C:) are refused the same way.
#include <tangent/result.hpp>

#include <tiny_gltf.h>

#include <filesystem>
#include <string>
#include <vector>

namespace tangent {

struct GltfFiles {
    std::vector<std::filesystem::path> roots;  // canonical; roots[0] is the asset's own folder
    std::vector<std::string> refused;          // resolved paths a callback refused to read
};

// `base_dir`: the folder the asset's relative URIs resolve against; `trusted`: more roots.
GltfFiles confine_to(const std::string& base_dir, const std::vector<std::string>& trusted);
// Callbacks for TinyGLTF::SetFsCallbacks; `files` must outlive the load.
tinygltf::FsCallbacks confined_fs(GltfFiles& files);
// One error naming the first buffer or image whose URI is refused; Ok when none is.
Status check_uris(const tinygltf::Model& model, const std::string& path, const GltfFiles& files);

}  // namespace tangent
