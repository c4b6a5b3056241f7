// libFuzzer target: the material-file parser on arbitrary bytes. Every input either parses or
// yields one "path:line:column: ..." error; a parsed file written back parses to the same values,
// and applying it to a material never produces a non-finite colour or exponent.
#include <tangent/material_file.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

bool finite3(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    auto f = tangent::parse_material_file(text, "fuzz.json");
    if (!f) {
        if (f.error().rfind("fuzz.json:", 0) != 0) {
            std::abort();  // an error that does not name the file and position
        }
        return 0;
    }
    // Texture paths stay out: the target exercises parsing, not the file system.
    f->diffuse_texture.reset();
    f->normal_map.reset();
    auto again = tangent::parse_material_file(tangent::material_file_json(*f), "again.json");
    if (!again || again->diffuse != f->diffuse || again->specular != f->specular ||
        again->shininess != f->shininess || again->normal_scale != f->normal_scale ||
        again->technique != f->technique || again->double_sided != f->double_sided) {
        std::abort();  // what we write must read back as what we read
    }
    std::vector<std::string> warnings;
    const tangent::MaterialDesc m = tangent::apply_material_file({}, *f, ".", warnings);
    if (!finite3(m.diffuse) || !finite3(m.specular) || !std::isfinite(m.shininess) ||
        m.shininess < 0.0f || !std::isfinite(m.normal_scale)) {
        std::abort();
    }
    return 0;
}
