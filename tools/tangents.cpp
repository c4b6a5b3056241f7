// tangent-tangents IN OUT [--force]
// Writes MikkTSpace-style tangents (glTF convention) into a glTF: every triangle primitive with
// NORMAL and TEXCOORD_0 and no TANGENT (all of them with --force). OUT .glb: binary glTF.
#include <tangent/gltf.hpp>

#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    std::vector<std::string> pos;
    bool force = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--force") {
            force = true;
        } else if (a == "--help") {
            std::cout << "usage: tangent-tangents IN OUT [--force]\n";
            return 0;
        } else if (a.rfind("--", 0) == 0) {
            std::cerr << "tangent-tangents: unknown flag '" << a
                      << "'\nusage: tangent-tangents IN OUT [--force]\n";
            return 2;
        } else {
            pos.push_back(a);
        }
    }
    if (pos.size() != 2) {
        std::cerr
            << "tangent-tangents: expected IN and OUT\nusage: tangent-tangents IN OUT [--force]\n";
        return 2;
    }
    auto r = tangent::write_gltf_tangents(pos[0], pos[1], force);
    if (!r) {
        std::cerr << "tangent-tangents: " << r.error() << "\n";
        return 1;
    }
    for (const std::string& line : *r) {
        std::cout << line << "\n";
    }
    return 0;
}
