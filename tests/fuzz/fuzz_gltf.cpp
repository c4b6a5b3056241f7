// libFuzzer target: the glTF importer on arbitrary bytes, straight from memory
// (load_gltf_from_memory: .glb when they start with "glTF", else JSON). Any outcome is fine but a
// crash, a sanitizer report or a hang. External URIs resolve against a directory that does not
// exist, so no input reads the file system.
//
// The run holds each file to the budgets a game loading untrusted content would set: decoded bytes
// at kDecodedMiB, which tools/fuzz also passes as -malloc_limit_mb, so that any one allocation past
// the budget is a finding (a budget that does not hold, or an allocation it does not count).
#include <tangent/gltf.hpp>

#include <cstdint>
#include <cstdlib>
#include <string>

namespace {
constexpr std::uint64_t kDecodedMiB = 64;  // tools/fuzz: -malloc_limit_mb=64 for fuzz_gltf
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    tangent::GltfLoadOptions options;
    options.budgets.decoded_bytes = kDecodedMiB << 20;
    auto r = tangent::load_gltf_from_memory({data, size}, "fuzz.gltf", "/nonexistent-tangent-fuzz",
                                            options);
    if (r) {
        // Exercise what a loaded scene feeds: prepared meshes are walked by every consumer.
        std::size_t n = 0;
        for (const auto& p : r->primitives) {
            n += p.mesh->mesh.vertex_count();
        }
        // Maps decode when first read (an upload): read each, as the renderer would.
        for (const auto& m : r->materials) {
            for (const tangent::MapImage* map : m.maps()) {
                n += map->get() ? map->get()->pixels.size() : 0;
            }
        }
        (void)n;
    } else if (r.error().rfind("fuzz.gltf: ", 0) != 0) {
        std::abort();  // every error names its input
    }
    return 0;
}
