#pragma once
// The pre-pass over a glTF file's bytes, run before tinygltf reads anything. tinygltf 2.7 hands
// its image callback `&buffer.data[view.byteOffset]` and the view's length without checking the
// view against its buffer, and accepts a GLB whose BIN chunk runs 8 bytes past the file; so every
// size a file declares is checked here against the bytes it really has:
//  - the extensions the file requires;
//  - the GLB container: header, JSON chunk, BIN chunk (its 8-byte header counted);
//  - every buffer against the bytes present: the BIN chunk, its data URI's payload (an external
//    file's size stays tinygltf's check, which wants it exact);
//  - every bufferView against its buffer's declared byteLength, in 64-bit arithmetic checked for
//    overflow;
//  - the budgets (GltfBudgets) the JSON's counts can be held to before anything is allocated;
//  - the JSON's nesting (at most 64 deep: tinygltf reads extras and extensions recursively).
// Each finding is one error naming the element (buffers[i], bufferViews[j]) and the numbers.
// Accessors are checked against their views where they are read (the importer's Reader).
#include <tangent/gltf.hpp>
#include <tangent/result.hpp>

#include <cstdint>
#include <span>
#include <string>

namespace tangent::io {

struct GltfBytes {
    bool glb = false;
    std::uint64_t bin_size = 0;  // the GLB BIN chunk's payload; 0: none
    // What the file's buffers and accessor uses ask for (GltfBudgets::decoded_bytes): each
    // buffer's byteLength, and each use of an accessor by a primitive, morph target, animation
    // channel or skin at 4 bytes a component.
    std::uint64_t accessor_bytes = 0;
};

// `glb`: the bytes are a binary glTF (else JSON). `name` starts every error.
// `required_extensions`: an extensionsRequired name Tangent does not implement (kExtensions) is
// an error naming it, before anything else is checked (a Draco or meshopt file says so, not what
// its undecoded buffers lack).
Result<GltfBytes> check_gltf_bytes(std::span<const std::uint8_t> bytes, bool glb,
                                   const std::string& name, const GltfBudgets& budgets,
                                   bool required_extensions = true);

// The deepest JSON nesting a file may have (tinygltf reads extras and extensions recursively).
inline constexpr int kMaxJsonDepth = 64;

// The GLB container, with the conditions tinygltf 2.7 applies and the one it misses (a BIN
// chunk's 8-byte header counts against the file's length): its JSON chunk in `json_text`, its BIN
// chunk's payload size in `bin_size` (0: none; the payload starts 8 bytes after the JSON chunk).
Status check_glb(std::span<const std::uint8_t> b, const std::string& name,
                 std::span<const std::uint8_t>* json_text, std::uint64_t* bin_size);

// The glTF extensions the importer implements (KHR_texture_transform: mapping_of): the one list
// (gltf.hpp's supported_gltf_extensions).
bool implemented_extension(const std::string& name);
// What is lost where a file uses an extension the importer ignores (its warning says it).
std::string ignored_extension_loss(const std::string& name);

// a + b and a * b, or nullopt-like false where they overflow 64 bits.
bool add_overflows(std::uint64_t a, std::uint64_t b, std::uint64_t* sum);
bool mul_overflows(std::uint64_t a, std::uint64_t b, std::uint64_t* product);

// "1.5 MiB", "64 MiB", "1 GiB", "512 bytes": a byte count as a reader takes it in.
std::string bytes_text(std::uint64_t bytes);

}  // namespace tangent::io
