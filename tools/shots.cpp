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
#include <variant>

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

struct Args {
    std::string out_dir;
    int width = 640, height = 360, segments = 64, texture = 512, cube = 128;
};

// One "--flag value" pair; an error message, or "" when it was fine.
std::string parse_flag(const std::string& a, const std::string& v, Args& o) {
    if (a == "--size") {
        const auto x = v.find('x');
        if (x == std::string::npos || !parse_int(v.substr(0, x), o.width, 16, 8192) ||
            !parse_int(v.substr(x + 1), o.height, 16, 8192)) {
            return "--size: '" + v + "' is not WIDTHxHEIGHT (16..8192)";
        }
    } else if (a == "--segments") {
        if (!parse_int(v, o.segments, 3, 4096))
            return "--segments: '" + v + "' not in 3..4096";
    } else if (a == "--texture") {
        if (!parse_int(v, o.texture, 2, 8192))
            return "--texture: '" + v + "' not in 2..8192";
    } else if (a == "--cube") {
        if (!parse_int(v, o.cube, 1, 4096))
            return "--cube: '" + v + "' not in 1..4096";
    } else {
        return "unknown flag '" + a + "'";
    }
    return {};
}

// The arguments, or the exit code when there is nothing to run (--help: 0, a bad flag: 2).
std::variant<Args, int> parse_args(int argc, char** argv) {
    Args o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help") {
            std::cout << "usage: tangent-shots OUTDIR [--size WxH] [--segments N] [--texture N] "
                         "[--cube N]\n";
            return 0;
        }
        if (a.rfind("--", 0) != 0) {
            if (!o.out_dir.empty()) {
                return usage_error("more than one OUTDIR");
            }
            o.out_dir = a;
            continue;
        }
        if (i + 1 >= argc) {
            return usage_error(a + ": missing value");
        }
        if (const std::string e = parse_flag(a, argv[++i], o); !e.empty()) {
            return usage_error(e);
        }
    }
    if (o.out_dir.empty()) {
        return usage_error("OUTDIR is required");
    }
    return o;
}

struct Shots {
    Args args;
    tangent::CapabilityMask mask;
    tangent::Capabilities supported;
    tangent::HeadlessContext* ctx = nullptr;
    tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    tangent::Image8 reference;
    std::set<std::string> seen;   // tier choices already shot
    std::set<std::string> files;  // image names already used
    int rc = 0;
};

nlohmann::json material_errors(const Shots& s, const tangent::Renderer& r,
                               const tangent::ThreeSphereDraw& draw, const tangent::Image8& img) {
    nlohmann::json out = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) {
        const tangent::PixelRect rect =
            tangent::sphere_screen_rect(s.scene, i, s.args.width, s.args.height);
        const tangent::ImageErrors e =
            tangent::compare_images(img, s.reference, 0.1, rect.x0, rect.y0, rect.x1, rect.y1);
        const tangent::TierChoice* c = r.material_tier(draw.materials[i]);
        out.push_back({{"name", s.scene.spheres[i].name},
                       {"technique", tangent::tier_name(c->tier)},
                       {"reason", c->reason},
                       {"rmse", e.rmse},
                       {"psnr_db", e.psnr_db},
                       {"max_abs_err", e.max_abs},
                       {"share_over_0.1", e.share_over}});
    }
    return out;
}

// One tier cap: its image and run record, or nothing when it gives a choice already shot.
std::optional<nlohmann::json> shoot(Shots& s, std::optional<tangent::Tier> cap) {
    tangent::RendererDesc rd;
    rd.mask = s.mask;
    rd.mask.technique = cap;
    rd.cube_map_size = s.args.cube;
    auto renderer = tangent::Renderer::create(s.supported, rd);
    if (!renderer) {
        std::cerr << "tangent-shots: " << renderer.error() << "\n";
        s.rc = 1;
        return std::nullopt;
    }
    tangent::Renderer& r = **renderer;
    const tangent::ThreeSphereDraw draw =
        tangent::add_three_spheres(r, s.scene, {s.args.segments, s.args.texture});
    std::string key;
    for (const tangent::MaterialHandle m : draw.materials) {
        key += std::string(tangent::tier_name(r.material_tier(m)->tier)) + "|";
    }
    if (!s.seen.insert(key).second) {
        return std::nullopt;  // this cap gives the same choice as a higher one
    }
    const tangent::FrameStats stats =
        r.render(tangent::three_sphere_frame(s.scene, draw, s.args.width, s.args.height));
    const tangent::Image8 img = s.ctx->read_pixels();
    std::vector<std::string> errors = tangent::drain_gl_errors();
    // Images are named after the tier the bump-and-specular sphere got.
    const std::string cap_name = cap ? std::string(tangent::tier_name(*cap)) : "auto";
    std::string name(tangent::tier_name(r.material_tier(draw.materials[2])->tier));
    if (!s.files.insert(name).second) {
        name += "-cap-" + cap_name;
        s.files.insert(name);
    }
    if (auto st = tangent::save_image(img, s.args.out_dir + "/" + name + ".png"); !st) {
        std::cerr << "tangent-shots: " << st.error() << "\n";
        s.rc = 1;
    }
    if (!errors.empty()) {
        s.rc = 1;
        std::cerr << "tangent-shots: GL error under cap " << name << ": " << errors.front() << "\n";
    }
    nlohmann::json calls;
    for (std::size_t f = 0; f < tangent::kFeatureCount; ++f) {
        calls[std::string(tangent::feature_name(tangent::Feature(f)))] =
            stats.feature_calls.calls[f];
    }
    return nlohmann::json{{"cap", cap_name},
                          {"image", name + ".png"},
                          {"passes", stats.passes},
                          {"gl_errors", errors},
                          {"feature_calls", calls},
                          {"log", r.take_log()},
                          {"materials", material_errors(s, r, draw, img)}};
}

void print_runs(const nlohmann::json& j) {
    for (const auto& run : j["runs"]) {
        std::cout << run["cap"].get<std::string>() << ":";
        for (const auto& m : run["materials"]) {
            std::printf("  %s %s rmse %.4f", m["name"].get<std::string>().c_str(),
                        m["technique"].get<std::string>().c_str(), m["rmse"].get<double>());
        }
        std::cout << "\n";
    }
}

}  // namespace

int main(int argc, char** argv) {
    auto parsed = parse_args(argc, argv);
    if (const int* rc = std::get_if<int>(&parsed)) {
        return *rc;
    }
    Shots s;
    s.args = std::get<Args>(parsed);
    auto mask = tangent::mask_from_environment();
    if (!mask) {
        std::cerr << "tangent-shots: " << mask.error() << "\n";
        return 2;
    }
    s.mask = *mask;
    auto profile = tangent::gl_profile_from_environment();
    if (!profile) {
        std::cerr << "tangent-shots: " << profile.error() << "\n";
        return 2;
    }
    std::error_code ec;
    std::filesystem::create_directories(s.args.out_dir, ec);
    tangent::HeadlessDesc desc{s.args.width, s.args.height, true};
    desc.profile = *profile;
    auto ctx = tangent::HeadlessContext::create(desc);
    if (!ctx) {
        std::cerr << "tangent-shots: " << ctx.error() << "\n";
        return 1;
    }
    s.ctx = ctx->get();
    s.supported = tangent::probe_capabilities();
    tangent::enable_gl_debug_output(s.supported);
    s.reference = tangent::render_reference(s.scene, s.args.width, s.args.height);
    if (auto st = tangent::save_image(s.reference, s.args.out_dir + "/reference.png"); !st) {
        std::cerr << "tangent-shots: " << st.error() << "\n";
        return 1;
    }
    nlohmann::json j;
    j["supported"] = nlohmann::json::parse(tangent::capabilities_json(s.supported, false));
    j["active"] = nlohmann::json::parse(
        tangent::capabilities_json(tangent::apply_mask(s.supported, s.mask), false));
    j["runs"] = nlohmann::json::array();
    // First the automatic choice under the environment's mask, then each lower cap.
    for (std::optional<tangent::Tier> cap : {s.mask.technique, std::optional(tangent::Tier::Dot3),
                                             std::optional(tangent::Tier::Gouraud)}) {
        if (cap && s.mask.technique && *s.mask.technique < *cap) {
            continue;  // above what the environment allows
        }
        if (cap && s.supported.core_profile && *cap < tangent::Tier::PerPixel) {
            continue;  // a core profile has no fixed-function tiers to cap down to
        }
        if (auto run = shoot(s, cap)) {
            j["runs"].push_back(*run);
        }
    }
    std::ofstream(s.args.out_dir + "/shots.json") << j.dump(2) << "\n";
    print_runs(j);
    return s.rc;
}
