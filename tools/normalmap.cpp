// tangent-normalmap IN OUT [--strength S] [--edge wrap|clamp] [--kernel sobel|central]
//                          [--green up|down]
// Turns a height map (any format OpenImageIO reads; 8/16-bit or float, channel 0) into an RGB8
// tangent-space normal map (128-centred encoding, see tangent/texture_math.hpp).
#include <tangent/texture_io.hpp>
#include <tangent/texture_math.hpp>

#include <charconv>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

namespace {
int usage_error(const std::string& msg) {
    std::cerr << "tangent-normalmap: " << msg
              << "\nusage: tangent-normalmap IN OUT [--strength S] [--edge wrap|clamp] "
                 "[--kernel sobel|central] [--green up|down]\n";
    return 2;
}
}  // namespace

int main(int argc, char** argv) {
    std::vector<std::string> pos;
    tangent::NormalMapDesc desc;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help") {
            std::cout << "usage: tangent-normalmap IN OUT [--strength S] [--edge wrap|clamp] "
                         "[--kernel sobel|central] [--green up|down]\n"
                         "Defaults: strength 1 (height units per texel for a 45 degree slope), "
                         "wrap, sobel, up (OpenGL).\n";
            return 0;
        }
        if (a.rfind("--", 0) != 0) {
            pos.push_back(a);
            continue;
        }
        if (i + 1 >= argc) {
            return usage_error(a + ": missing value");
        }
        const std::string v = argv[++i];
        if (a == "--strength") {
            float s = 0;
            auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), s);
            if (ec != std::errc{} || p != v.data() + v.size() || !std::isfinite(s)) {
                return usage_error("--strength: '" + v + "' is not a finite number");
            }
            desc.strength = s;
        } else if (a == "--edge" && (v == "wrap" || v == "clamp")) {
            desc.edge = v == "wrap" ? tangent::EdgeMode::Wrap : tangent::EdgeMode::Clamp;
        } else if (a == "--kernel" && (v == "sobel" || v == "central")) {
            desc.kernel =
                v == "sobel" ? tangent::HeightKernel::Sobel : tangent::HeightKernel::Central;
        } else if (a == "--green" && (v == "up" || v == "down")) {
            desc.green = v == "up" ? tangent::GreenAxis::Up : tangent::GreenAxis::Down;
        } else if (a == "--edge" || a == "--kernel" || a == "--green") {
            return usage_error(a + ": bad value '" + v + "'");
        } else {
            return usage_error("unknown flag '" + a + "'");
        }
    }
    if (pos.size() != 2) {
        return usage_error("expected IN and OUT");
    }
    auto heights = tangent::load_height_map(pos[0]);
    if (!heights) {
        std::cerr << "tangent-normalmap: " << heights.error() << "\n";
        return 1;
    }
    const tangent::Image8 out =
        tangent::encode_normal_map(tangent::height_to_normals(*heights, desc));
    if (auto s = tangent::save_image(out, pos[1]); !s) {
        std::cerr << "tangent-normalmap: " << s.error() << "\n";
        return 1;
    }
    return 0;
}
