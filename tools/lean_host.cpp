// tangent-lean-host: the paper's three spheres drawn by a host that links the renderer alone
// (Tangent::gl and the built-in scenes: no io, ui or window, so no OpenImageIO, tinygltf, ImGui or
// GLFW), headless, as the demo draws them; prints what that costs in memory as JSON. It is how
// tools/bench-memory shows what a game that brings its own assets and UI pays for the renderer
// itself, beside the demo, which links everything.
//   tangent-lean-host [--frames N] [--size WxH]
// Prints {"startup_rss_bytes", "peak_rss_bytes", "frame_ms"} and exits 0; 2 with a message on a
// bad flag, 1 when no context or renderer can be made.
#include "args.hpp"

#include <tangent/platform.hpp>
#include <tangent/process_memory.hpp>
#include <tangent/renderer.hpp>
#include <tangent/three_spheres_draw.hpp>
#include <tangent/workarounds.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

struct Args {
    int frames = 30, width = 1280, height = 720;
};

bool parse(int argc, char** argv, Args& a) {
    for (int i = 1; i < argc; ++i) {
        const std::string flag = argv[i];
        if (flag == "--frames" && i + 1 < argc) {
            if (!tools::parse_int(argv[++i], 1, 100000, a.frames)) {
                std::fprintf(stderr, "tangent-lean-host: --frames wants 1..100000, got '%s'\n",
                             argv[i]);
                return false;
            }
        } else if (flag == "--size" && i + 1 < argc) {
            const std::string v = argv[++i];
            const auto x = v.find('x');
            if (x == std::string::npos ||
                !tools::parse_int(v.substr(0, x).c_str(), 16, 8192, a.width) ||
                !tools::parse_int(v.substr(x + 1).c_str(), 16, 8192, a.height)) {
                std::fprintf(stderr, "tangent-lean-host: --size wants WxH (16..8192), got '%s'\n",
                             v.c_str());
                return false;
            }
        } else {
            std::fprintf(stderr,
                         "tangent-lean-host: unknown or incomplete argument '%s'\nusage: "
                         "tangent-lean-host [--frames N] [--size WxH]\n",
                         flag.c_str());
            return false;
        }
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    const std::size_t startup = tangent::process_status_bytes("VmRSS");
    Args a;
    if (!parse(argc, argv, a)) {
        return 2;
    }
    auto ctx = tangent::HeadlessContext::create({a.width, a.height, true});
    if (!ctx) {
        std::fprintf(stderr, "tangent-lean-host: %s\n", ctx.error().c_str());
        return 1;
    }
    const tangent::Capabilities caps = tangent::probe_capabilities();
    tangent::apply_llvmpipe_heap_trim(caps);  // as the demo does
    auto r = tangent::Renderer::create(caps, {});
    if (!r) {
        std::fprintf(stderr, "tangent-lean-host: %s\n", r.error().c_str());
        return 1;
    }
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    const tangent::ThreeSphereDraw draw = tangent::add_three_spheres(**r, scene);
    std::vector<double> ms;
    for (int f = 0; f < a.frames; ++f) {
        const auto t0 = std::chrono::steady_clock::now();
        (*r)->render(tangent::three_sphere_frame(scene, draw, a.width, a.height));
        (*ctx)->finish();
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
    }
    // The median after a fifth of the frames (at most 10), which upload textures and programs.
    const std::size_t skip = std::min<std::size_t>(10, ms.size() / 5);
    std::vector<double> steady(ms.begin() + std::ptrdiff_t(skip), ms.end());
    std::sort(steady.begin(), steady.end());
    std::printf("{\"startup_rss_bytes\": %zu, \"peak_rss_bytes\": %zu, \"frame_ms\": %.3f}\n",
                startup, tangent::process_status_bytes("VmHWM"), steady[steady.size() / 2]);
    return 0;
}
