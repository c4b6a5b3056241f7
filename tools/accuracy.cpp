// tangent-accuracy --out DIR [--size WxH] [--quick] [--scene PATH.gltf|glb]
//                  [--environment studio|none|PATH]
// What accuracy costs in time: renders the three-sphere scene under every tier and a sweep of the
// knobs that trade accuracy for time, measures each against the analytic reference (OpenImageIO's
// compare) and times it (median of frames closed with glFinish, the light orbiting so per-vertex
// vectors are recomputed as in a real frame). Writes DIR/results.csv (DESIGN §9 columns),
// DIR/details.csv, DIR/report.md, DIR/accuracy_vs_time.png and DIR/heat_<tier>.png. A --scene is
// lit by its own lights (or the tool's moving one) and the environment (default: the studio),
// measured against the CPU reference of the same frame, the environment's term included; its
// perpixel row is also measured without the environment ("environment:off"), for its cost. The
// three spheres keep the paper's point light alone.
#include <tangent/environment.hpp>
#include <tangent/frame_reference.hpp>
#include <tangent/gltf.hpp>
#include <tangent/mask.hpp>
#include <tangent/platform.hpp>
#include <tangent/texture_io.hpp>
#include <tangent/texture_math.hpp>
#include <tangent/three_spheres_draw.hpp>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <variant>
#include <vector>

namespace {

struct Config {
    std::string tier;     // perpixel, dot3, gouraud
    std::string knob;     // baseline, tessellation, normal_map_res, normal_map_bits, cube_map, ...
    std::string variant;  // e.g. "segments=32"
    int segments = 64;
    int texture = 512;
    int normal_bits = 8;
    int cube = 128;
    int units = 8;
    int max_passes = 8;
    bool diffuse = true;
    bool specular = true;
    bool compress = false;       // RendererDesc::compress_textures
    bool fused_specular = true;  // RendererDesc::dot3_fused_specular
    bool environment = true;     // a --scene's environment (Args::environment)
    bool subdivide = true;       // RendererDesc::dot3_subdivide
};

struct Measured {
    std::string scene = "three_spheres";
    Config c;
    tangent::ImageErrors err;
    double frame_ms = 0.0;
    double cpu_update_ms = 0.0;
    double memory_kib = 0.0;
    int passes = 0;
    std::string chosen;
    tangent::Image8 image;
};

double median(std::vector<double> v) {
    if (v.empty()) {
        return 0.0;
    }
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// Re-quantizes a 128-centred normal map to `bits` per channel (still stored in 8 bits).
std::shared_ptr<const tangent::Image8> requantize(const tangent::Image8& img, int bits) {
    auto out = std::make_shared<tangent::Image8>(img);
    const float levels = float((1 << (bits - 1)) - 1);
    for (std::uint8_t& c : out->pixels) {
        const float v = tangent::decode_snorm8(c, tangent::SnormCentre::Centre128);
        c = tangent::encode_snorm8(std::round(v * levels) / levels,
                                   tangent::SnormCentre::Centre128);
    }
    return out;
}

// Textures + vertex data the configuration holds (bytes / 1024).
double memory_kib(const Config& c, const std::string& tier) {
    const double tex = double(c.texture) * (c.texture / 2) * 3 * 4.0 / 3.0;  // RGB8 with mips
    const double verts = double(c.segments + 1) * (c.segments / 2 + 1);
    const double tris = double(c.segments) * 2 * (c.segments / 2 - 1);
    const double diffuse = c.compress ? tex / 6.0 : tex;  // DXT1: half a byte a texel
    double bytes = 3 * diffuse + verts * 48 + tris * 12;  // 3 diffuse textures; position, N, UV, T
    if (tier != "gouraud") {
        // Two normal maps; perpixel's compressed are RGTC2, a byte a texel.
        bytes += 2 * (c.compress && tier == "perpixel" ? tex / 3.0 : tex);
    }
    if (tier == "dot3") {
        bytes += 6.0 * c.cube * c.cube * 3 + 3 * verts * (c.specular ? 24 : 12);  // cube, L (+H)
    }
    return bytes / 1024.0;
}

int usage_error(const std::string& m) {
    std::cerr
        << "tangent-accuracy: " << m
        << "\nusage: tangent-accuracy --out DIR [--size WxH] [--quick] [--scene PATH.gltf|glb]\n"
           "                        [--environment studio|none|PATH]\n";
    return 2;
}

struct Args {
    std::string out, scene_path;
    std::string environment = "studio";  // --environment: what lights a --scene besides its lights
    int width = 640, height = 360;
    bool quick = false;
};

bool parse_size(const std::string& v, int& width, int& height) {
    const auto x = v.find('x');
    auto num = [](std::string_view s, int& o) {
        auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), o);
        return ec == std::errc{} && p == s.data() + s.size() && o >= 16 && o <= 4096;
    };
    return x != std::string::npos && num(std::string_view(v).substr(0, x), width) &&
           num(std::string_view(v).substr(x + 1), height);
}

// The arguments, or the exit code when there is nothing to run (--help: 0, a bad flag: 2).
std::variant<Args, int> parse_args(int argc, char** argv) {
    Args a;
    bool size_given = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--help") {
            std::cout << "usage: tangent-accuracy --out DIR [--size WxH] [--quick] [--scene "
                         "PATH.gltf|glb] [--environment studio|none|PATH]\n";
            return 0;
        } else if (arg == "--quick") {
            a.quick = true;
        } else if ((arg == "--out" || arg == "--size" || arg == "--scene" ||
                    arg == "--environment") &&
                   i + 1 < argc) {
            const std::string v = argv[++i];
            if (arg == "--environment") {
                if (v.empty()) {
                    return usage_error("--environment: wants studio, none or an image's path");
                }
                a.environment = v;
            } else if (arg == "--scene") {
                a.scene_path = v;
            } else if (arg == "--out") {
                a.out = v;
            } else if (!parse_size(v, a.width, a.height)) {
                return usage_error("--size: '" + v + "' is not WIDTHxHEIGHT (16..4096)");
            } else {
                size_given = true;
            }
        } else {
            return usage_error("unknown or incomplete argument '" + arg + "'");
        }
    }
    if (a.out.empty()) {
        return usage_error("--out DIR is required");
    }
    if (a.quick && !size_given) {
        a.width = 320, a.height = 180;
    }
    return a;
}

Config baseline(const std::string& tier) {
    Config c;
    c.tier = tier;
    c.knob = "baseline";
    c.variant = "default";
    return c;
}

Config variant(Config c, const char* knob, std::string name) {
    c.knob = knob;
    c.variant = std::move(name);
    return c;
}

// dot3's own knobs: cube-map size, texture units, specular passes on 2 units, and on 8 the
// specular in one pass (kept in the combiners) against the paper's alpha pass and colour pass.
void dot3_sweep(const Config& c, bool quick, std::vector<Config>& out) {
    for (int n :
         quick ? std::vector<int>{8, 32, 128} : std::vector<int>{8, 16, 32, 64, 128, 256, 512}) {
        Config v = variant(c, "cube_map", "cube=" + std::to_string(n));
        v.cube = n;
        out.push_back(v);
    }
    for (int u : {2, 3, 4, 8}) {
        Config v = variant(c, "texture_units", "units=" + std::to_string(u));
        v.units = u;
        out.push_back(v);
    }
    for (int p : {1, 2, 4, 8}) {
        Config v = variant(c, "specular_passes", "units=2+passes=" + std::to_string(p));
        v.units = 2;
        v.max_passes = p;
        out.push_back(v);
    }
    for (const bool fused : {true, false}) {
        Config v = variant(c, "specular_pass", fused ? "one-pass" : "alpha-then-colour");
        v.fused_specular = fused;
        out.push_back(v);
    }
}

// The three-sphere sweep: per tier its baseline and every knob that trades accuracy for time.
std::vector<Config> sphere_sweep(bool quick) {
    std::vector<Config> out;
    for (const std::string t : {"perpixel", "dot3", "gouraud"}) {
        const Config c = baseline(t);
        out.push_back(c);
        for (int s :
             quick ? std::vector<int>{8, 32, 128} : std::vector<int>{8, 16, 32, 64, 128, 256}) {
            Config v = variant(c, "tessellation", "segments=" + std::to_string(s));
            v.segments = s;
            out.push_back(v);
        }
        if (t != "gouraud") {
            for (int r :
                 quick ? std::vector<int>{64, 512} : std::vector<int>{64, 128, 256, 512, 1024}) {
                Config v = variant(c, "normal_map_res",
                                   "texture=" + std::to_string(r) + "x" + std::to_string(r / 2));
                v.texture = r;
                out.push_back(v);
            }
            for (int b : quick ? std::vector<int>{4, 8} : std::vector<int>{4, 5, 6, 8}) {
                Config v = variant(c, "normal_map_bits", "bits=" + std::to_string(b));
                v.normal_bits = b;
                out.push_back(v);
            }
        }
        if (t == "dot3") {
            dot3_sweep(c, quick, out);
        }
        for (const bool packed : {true, false}) {  // memory against accuracy and time
            Config v = variant(c, "texture_compression", packed ? "s3tc" : "off");
            v.compress = packed;
            out.push_back(v);
        }
        for (int k = 0; k < 2; ++k) {
            Config v = variant(c, "pass_toggles", k == 0 ? "no-diffuse" : "no-specular");
            v.diffuse = k == 1;
            v.specular = k == 0;
            out.push_back(v);
        }
    }
    return out;
}

// A glTF scene's sweep: each tier's baseline, and dot3's cube map and unit extremes.
std::vector<Config> gltf_sweep() {
    std::vector<Config> out;
    for (const std::string t : {"perpixel", "dot3", "gouraud"}) {
        const Config c = baseline(t);
        out.push_back(c);
        if (t == "perpixel") {
            Config v = variant(c, "environment", "off");
            v.environment = false;
            out.push_back(v);
        }
        if (t == "dot3") {
            for (int n : {16, 512}) {
                Config v = variant(c, "cube_map", "cube=" + std::to_string(n));
                v.cube = n;
                out.push_back(v);
            }
            Config v = variant(c, "texture_units", "units=2");
            v.units = 2;
            out.push_back(v);
            Config whole = variant(c, "subdivision", "off");
            whole.subdivide = false;
            out.push_back(whole);
        }
    }
    return out;
}

// What every measurement shares: the context, the driver, the image size, the references.
struct Bench {
    Args args;
    tangent::HeadlessContext* ctx = nullptr;
    tangent::Capabilities caps;
    tangent::ThreeSphereScene scene = tangent::make_three_sphere_scene();
    int timing_frames = 24;
    int gl_errors = 0;
    std::map<std::pair<bool, bool>, tangent::Image8> references;
    std::shared_ptr<const tangent::EnvironmentCube> environment;  // a --scene's (null: none)

    const tangent::Image8& reference(bool d, bool s) {
        auto key = std::make_pair(d, s);
        if (!references.count(key)) {
            references[key] = tangent::render_reference(scene, args.width, args.height, d, s);
        }
        return references[key];
    }
    tangent::Result<std::unique_ptr<tangent::Renderer>> renderer(const Config& c) const {
        tangent::RendererDesc rd;
        rd.mask.technique = *tangent::parse_technique(c.tier, "tier").value();
        rd.mask.max_texture_units = c.units;
        rd.cube_map_size = c.cube;
        rd.max_specular_passes = c.max_passes;
        rd.compress_textures = c.compress;
        rd.dot3_fused_specular = c.fused_specular;
        rd.dot3_subdivide = c.subdivide;
        return tangent::Renderer::create(caps, rd);
    }
    // Renders `frame_at(f)` for the timing frames; the medians of frame and CPU-update ms.
    template <class FrameAt>
    void time(tangent::Renderer& r, FrameAt&& frame_at, Measured& m) {
        std::vector<double> ms, upd;
        for (int f = 0; f < timing_frames; ++f) {
            const tangent::FrameDesc fd = frame_at(f);
            const auto t0 = std::chrono::steady_clock::now();
            const tangent::FrameStats& st = r.render(fd);
            ctx->finish();
            ms.push_back(
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                    .count());
            upd.push_back(st.cpu_update_ms);
        }
        m.frame_ms = median(ms);
        m.cpu_update_ms = median(upd);
    }
};

void requantize_normal_maps(tangent::Renderer& r, const tangent::ThreeSphereDraw& draw, int bits) {
    for (tangent::MaterialHandle h : draw.materials) {
        tangent::MaterialDesc m = *r.material(h);
        if (m.normal_map) {
            m.normal_map = requantize(*m.normal_map, bits);
            (void)r.update_material(h, m);
        }
    }
}

tangent::Result<Measured> measure_spheres(Bench& b, const Config& c) {
    auto created = b.renderer(c);
    if (!created) {
        return tangent::Error{created.error()};
    }
    tangent::Renderer& r = **created;
    tangent::ThreeSphereDraw draw = tangent::add_three_spheres(r, b.scene, {c.segments, c.texture});
    if (c.normal_bits < 8) {
        requantize_normal_maps(r, draw, c.normal_bits);
    }
    Measured m;
    m.c = c;
    m.chosen = std::string(tangent::tier_name(r.material_tier(draw.materials[2])->tier));
    const int w = b.args.width, h = b.args.height;
    auto frame_at = [&](glm::dvec3 light) {
        draw.lights[0].position = light;
        tangent::FrameDesc fd = tangent::three_sphere_frame(b.scene, draw, w, h);
        fd.diffuse = c.diffuse;
        fd.specular = c.specular;
        return fd;
    };
    // Timing: the light orbits a little each frame, so every frame recomputes its vectors.
    const glm::dvec3 l0 = b.scene.light_position;
    b.time(
        r,
        [&](int f) {
            return frame_at(l0 + glm::dvec3(0.3 * std::sin(f * 0.7), 0.0, 0.3 * std::cos(f * 0.7)));
        },
        m);
    // Error at the reference light position.
    m.passes = r.render(frame_at(l0)).passes;
    m.image = b.ctx->read_pixels();
    b.gl_errors += int(tangent::drain_gl_errors().size());
    const tangent::PixelRect r0 = tangent::sphere_screen_rect(b.scene, 0, w, h);
    const tangent::PixelRect r2 = tangent::sphere_screen_rect(b.scene, 2, w, h);
    m.err = tangent::compare_images(m.image, b.reference(c.diffuse, c.specular), 0.1, r0.x0,
                                    std::min(r0.y0, r2.y0), r2.x1, std::max(r0.y1, r2.y1));
    m.memory_kib = memory_kib(c, m.chosen);
    return m;
}

// A glTF scene under one configuration, against the per-pixel CPU evaluation of the same meshes.
tangent::Result<Measured> measure_gltf(Bench& b, const tangent::GltfScene& gltf,
                                       const std::string& stem, const Config& c) {
    auto created = b.renderer(c);
    if (!created) {
        return tangent::Error{created.error()};
    }
    tangent::Renderer& r = **created;
    tangent::Scene graph;
    if (b.environment && c.environment) {
        auto env = r.add_environment(b.environment, b.args.environment);
        if (!env) {
            return tangent::Error{env.error()};
        }
        r.wait_for_environment(*env);  // every timed frame lit by it
        graph.set_environment(*env);
    }
    const tangent::GltfInstance inst = tangent::instantiate_gltf(gltf, r, graph);
    const int w = b.args.width, h = b.args.height;
    if (!inst.has_camera) {
        graph.set_camera_override(tangent::frame_bounds(inst.bounds, double(w) / h));
    }
    tangent::NodeHandle light;
    if (!inst.has_light) {
        light = graph.create_node({}, "accuracy light");
        (void)graph.set_light(light, {});
    }
    const glm::dvec3 c0 =
        inst.bounds.valid ? (inst.bounds.min + inst.bounds.max) * 0.5 : glm::dvec3(0.0);
    const double rad = inst.bounds.valid ? glm::length(inst.bounds.max - inst.bounds.min) : 2.0;
    auto frame_at = [&](double wobble) -> const tangent::FrameDesc& {
        if (graph.alive(light)) {
            (void)graph.set_world_position(
                light, c0 + glm::dvec3(rad * (0.6 + wobble), rad * 0.8, rad * 1.5));
        }
        graph.update();
        return graph.frame(w, h);
    };
    Measured m;
    m.scene = stem;
    m.c = c;
    b.time(
        r, [&](int f) { return frame_at(0.05 * std::sin(f * 0.7)); }, m);
    const tangent::FrameDesc& fd = frame_at(0.0);
    m.passes = r.render(fd).passes;
    m.image = b.ctx->read_pixels();
    b.gl_errors += int(tangent::drain_gl_errors().size());
    const auto prepared = r.environment(fd.environment);  // the frame's, as prepared
    tangent::FrameReferenceDesc rd;
    rd.environment = prepared.get();
    auto ref = tangent::render_frame_reference(
        fd, [&](tangent::MeshHandle mh) { return r.mesh(mh); },
        [&](tangent::MaterialHandle mh) { return r.material(mh); }, rd);
    if (!ref) {
        return tangent::Error{ref.error()};
    }
    m.err = tangent::compare_images(m.image, *ref, 0.1);
    m.chosen = fd.items.empty()
                   ? c.tier
                   : std::string(tangent::tier_name(r.material_tier(fd.items[0].material)->tier));
    if (c.knob == "baseline") {
        (void)tangent::save_image(*ref, b.args.out + "/" + stem + "_reference.png");
        (void)tangent::save_image(m.image, b.args.out + "/" + stem + "_" + c.tier + ".png");
    }
    return m;
}

// results.csv (exactly the DESIGN §9 columns) and details.csv.
void write_csv(const std::string& out, const std::vector<Measured>& results) {
    std::ofstream csv(out + "/results.csv");
    csv << "scene,technique,variant,rmse,psnr_db,max_abs_err,frame_ms_median,cpu_update_ms\n";
    for (const Measured& m : results) {
        char line[512];
        std::snprintf(line, sizeof line, "%s,%s,%s:%s,%.6f,%.3f,%.6f,%.4f,%.4f\n", m.scene.c_str(),
                      m.chosen.c_str(), m.c.knob.c_str(), m.c.variant.c_str(), m.err.rmse,
                      m.err.psnr_db, m.err.max_abs, m.frame_ms, m.cpu_update_ms);
        csv << line;
    }
    std::ofstream det(out + "/details.csv");
    det << "scene,technique,knob,variant,share_over_0.1,mean_abs_err,memory_kib,passes\n";
    for (const Measured& m : results) {
        det << m.scene << "," << m.chosen << "," << m.c.knob << "," << m.c.variant << ","
            << m.err.share_over << "," << m.err.mean_abs << "," << m.memory_kib << "," << m.passes
            << "\n";
    }
}

// Heat maps of the baseline of each tier: |error| x 16, inferno colour map.
void write_heat_maps(Bench& b, const std::vector<Measured>& results) {
    const int width = b.args.width, height = b.args.height;
    for (const Measured& m : results) {
        if (m.c.knob != "baseline" || m.scene != "three_spheres") {
            continue;
        }
        const tangent::Image8& ref = b.reference(true, true);
        OIIO::ImageSpec spec(width, height, 4, OIIO::TypeDesc::UINT8);
        OIIO::ImageBuf x(spec), y(spec);
        x.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, m.image.pixels.data());
        y.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::UINT8, ref.pixels.data());
        OIIO::ImageBuf diff =
            OIIO::ImageBufAlgo::absdiff(x, y, OIIO::ROI(0, width, 0, height, 0, 1, 0, 3));
        OIIO::ImageBuf lum = OIIO::ImageBufAlgo::channel_sum(diff, {1.0f / 3, 1.0f / 3, 1.0f / 3});
        OIIO::ImageBuf scaled = OIIO::ImageBufAlgo::mul(lum, 16.0f);
        OIIO::ImageBuf heat = OIIO::ImageBufAlgo::color_map(scaled, 0, "inferno");
        heat.write(b.args.out + "/heat_" + m.chosen + ".png", OIIO::TypeDesc::UINT8);
    }
}

// Pareto front: no other configuration is both faster and more accurate; by frame time.
std::vector<const Measured*> pareto_front(const std::vector<Measured>& results) {
    std::vector<const Measured*> front;
    for (const Measured& m : results) {
        bool dominated = false;
        for (const Measured& o : results) {
            dominated |= o.frame_ms <= m.frame_ms && o.err.rmse < m.err.rmse && &o != &m &&
                         (o.frame_ms < m.frame_ms || o.err.rmse < m.err.rmse);
        }
        if (!dominated) {
            front.push_back(&m);
        }
    }
    std::sort(front.begin(), front.end(),
              [](auto* a, auto* b) { return a->frame_ms < b->frame_ms; });
    return front;
}

// accuracy_vs_time.png: RMSE (y, log) against frame ms (x), one colour per tier, Pareto front.
void write_plot(const std::string& out, const std::vector<Measured>& results) {
    const int pw = 800, ph = 500, margin = 50;
    OIIO::ImageBuf plot(OIIO::ImageSpec(pw, ph, 3, OIIO::TypeDesc::UINT8));
    const float white[3] = {1, 1, 1};
    OIIO::ImageBufAlgo::fill(plot, white);
    double xmax = 0, ymin = 1e9, ymax = 0;
    for (const Measured& m : results) {
        xmax = std::max(xmax, m.frame_ms);
        ymin = std::min(ymin, std::max(m.err.rmse, 1e-4));
        ymax = std::max(ymax, std::max(m.err.rmse, 1e-4));
    }
    auto px = [&](double ms) { return margin + int((pw - 2 * margin) * ms / (xmax * 1.05)); };
    auto py = [&](double e) {
        const double t = (std::log10(std::max(e, 1e-4)) - std::log10(ymin * 0.8)) /
                         (std::log10(ymax * 1.25) - std::log10(ymin * 0.8));
        return ph - margin - int((ph - 2 * margin) * t);
    };
    const float axis[3] = {0.2f, 0.2f, 0.2f};
    OIIO::ImageBufAlgo::render_line(plot, margin, ph - margin, pw - margin, ph - margin, axis);
    OIIO::ImageBufAlgo::render_line(plot, margin, margin, margin, ph - margin, axis);
    const std::map<std::string, std::array<float, 3>> colours = {{"perpixel", {0.1f, 0.4f, 0.9f}},
                                                                 {"dot3", {0.9f, 0.5f, 0.1f}},
                                                                 {"gouraud", {0.2f, 0.7f, 0.2f}}};
    for (const Measured& m : results) {
        const auto& col = colours.at(m.chosen);
        const int x = px(m.frame_ms), y = py(m.err.rmse);
        OIIO::ImageBufAlgo::render_box(plot, x - 3, y - 3, x + 3, y + 3, col, true);
    }
    const std::vector<const Measured*> front = pareto_front(results);
    const float black[3] = {0, 0, 0};
    for (std::size_t k = 1; k < front.size(); ++k) {
        OIIO::ImageBufAlgo::render_line(plot, px(front[k - 1]->frame_ms),
                                        py(front[k - 1]->err.rmse), px(front[k]->frame_ms),
                                        py(front[k]->err.rmse), black);
    }
    // Legend swatches (text needs a font OpenImageIO may not find; the report names them).
    int ly = margin;
    for (const auto& [name, col] : colours) {
        OIIO::ImageBufAlgo::render_box(plot, pw - margin - 20, ly, pw - margin - 8, ly + 12, col,
                                       true);
        OIIO::ImageBufAlgo::render_text(plot, pw - margin - 110, ly + 11, name, 14, "", black);
        ly += 20;
    }
    plot.write(out + "/accuracy_vs_time.png");
}

void write_tables(std::ofstream& md, const std::vector<Measured>& results) {
    std::string knob;
    md.precision(4);
    for (const Measured& m : results) {
        if (m.scene + m.c.knob + m.c.tier != knob) {
            knob = m.scene + m.c.knob + m.c.tier;
            md << "\n## " << (m.scene == "three_spheres" ? "" : m.scene + ", ") << m.c.tier << ": "
               << m.c.knob << "\n\n| variant | tier | RMSE | PSNR dB | max | share > 0.1 "
               << "| frame ms | CPU update ms | memory KiB | passes "
                  "|\n|---|---|---|---|---|---|---|---|---|---|\n";
        }
        md << "| " << m.c.variant << " | " << m.chosen << " | " << m.err.rmse << " | "
           << std::setprecision(1) << m.err.psnr_db << std::setprecision(4) << " | "
           << m.err.max_abs << " | " << m.err.share_over << " | " << m.frame_ms << " | "
           << m.cpu_update_ms << " | " << std::setprecision(0) << m.memory_kib
           << std::setprecision(4) << " | " << m.passes << " |\n";
    }
}

// Conclusions, computed: per tier and knob, RMSE saved per extra ms from its cheapest to its most
// accurate setting, and the setting after which it improves by less than 5%.
void write_conclusions(std::ofstream& md, const std::vector<Measured>& results) {
    md << "\n## Conclusions\n\n";
    std::map<std::string, std::vector<const Measured*>> sweeps;
    for (const Measured& m : results) {
        if (m.c.knob != "baseline" && m.c.knob != "pass_toggles" && m.scene == "three_spheres") {
            sweeps[m.c.tier + " " + m.c.knob].push_back(&m);
        }
    }
    struct Buy {
        std::string what;
        double per_ms;
    };
    std::vector<Buy> buys;
    std::vector<std::string> free_wins;  // more accurate at no measurable extra time
    auto by_rmse = [](auto* a, auto* b) { return a->err.rmse < b->err.rmse; };
    for (auto& [name, v] : sweeps) {
        const Measured* worst = *std::max_element(v.begin(), v.end(), by_rmse);
        const Measured* best = *std::min_element(v.begin(), v.end(), by_rmse);
        const double dms = best->frame_ms - worst->frame_ms;
        const double de = worst->err.rmse - best->err.rmse;
        std::string stop = v.back()->c.variant;
        for (std::size_t k = 1; k < v.size(); ++k) {
            if (v[k - 1]->err.rmse - v[k]->err.rmse < 0.05 * v[k - 1]->err.rmse) {
                stop = v[k - 1]->c.variant;
                break;
            }
        }
        md << "- " << name << ": RMSE " << worst->err.rmse << " (" << worst->c.variant << ") -> "
           << best->err.rmse << " (" << best->c.variant << ") for " << std::showpos << dms
           << std::noshowpos << " ms; stops improving (< 5% per step) at " << stop << ".\n";
        const std::string what = name + " (" + worst->c.variant + " -> " + best->c.variant + ")";
        if (dms <= 0.05) {
            free_wins.push_back(what);
        } else {
            buys.push_back({what, de / dms});
        }
    }
    std::sort(buys.begin(), buys.end(),
              [](const Buy& a, const Buy& b) { return a.per_ms > b.per_ms; });
    if (!buys.empty()) {
        md << "\nMost accuracy per millisecond: " << buys.front().what << ", "
           << buys.front().per_ms << " RMSE per ms; then";
        for (std::size_t k = 1; k < buys.size() && k < 4; ++k) {
            md << (k > 1 ? ";" : "") << " " << buys[k].what << " " << buys[k].per_ms;
        }
        md << ".\n";
    }
    if (!free_wins.empty()) {
        md << "\nNo measurable time cost (within 0.05 ms, the timing noise here):";
        for (const std::string& w : free_wins) {
            md << " " << w << ";";
        }
        md << "\n";
    }
}

void write_report(const Bench& b, const std::vector<Measured>& results, double total_s) {
    std::ofstream md(b.args.out + "/report.md");
    md << "# What accuracy costs in time\n\n";
    md << "Three-sphere scene at " << b.args.width << "x" << b.args.height << " on `"
       << b.caps.renderer << "` (" << b.caps.version_string
       << "). Error: RMSE against the analytic reference over the spheres' rectangle, through "
          "OpenImageIO's `ImageBufAlgo::compare`; time: median of "
       << b.timing_frames << " frames closed with glFinish, the light moving each frame. "
       << results.size() << " configurations, " << std::fixed;
    md.precision(1);
    md << total_s << " s" << (b.args.quick ? " (--quick)" : "") << ", " << b.gl_errors
       << " GL errors.\n\n";
    md << "Plot: `accuracy_vs_time.png` (x: frame ms, y: RMSE on a log scale; blue perpixel, "
          "orange dot3, green "
          "gouraud; black line: Pareto front). Heat maps (|error| x 16): `heat_perpixel.png`, "
          "`heat_dot3.png`, "
          "`heat_gouraud.png`.\n\n";
    write_tables(md, results);
    write_conclusions(md, results);
}

// Every configuration of the sweeps, measured in order; false on the first failure (said).
bool measure_all(Bench& b, std::vector<Measured>& results) {
    const std::vector<Config> configs = sphere_sweep(b.args.quick);
    for (std::size_t i = 0; i < configs.size(); ++i) {
        const Config& c = configs[i];
        std::fprintf(stderr, "\r[%3zu/%3zu] %-8s %-16s %-22s", i + 1, configs.size(),
                     c.tier.c_str(), c.knob.c_str(), c.variant.c_str());
        auto m = measure_spheres(b, c);
        if (!m) {
            std::cerr << "\ntangent-accuracy: " << m.error() << "\n";
            return false;
        }
        results.push_back(std::move(m).value());
    }
    if (b.args.scene_path.empty()) {
        return true;
    }
    auto gltf = tangent::load_gltf(b.args.scene_path);
    if (!gltf) {
        std::cerr << "\ntangent-accuracy: --scene: " << gltf.error() << "\n";
        return false;
    }
    const std::string stem = std::filesystem::path(b.args.scene_path).stem().string();
    for (const Config& c : gltf_sweep()) {
        std::fprintf(stderr, "\r[%s] %-8s %-16s %-22s", stem.c_str(), c.tier.c_str(),
                     c.knob.c_str(), c.variant.c_str());
        auto m = measure_gltf(b, *gltf, stem, c);
        if (!m) {
            std::cerr << "\ntangent-accuracy: " << m.error() << "\n";
            return false;
        }
        results.push_back(std::move(m).value());
    }
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    auto parsed = parse_args(argc, argv);
    if (const int* rc = std::get_if<int>(&parsed)) {
        return *rc;
    }
    Bench b;
    b.args = std::get<Args>(parsed);
    b.timing_frames = b.args.quick ? 6 : 24;
    std::error_code ec;
    std::filesystem::create_directories(b.args.out, ec);
    auto ctx = tangent::HeadlessContext::create({b.args.width, b.args.height, true});
    if (!ctx) {
        std::cerr << "tangent-accuracy: " << ctx.error() << "\n";
        return 1;
    }
    b.ctx = ctx->get();
    b.caps = tangent::probe_capabilities();
    tangent::enable_gl_debug_output(b.caps);
    if (b.args.environment == "studio") {
        b.environment =
            std::make_shared<const tangent::EnvironmentCube>(tangent::studio_environment(128));
    } else if (b.args.environment != "none") {
        auto cube = tangent::load_environment(b.args.environment);
        if (!cube) {
            std::cerr << "tangent-accuracy: --environment: " << cube.error() << "\n";
            return 1;
        }
        b.environment = std::make_shared<const tangent::EnvironmentCube>(std::move(cube).value());
    }
    std::vector<Measured> results;
    const auto t_start = std::chrono::steady_clock::now();
    if (!measure_all(b, results)) {
        return 1;
    }
    const double total_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    std::fprintf(stderr, "\r%zu configurations in %.1f s%40s\n", results.size(), total_s, "");
    write_csv(b.args.out, results);
    write_heat_maps(b, results);
    write_plot(b.args.out, results);
    write_report(b, results, total_s);
    std::cout << "tangent-accuracy: wrote " << b.args.out
              << "/results.csv, report.md, accuracy_vs_time.png, heat_*.png\n";
    return b.gl_errors == 0 ? 0 : 1;
}
