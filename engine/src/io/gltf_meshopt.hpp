#pragma once
// EXT_meshopt_compression, decoded before tinygltf reads the file (DESIGN §15): tinygltf 2.7
// cannot parse such a file as it stands (its fallback buffer has no data), so each compressed
// bufferView is decoded with meshoptimizer's decoders and filters into the fallback buffer it
// names, which is handed to tinygltf as a data URI; the extension's objects are taken out of the
// JSON (kept in extensionsUsed). Every later stage sees the decoded file.
#include <tangent/gltf.hpp>
#include <tangent/result.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tangent::io {

// Reads an external buffer by its URI (relative to the asset's folder, through the loader's
// confined callbacks); an error names why it cannot be read.
using BufferReader = std::function<Result<std::vector<std::uint8_t>>(const std::string& uri)>;

// The file's bytes with every EXT_meshopt_compression view decoded (a .glb stays a .glb, its BIN
// chunk as it was); nullopt where the file uses no such view. A source range outside its buffer,
// a decoded size past the budget or outside the view, an unknown mode or filter, or a payload
// that does not decode is one error naming the bufferView.
Result<std::optional<std::vector<std::uint8_t>>> decode_meshopt(std::span<const std::uint8_t> bytes,
                                                                bool glb, const std::string& name,
                                                                const GltfBudgets& budgets,
                                                                const BufferReader& read);

}  // namespace tangent::io
