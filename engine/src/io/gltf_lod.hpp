#pragma once
// MSFT_lod: a node's coarser copies, named by the node, become its mesh's authored levels of
// detail (Mesh::lods, prepare_mesh_with_lods), and are not drawn themselves.
#include <tangent/gltf.hpp>

#include <tiny_gltf.h>

namespace tangent {

// After the nodes and primitives are read: each node whose MSFT_lod "ids" name other nodes with
// meshes draws primitives carrying those nodes' primitives (the same position in the mesh, the
// same material) as levels, finest first; the named nodes draw nothing; primitives no node draws
// any more are dropped. A bad id or a level primitive that does not match is said in
// out.warnings and left out; MSFT_screencoverage is not read (the renderer chooses a level by its
// projected geometric error, RendererDesc::lod_pixels).
void apply_msft_lod(const tinygltf::Model& model, GltfScene& out);

}  // namespace tangent
