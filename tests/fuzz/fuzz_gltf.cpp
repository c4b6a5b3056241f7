// libFuzzer target: the glTF importer on arbitrary bytes (as .gltf when they start like JSON, else
// as .glb). Any outcome is fine but a crash, a sanitizer report or a hang.
#include <tangent/gltf.hpp>

#include <unistd.h>
#include <cstdint>
#include <cstdio>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool json = size > 0 && (data[0] == '{' || data[0] == ' ' || data[0] == '\n');
    const std::string path =
        "/tmp/tangent-fuzz-" + std::to_string(getpid()) + (json ? ".gltf" : ".glb");
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    auto r = tangent::load_gltf(path);
    if (r) {
        // Exercise what a loaded scene feeds: prepared meshes are walked by every consumer.
        std::size_t n = 0;
        for (const auto& p : r->primitives) {
            n += p.mesh->mesh.vertex_count();
        }
        (void)n;
    }
    std::remove(path.c_str());
    return 0;
}
