// tangent-demo: the paper's three spheres (fig. 5), windowed or headless. DESIGN §9 holds the flag
// contract. Until the material tiers land, every sphere is drawn by the fixed-function preview and
// the report says so ("rendered_with"); the tier each material *would* get is chosen for real.
#include "demo_options.hpp"

#include <tangent/mask.hpp>
#include <tangent/platform.hpp>
#include <tangent/preview.hpp>
#include <tangent/report.hpp>
#include <tangent/tier.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

namespace {

struct DemoMaterial {
    const char* name;
    tangent::MaterialNeeds needs;
};

// Fig. 5: diffuse texture only; + bump; + bump and specular.
constexpr DemoMaterial kMaterials[] = {
    {"plain", {true, false, false, true}},
    {"bump", {true, false, true, true}},
    {"bump_specular", {true, true, true, true}},
};

double percentile(std::vector<double> v, double p) {
    if (v.empty()) {
        return 0.0;
    }
    std::sort(v.begin(), v.end());
    const double pos = p * double(v.size() - 1);
    const std::size_t lo = std::size_t(pos);
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (v[hi] - v[lo]) * (pos - double(lo));
}

int run(const demo::Options& opt) {
    const bool headless = opt.headless || !tangent::display_available();
    std::unique_ptr<tangent::HeadlessContext> offscreen;
    std::unique_ptr<tangent::Window> window;
    if (headless) {
        auto c = tangent::HeadlessContext::create({opt.width, opt.height, true});
        if (!c) {
            std::cerr << "tangent-demo: " << c.error() << "\n";
            return 1;
        }
        offscreen = std::move(c).value();
    } else {
        auto w = tangent::Window::create({opt.width, opt.height, "Tangent — bump mapping demo"});
        if (!w) {
            std::cerr << "tangent-demo: " << w.error() << "\n";
            return 1;
        }
        window = std::move(w).value();
    }
    const tangent::Capabilities supported = tangent::probe_capabilities();
    tangent::enable_gl_debug_output(supported);
    const tangent::Capabilities active = tangent::apply_mask(supported, opt.mask);

    nlohmann::json materials = nlohmann::json::array();
    for (const DemoMaterial& m : kMaterials) {
        const tangent::TierChoice choice =
            tangent::choose_tier(active, opt.mask.technique, m.needs);
        if (headless) {
            std::cout << tangent::describe_choice(m.name, choice) << "\n";
        }
        // Until the tiers land the preview draws one pass per sphere (its specular folds into it).
        materials.push_back({{"name", m.name},
                             {"technique", tangent::tier_name(choice.tier)},
                             {"reason", choice.reason},
                             {"rendered_with", "gouraud-preview"},
                             {"passes", (opt.diffuse || opt.specular) ? 1 : 0}});
    }

    const int frames = opt.frames.value_or(headless ? 120 : 0);  // 0: until the window closes
    std::vector<double> frame_ms;
    tangent::PreviewStats stats;
    std::vector<std::string> gl_errors;
    tangent::Image8 last;
    const auto t0 = std::chrono::steady_clock::now();
    for (int f = 0; frames == 0 || f < frames; ++f) {
        if (window && window->should_close()) {
            break;
        }
        const auto start = std::chrono::steady_clock::now();
        const double t = std::chrono::duration<double>(start - t0).count();
        tangent::PreviewDesc desc;
        desc.width = window ? window->framebuffer_width() : opt.width;
        desc.height = window ? window->framebuffer_height() : opt.height;
        // The point light orbits the spheres; headless runs use the frame index so images repeat.
        const double angle = headless ? f * 0.05 : t * 0.8;
        desc.light_position = {float(4.0 * std::sin(angle)), 2.0f, float(4.0 * std::cos(angle))};
        desc.draw_diffuse = opt.diffuse;
        desc.draw_specular = opt.specular;
        stats = tangent::draw_three_spheres_preview(desc);
        // Without a frame count the last frame is unknown until the window closes, so a windowed
        // --screenshot then reads back every frame (a cost paid only when asked for).
        const bool last_frame = frames == 0 || f == frames - 1;
        if (last_frame && !opt.screenshot.empty()) {
            last = window ? window->read_pixels() : offscreen->read_pixels();
        }
        if (window) {
            window->swap_buffers();
            window->poll_events();
        } else {
            tangent::Image8 sync = offscreen->read_pixels();  // waits, as a swap would
            (void)sync;
        }
        for (std::string& e : tangent::drain_gl_errors()) {
            gl_errors.push_back("frame " + std::to_string(f) + ": " + e);
        }
        frame_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count());
    }

    const double median = percentile(frame_ms, 0.5);
    const double p95 = percentile(frame_ms, 0.95);
    if (headless) {
        std::printf("frames %zu  frame_ms median %.3f  p95 %.3f  (%s)\n", frame_ms.size(), median,
                    p95, supported.renderer.c_str());
    }
    int rc = 0;
    if (!opt.screenshot.empty() && last.width > 0) {
        if (auto s = tangent::save_image(last, opt.screenshot); !s) {
            std::cerr << "tangent-demo: --screenshot: " << s.error() << "\n";
            rc = 1;
        }
    }
    if (!opt.report.empty()) {
        nlohmann::json r;
        r["gl"] = {{"vendor", supported.vendor},
                   {"renderer", supported.renderer},
                   {"version", supported.version_string}};
        r["capabilities"] = {
            {"supported", nlohmann::json::parse(tangent::capabilities_json(supported))},
            {"active", nlohmann::json::parse(tangent::capabilities_json(active))}};
        r["materials"] = materials;
        r["frame_ms"] = {{"median", median}, {"p95", p95}};
        r["fps"] = median > 0.0 ? 1000.0 / median : 0.0;
        r["frames"] = frame_ms.size();
        r["size"] = {{"width", opt.width}, {"height", opt.height}};
        r["headless"] = headless;
        r["stats"] = {{"passes", stats.draw_calls},
                      {"vertices_updated", 0},  // the preview computes no per-vertex vectors
                      {"pairs_recomputed", 0},
                      {"pairs_reused", 0},
                      {"vertices_drawn", stats.vertices}};
        r["gl_errors"] = gl_errors;
        std::ofstream out(opt.report);
        out << r.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        if (!out) {
            std::cerr << "tangent-demo: --report: cannot write '" << opt.report << "'\n";
            rc = 1;
        }
    }
    if (!gl_errors.empty()) {
        std::cerr << "tangent-demo: " << gl_errors.size()
                  << " GL error(s); first: " << gl_errors.front() << "\n";
        rc = 1;
    }
    return rc;
}

}  // namespace

int main(int argc, char** argv) {
    auto parsed = demo::parse_options(std::vector<std::string>(argv + 1, argv + argc));
    if (!parsed) {
        std::cerr << "tangent-demo: " << parsed.error() << "\n";
        return 2;
    }
    demo::Options opt = std::move(parsed).value();
    if (opt.help) {
        std::cout << demo::usage();
        return 0;
    }
    auto env = tangent::mask_from_environment();
    if (!env) {
        std::cerr << "tangent-demo: " << env.error() << "\n";
        return 2;
    }
    opt.mask = tangent::merge_masks(*env, opt.mask);
    if (!opt.scene.empty()) {
        std::ifstream probe(opt.scene, std::ios::binary);
        if (!probe) {
            std::cerr << "tangent-demo: --scene: cannot open '" << opt.scene << "'\n";
            return 1;
        }
        std::cerr << "tangent-demo: --scene: glTF scenes are not loaded yet (the scene-graph and "
                     "glTF work is still open); '"
                  << opt.scene << "' was not rendered\n";
        return 1;
    }
    return run(opt);
}
