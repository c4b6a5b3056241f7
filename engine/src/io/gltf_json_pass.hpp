#pragma once
// The pre-pass that decodes what tinygltf 2.7 cannot parse (DESIGN §15), over the file's JSON and
// (a .glb's) BIN chunk before tinygltf reads it: EXT_meshopt_compression views (gltf_meshopt.cpp)
// and KHR_draco_mesh_compression primitives (gltf_draco.cpp). The decoded bytes go into the file
// as data-URI buffers and the extensions' objects are taken out of the JSON (the names stay in
// extensionsUsed); every later stage, the pre-pass's checks (check_gltf_bytes) included, sees the
// decoded file. Nothing of a malformed file escapes as an exception.
#include <tangent/gltf.hpp>
#include <tangent/result.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace tangent::io {

using json = nlohmann::json;

// Reads an external buffer by its URI (relative to the asset's folder, through the loader's
// confined callbacks); an error names why it cannot be read.
using BufferReader = std::function<Result<std::vector<std::uint8_t>>(const std::string& uri)>;

// The file's bytes with every compressed view and primitive decoded (a .glb stays a .glb, its BIN
// chunk as it was); nullopt where it uses neither extension. Each finding is one error naming the
// bufferView or the mesh, primitive and attribute.
Result<std::optional<std::vector<std::uint8_t>>> decode_compressed(
    std::span<const std::uint8_t> bytes, bool glb, const std::string& name,
    const GltfBudgets& budgets, const BufferReader& read);

// For the decoders. A property of `o` of the right type, or `fallback`.
std::uint64_t json_unsigned(const json& o, const char* key, std::uint64_t fallback = 0);
std::string json_string(const json& o, const char* key, const std::string& fallback = "");
// "data:application/octet-stream;base64,..." of `bytes`.
std::string data_uri(std::span<const std::uint8_t> bytes);

// The bytes of a buffer as the file has them: the BIN chunk, a data URI, or an external file.
class GltfBuffers {
  public:
    GltfBuffers(const json& buffers, std::span<const std::uint8_t> bin, bool glb,
                const BufferReader& r)
        : buffers_(buffers), bin_(bin), glb_(glb), read_(r) {}
    Result<std::span<const std::uint8_t>> of(std::uint64_t index, const std::string& what);
    const json& json_buffers() const { return buffers_; }
    bool glb() const { return glb_; }

  private:
    const json& buffers_;
    std::span<const std::uint8_t> bin_;
    bool glb_;
    const BufferReader& read_;
    std::map<std::uint64_t, std::vector<std::uint8_t>> held_;
};

// Each compressed view of doc["bufferViews"] decoded into its fallback buffer (EXT_meshopt).
Status decode_meshopt_views(json& doc, GltfBuffers& buffers, const GltfBudgets& budgets,
                            const std::string& name);
// Each Draco primitive of doc["meshes"] decoded into a new buffer (KHR_draco_mesh_compression):
// its attributes' and indices' accessors get views of the decoded data.
Status decode_draco_primitives(json& doc, GltfBuffers& buffers, const GltfBudgets& budgets,
                               const std::string& name);

}  // namespace tangent::io
