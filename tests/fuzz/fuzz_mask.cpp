// libFuzzer target: the capability-mask environment parser, version and extension-string parsing
// and tier choice, on arbitrary text.
#include <tangent/mask.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> parts(5);
    std::size_t k = 0;
    for (std::size_t i = 0; i < size; ++i) {
        if (data[i] == '\n' && k + 1 < parts.size()) {
            ++k;
        } else {
            parts[k].push_back(char(data[i]));
        }
    }
    const std::map<std::string, std::string> env = {{"TANGENT_DISABLE_EXTENSIONS", parts[0]},
                                                    {"TANGENT_MAX_GL_VERSION", parts[1]},
                                                    {"TANGENT_MAX_TEXTURE_UNITS", parts[2]},
                                                    {"TANGENT_TECHNIQUE", parts[3]}};
    auto mask = tangent::mask_from_environment([&](const char* name) -> const char* {
        auto it = env.find(name);
        return it == env.end() ? nullptr : it->second.c_str();
    });
    const tangent::Capabilities caps = tangent::capabilities_from_strings(
        "v", "r", parts[4], parts[1], tangent::ExtensionSet::from_string(parts[0]),
        int(size % 70) - 3);
    if (mask) {
        const tangent::Capabilities active = tangent::apply_mask(caps, *mask);
        (void)tangent::choose_tier(active, mask->technique, {true, true, true, true});
    }
    (void)tangent::parse_gl_version(parts[4]);
    (void)tangent::parse_glsl_version(parts[1]);
    return 0;
}
