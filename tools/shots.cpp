// tangent-shots OUTDIR [--size WxH] [--segments N] [--texture N] [--cube N]
// Renders the three-sphere scene's analytic reference and the scene under each tier cap the
// driver (and the TANGENT_* mask, and Mesa's overrides) allows, writes OUTDIR/reference.png,
// OUTDIR/<tier>.png and OUTDIR/shots.json with the tier, reason and error of every material and the
// GL calls made per feature. One command for "screenshots of each tier and the reference".
#include <tangent/mask.hpp>
#include <tangent/platform.hpp>
#include <tangent/report.hpp>
#include <tangent/three_spheres_draw.hpp>

#include <nlohmann/json.hpp>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>

namespace {

int usage_error(const std::string& m) {
    std::cerr
        << "tangent-shots: " << m
        << "\nusage: tangent-shots OUTDIR [--size WxH] [--segments N] [--texture N] [--cube N]\n";
    return 2;
}

bool parse_int(const std::string& s, int& out, int lo, int hi) {
    auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc{} && p == s.data() + s.size() && out >= lo && out <= hi;
}

}  // namespace

int main(int argc, char** argv) {
    std::string out_dir;
    int width = 640, height = 360, segments = 64, texture = 512, cube = 128;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help") {
            std::cout << "usage: tangent-shots OUTDIR [--size WxH] [--segments N] [--texture N] "
                         "[--cube N]\n";
            return 0;
        }
        if (a.rfind("--", 0) != 0) {
            if (!out_dir.empty()) {
                return usage_error("more than one OUTDIR");
            }
            out_dir = a;
            continue;
        }
        if (i + 1 >= argc) {
            return usage_error(a + ": missing value");
        }
        const std::string v = argv[++i];
        if (a == "--size") {
            const auto x = v.find('x');
            if (x == std::string::npos || !parse_int(v.substr(0, x), width, 16, 8192) ||
                !parse_int(v.substr(x + 1), height, 16, 8192)) {
                return usage_error("--size: '" + v + "' is not WIDTHxHEIGHT (16..8192)");
            }
        } else if (a == "--segments") {
            if (!parse_int(v, segments, 3, 4096))
                return usage_error("--segments: '" + v + "' not in 3..4096");
        } else if (a == "--texture") {
            if (!parse_int(v, texture, 2, 8192))
                return usage_error("--texture: '" + v + "' not in 2..8192");
        } else if (a == "--cube") {
            if (!parse_int(v, cube, 1, 4096))
                return usage_error("--cube: '" + v + "' not in 1..4096");
        } else {
            return usage_error("unknown flag '" + a + "'");
        }
    }
    if (out_dir.empty()) {
        return usage_error("OUTDIR is required");
    }
    auto mask = tangent::mask_from_environment();
    if (!mask) {
        std::cerr << "tangent-shots: " << mask.error() << "\n";
        return 2;
    }
    std::error_code ec;
    std::filesystem::create_directories(out_dir, ec);
    auto ctx = tangent::HeadlessContext::create({width, height, true});
    if (!ctx) {
        std::cerr << "tangent-shots: " << ctx.error() << "\n";
        return 1;
    }
    const tangent::Capabilities supported = tangent::probe_capabilities();
    tangent::enable_gl_debug_output(supported);
    const tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    const tangent::Image8 reference = tangent::render_reference(scene, width, height);
    if (auto s = tangent::save_image(reference, out_dir + "/reference.png"); !s) {
        std::cerr << "tangent-shots: " << s.error() << "\n";
        return 1;
    }
    nlohmann::json j;
    j["supported"] = nlohmann::json::parse(tangent::capabilities_json(supported, false));
    j["active"] = nlohmann::json::parse(
        tangent::capabilities_json(tangent::apply_mask(supported, *mask), false));
    j["runs"] = nlohmann::json::array();
    std::set<std::string> seen;
    int rc = 0;
    // First the automatic choice under the environment's mask, then each lower cap.
    const std::optional<tangent::Tier> caps[] = {mask->technique, tangent::Tier::Dot3,
                                                 tangent::Tier::Gouraud};
    std::set<std::string> files;
    for (std::optional<tangent::Tier> cap : caps) {
        if (cap && mask->technique && *mask->technique < *cap) {
            continue;  // above what the environment allows
        }
        tangent::RendererDesc rd;
        rd.mask = *mask;
        rd.mask.technique = cap;
        rd.cube_map_size = cube;
        auto renderer = tangent::Renderer::create(supported, rd);
        if (!renderer) {
            std::cerr << "tangent-shots: " << renderer.error() << "\n";
            return 1;
        }
        tangent::Renderer& r = **renderer;
        const tangent::ThreeSphereDraw draw =
            tangent::add_three_spheres(r, scene, {segments, texture});
        const std::string key =
            std::string(tangent::tier_name(r.material_tier(draw.materials[0])->tier)) + "|" +
            std::string(tangent::tier_name(r.material_tier(draw.materials[1])->tier)) + "|" +
            std::string(tangent::tier_name(r.material_tier(draw.materials[2])->tier));
        if (!seen.insert(key).second) {
            continue;  // this cap gives the same choice as a higher one
        }
        const tangent::FrameStats stats =
            r.render(tangent::three_sphere_frame(scene, draw, width, height));
        const tangent::Image8 img = (*ctx)->read_pixels();
        std::vector<std::string> errors = tangent::drain_gl_errors();
        // Images are named after the tier the bump-and-specular sphere got.
        std::string name(tangent::tier_name(r.material_tier(draw.materials[2])->tier));
        if (!files.insert(name).second) {
            name += "-cap-" + (cap ? std::string(tangent::tier_name(*cap)) : std::string("auto"));
            files.insert(name);
        }
        if (auto s = tangent::save_image(img, out_dir + "/" + name + ".png"); !s) {
            std::cerr << "tangent-shots: " << s.error() << "\n";
            rc = 1;
        }
        nlohmann::json run;
        run["cap"] = cap ? std::string(tangent::tier_name(*cap)) : std::string("auto");
        run["image"] = name + ".png";
        run["passes"] = stats.passes;
        run["gl_errors"] = errors;
        nlohmann::json calls;
        for (std::size_t f = 0; f < tangent::kFeatureCount; ++f) {
            calls[std::string(tangent::feature_name(tangent::Feature(f)))] =
                stats.feature_calls.calls[f];
        }
        run["feature_calls"] = calls;
        run["log"] = r.take_log();
        for (int i = 0; i < 3; ++i) {
            const tangent::PixelRect rect = tangent::sphere_screen_rect(scene, i, width, height);
            const tangent::ImageErrors e =
                tangent::compare_images(img, reference, 0.1, rect.x0, rect.y0, rect.x1, rect.y1);
            const tangent::TierChoice* c = r.material_tier(draw.materials[i]);
            run["materials"].push_back({{"name", scene.spheres[i].name},
                                        {"technique", tangent::tier_name(c->tier)},
                                        {"reason", c->reason},
                                        {"rmse", e.rmse},
                                        {"psnr_db", e.psnr_db},
                                        {"max_abs_err", e.max_abs},
                                        {"share_over_0.1", e.share_over}});
        }
        if (!errors.empty()) {
            rc = 1;
            std::cerr << "tangent-shots: GL error under cap " << name << ": " << errors.front()
                      << "\n";
        }
        j["runs"].push_back(run);
    }
    std::ofstream(out_dir + "/shots.json") << j.dump(2) << "\n";
    for (const auto& run : j["runs"]) {
        std::cout << run["cap"].get<std::string>() << ":";
        for (const auto& m : run["materials"]) {
            std::printf("  %s %s rmse %.4f", m["name"].get<std::string>().c_str(),
                        m["technique"].get<std::string>().c_str(), m["rmse"].get<double>());
        }
        std::cout << "\n";
    }
    return rc;
}
