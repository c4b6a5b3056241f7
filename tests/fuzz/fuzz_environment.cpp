// libFuzzer target: environment images (tangent::load_environment) on arbitrary bytes, as a .hdr
// file (OpenImageIO tries its other readers where the bytes are not Radiance's), then prepared as
// the renderer prepares one (SH irradiance, a prefiltered chain) at a small size. Any outcome is
// fine but a crash, a sanitizer report or a hang; every error names its file; what loads is
// finite and non-negative everywhere.
#include <tangent/environment.hpp>
#include <tangent/texture_io.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = "/tmp/tangent-fuzz-environment-" + std::to_string(getpid()) + ".hdr";
    if (FILE* f = std::fopen(path.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    }
    auto cube = tangent::load_environment(path, 8);
    std::remove(path.c_str());
    if (!cube) {
        if (cube.error().rfind(path + ": ", 0) != 0) {
            std::abort();  // every error names its file
        }
        return 0;
    }
    // Few levels and samples: the arithmetic is the renderer's, the fuzzer stays fast.
    const tangent::ShIrradiance sh = tangent::project_irradiance(*cube);
    const tangent::PrefilteredEnvironment pre = tangent::prefilter_environment(*cube, 2, 2);
    const glm::vec3 e = sh.at({0.0f, 1.0f, 0.0f});
    const glm::vec3 r = pre.sample({0.0f, 0.0f, 1.0f}, 64.0f);
    for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(e[k]) || !std::isfinite(r[k]) || r[k] < 0.0f) {
            std::abort();
        }
    }
    return 0;
}
