// libFuzzer target: tangent-demo's command-line parser on arbitrary argument lists (NUL-separated).
#include "demo_options.hpp"

#include <cstdint>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> args(1);
    for (std::size_t i = 0; i < size; ++i) {
        if (data[i] == 0) {
            args.emplace_back();
        } else {
            args.back().push_back(char(data[i]));
        }
    }
    auto r = demo::parse_options(args);
    if (!r) {
        (void)r.error().size();
    }
    return 0;
}
