// tangent-cubemap OUT --size N [--centre 127.5|128]
// Bakes a normalization cube map and writes its faces as one 6N x N strip (+X, -X, +Y, -Y, +Z, -Z).
#include <tangent/texture_io.hpp>
#include <tangent/texture_math.hpp>

#include <charconv>
#include <iostream>
#include <string>

namespace {
int usage_error(const std::string& msg) {
    std::cerr << "tangent-cubemap: " << msg
              << "\nusage: tangent-cubemap OUT --size N [--centre 127.5|128]\n";
    return 2;
}
}  // namespace

int main(int argc, char** argv) {
    std::string out;
    int size = 0;
    tangent::SnormCentre centre = tangent::SnormCentre::Centre127_5;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help") {
            std::cout << "usage: tangent-cubemap OUT --size N [--centre 127.5|128]\n";
            return 0;
        }
        if (a == "--size" || a == "--centre") {
            if (i + 1 >= argc) {
                return usage_error(a + ": missing value");
            }
            const std::string v = argv[++i];
            if (a == "--size") {
                auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), size);
                if (ec != std::errc{} || p != v.data() + v.size() || size < 1 || size > 4096) {
                    return usage_error("--size: '" + v + "' is not a face size in 1..4096");
                }
            } else if (v == "127.5" || v == "128") {
                centre = v == "128" ? tangent::SnormCentre::Centre128
                                    : tangent::SnormCentre::Centre127_5;
            } else {
                return usage_error("--centre: '" + v + "' is not 127.5 or 128");
            }
        } else if (a.rfind("--", 0) == 0) {
            return usage_error("unknown flag '" + a + "'");
        } else if (out.empty()) {
            out = a;
        } else {
            return usage_error("more than one OUT");
        }
    }
    if (out.empty() || size == 0) {
        return usage_error("OUT and --size are required");
    }
    if (auto s =
            tangent::save_cubemap_strip(tangent::make_normalization_cubemap(size, centre), out);
        !s) {
        std::cerr << "tangent-cubemap: " << s.error() << "\n";
        return 1;
    }
    return 0;
}
