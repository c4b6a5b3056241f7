// tangent-demo: the paper's three spheres (fig. 5) under an orbiting point light, or any glTF
// scene, windowed or headless, every material drawn by the best tier the (masked) driver allows.
// DESIGN §9 holds the flag contract.
#include "demo_options.hpp"

#include <tangent/gltf.hpp>
#include <tangent/mask.hpp>
#include <tangent/material_library.hpp>
#include <tangent/orbit_camera.hpp>
#include <tangent/panel.hpp>
#include <tangent/platform.hpp>
#include <tangent/report.hpp>
#include <tangent/three_spheres_draw.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

namespace {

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

// What is drawn: the built-in scene straight from its description, or a glTF scene through the
// scene graph, which culls and plans what each frame calls for.
struct Content {
    const tangent::GltfScene* gltf = nullptr;
    tangent::ThreeSphereScene spheres = tangent::make_three_sphere_scene();
    tangent::ThreeSphereDraw draw;
    tangent::Scene graph;
    tangent::GltfInstance instance;
    tangent::NodeHandle demo_light;                   // added when a glTF scene has no light
    std::optional<tangent::CameraDesc> scene_camera;  // the override a camera-less glTF gets
    glm::dvec3 centre{0.0};
    double radius = 1.0;

    void load(tangent::Renderer& renderer, const demo::Options& opt) {
        if (!gltf) {
            draw = tangent::add_three_spheres(renderer, spheres);
            return;
        }
        for (const std::string& w : gltf->warnings) {
            std::cerr << "tangent-demo: " << w << "\n";
        }
        instance = tangent::instantiate_gltf(*gltf, renderer, graph);
        if (instance.bounds.valid) {
            centre = (instance.bounds.min + instance.bounds.max) * 0.5;
            radius = std::max(1e-3, glm::length(instance.bounds.max - instance.bounds.min) * 0.5);
        }
        if (!instance.has_camera) {
            scene_camera = tangent::frame_bounds(instance.bounds, double(opt.width) / opt.height);
            graph.set_camera_override(scene_camera);
        }
        if (!instance.has_light) {
            std::cerr << "tangent-demo: " << opt.scene
                      << " has no lights; adding an orbiting point light\n";
            demo_light = graph.create_node({}, "demo light");
            (void)graph.set_light(demo_light, {});
        }
    }

    // The camera the scene starts with (an orbit camera takes over once the user drags or zooms).
    tangent::CameraDesc initial_camera(int w, int h) {
        if (!gltf) {
            return tangent::three_sphere_frame(spheres, draw, w, h).camera;
        }
        graph.update();
        return graph.frame(w, h).camera;
    }
    double orbit_distance() const {
        return gltf ? 3.0 * radius : glm::length(spheres.eye - spheres.target);
    }

    // The lights as the panel shows them.
    std::vector<tangent::PanelLight> panel_lights() const {
        std::vector<tangent::PanelLight> out;
        if (!gltf) {
            for (const tangent::LightDesc& l : draw.lights) {
                out.push_back({"orbiting light", l.kind == tangent::LightKind::Point, l.position,
                               l.color, l.intensity});
            }
            return out;
        }
        for (const tangent::NodeHandle n : graph.light_nodes()) {
            const tangent::SceneLight l = *graph.light(n);
            const glm::dmat4 w = *graph.world(n);
            out.push_back({*graph.name(n), l.kind == tangent::LightKind::Point, glm::dvec3(w[3]),
                           l.color, l.intensity});
        }
        return out;
    }
    // Applies the panel's light edits (colour, intensity, position: moves the light's node).
    void set_lights(const std::vector<tangent::PanelLight>& edited) {
        if (!gltf) {
            for (std::size_t i = 0; i < edited.size() && i < draw.lights.size(); ++i) {
                draw.lights[i].color = edited[i].color;
                draw.lights[i].intensity = edited[i].intensity;
                draw.lights[i].position = edited[i].position;
            }
            return;
        }
        const auto nodes = graph.light_nodes();
        for (std::size_t i = 0; i < edited.size() && i < nodes.size(); ++i) {
            tangent::SceneLight l = *graph.light(nodes[i]);
            l.color = edited[i].color;
            l.intensity = edited[i].intensity;
            (void)graph.set_light(nodes[i], l);
            // World = parent * local, so the local translation that puts it at `position` is
            // parent^-1 * position, with parent = world * local^-1.
            glm::dmat4 local = *graph.local(nodes[i]);
            const glm::dmat4 parent = *graph.world(nodes[i]) * glm::inverse(local);
            local[3] = glm::inverse(parent) * glm::dvec4(edited[i].position, 1.0);
            (void)graph.set_matrix(nodes[i], local);
        }
        graph.update();
    }

    // Moves the orbiting light to `angle` (the built-in light, or the one the demo added).
    void orbit_light(double angle) {
        if (!gltf) {
            const glm::dvec3 l0 = spheres.light_position;
            const double r = std::hypot(l0.x, l0.z), a0 = std::atan2(l0.x, l0.z);
            draw.lights[0].position = {r * std::sin(a0 + angle), l0.y, r * std::cos(a0 + angle)};
        } else if (graph.alive(demo_light)) {
            const double r = 2.0 * radius;
            (void)graph.set_trs(
                demo_light,
                tangent::Trs{centre + glm::dvec3(r * std::sin(angle), radius, r * std::cos(angle)),
                             {1, 0, 0, 0},
                             {1, 1, 1}});
        }
    }

    tangent::FrameDesc frame(int w, int h, const std::optional<tangent::CameraDesc>& camera) {
        if (!gltf) {
            tangent::FrameDesc f = tangent::three_sphere_frame(spheres, draw, w, h);
            if (camera) {
                f.camera = *camera;
            }
            return f;
        }
        graph.set_camera_override(camera ? camera : scene_camera);
        graph.update();
        return graph.frame(w, h);
    }
};

// Where the material files live: --materials, else beside a glTF scene, else the shipped
// assets/materials (looked up from the working directory, then the source tree).
std::filesystem::path materials_dir(const demo::Options& opt) {
    if (!opt.materials.empty()) {
        return opt.materials;
    }
    if (!opt.scene.empty()) {
        return std::filesystem::path(opt.scene).parent_path() / "materials";
    }
    std::error_code ec;
    if (std::filesystem::is_directory("assets/materials", ec)) {
        return "assets/materials";
    }
    return std::filesystem::path(TANGENT_ASSETS_DIR) / "materials";
}

// Pixels on the left that the open panel covers (at most 60% of the view).
double panel_inset(const tangent::Panel* panel, const tangent::PanelState& ui, int width) {
    if (!panel || !ui.visible) {
        return 0.0;
    }
    const auto r = panel->widget("window");
    return r ? std::clamp(r->max.x + 10.0, 0.0, 0.6 * width) : 0.0;
}

int run(const demo::Options& opt, const tangent::GltfScene* gltf) {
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
    tangent::RendererDesc rd;
    rd.mask = opt.mask;
    auto created = tangent::Renderer::create(supported, rd);
    if (!created) {
        std::cerr << "tangent-demo: " << created.error() << "\n";
        return 1;
    }
    tangent::Renderer& renderer = **created;
    Content content;
    content.gltf = gltf;
    content.load(renderer, opt);

    // Material files: applied now when they exist, watched while the demo runs, saved from the
    // panel. A file that fails to load is reported and the scene's material stays.
    tangent::MaterialLibrary library;
    library.bind_all(renderer, materials_dir(opt));
    for (const std::string& line : library.take_log()) {
        std::cerr << "tangent-demo: " << line << "\n";
    }

    std::unique_ptr<tangent::Panel> panel;
    const bool want_panel = opt.panel.value_or(!headless);
    if (want_panel) {
        tangent::PanelDesc pd;
        pd.glfw_window = window ? window->native_handle() : nullptr;
        auto p = tangent::Panel::create(pd);
        if (!p) {
            std::cerr << "tangent-demo: " << p.error() << "\n";
            return 1;
        }
        panel = std::move(p).value();
    }
    tangent::PanelState ui;
    ui.diffuse = opt.diffuse;
    ui.specular = opt.specular;
    ui.lights = content.panel_lights();
    if (!opt.select.empty()) {
        bool found = false;
        for (std::size_t i = 0; i < renderer.material_count(); ++i) {
            if (renderer.material(renderer.material_at(i))->name == opt.select) {
                ui.selected = i;
                found = true;
            }
        }
        if (!found) {
            std::cerr << "tangent-demo: --select: no material named '" << opt.select << "'\n";
            return 2;
        }
    }

    auto print_log = [&] {
        for (const std::string& line : renderer.take_log()) {
            (headless ? std::cout : std::cerr) << line << "\n";
        }
        if (panel) {
            for (const std::string& line : panel->take_log()) {
                std::cerr << "tangent-demo: " << line << "\n";
            }
        }
    };
    print_log();

    const int frames = opt.frames.value_or(headless ? 120 : 0);  // 0: until the window closes
    std::vector<double> frame_ms;
    std::vector<double> panel_ms;  // CPU time of the panel (widgets, file polling, draw calls)
    tangent::FrameStats stats;
    std::vector<tangent::MaterialHandle> last_items;
    std::vector<std::string> gl_errors;
    tangent::Image8 last;
    // The orbit camera starts where the scene's camera is and takes over on the first drag/zoom.
    tangent::OrbitCamera orbit = tangent::OrbitCamera::from_camera(
        content.initial_camera(opt.width, opt.height), content.orbit_distance());
    bool orbiting = false;  // the user has dragged or zoomed
    double angle = 0.0;
    auto previous = std::chrono::steady_clock::now();
    for (int f = 0; frames == 0 || f < frames; ++f) {
        if (window && (window->should_close() || ui.quit)) {
            break;
        }
        const auto start = std::chrono::steady_clock::now();
        const double dt = std::chrono::duration<double>(start - previous).count();
        previous = start;
        // The light orbits while "animate" is on; headless runs step per frame so images repeat.
        if (ui.animate_lights && f > 0) {
            angle += headless ? 0.05 : std::min(dt, 0.1) * 0.8;
        }
        if (ui.animate_lights) {
            content.orbit_light(angle);
        }
        const int w = window ? window->framebuffer_width() : opt.width;
        const int h = window ? window->framebuffer_height() : opt.height;
        const double aspect = double(w) / std::max(h, 1);
        std::optional<tangent::CameraDesc> view;
        if (orbiting) {
            view = orbit.camera(aspect);
        }
        // With the panel open the scene is drawn into the part of the view beside it: an
        // off-centre projection, so picking and culling see the same camera.
        const double inset = panel_inset(panel.get(), ui, w);
        if (inset > 0.0) {
            if (!view) {
                view = orbit.camera(aspect);
            }
            const double k = (double(w) - inset) / double(w);
            view->projection = glm::translate(glm::dmat4(1.0), glm::dvec3(inset / w, 0.0, 0.0)) *
                               glm::scale(glm::dmat4(1.0), glm::dvec3(k, k, 1.0)) *
                               view->projection;
        }
        tangent::FrameDesc frame = content.frame(w, h, view);
        frame.diffuse = ui.diffuse;
        frame.specular = ui.specular;
        stats = renderer.render(frame);
        last_items.clear();
        for (const tangent::DrawItem& item : frame.items) {
            last_items.push_back(item.material);
        }
        if (panel) {
            if (ui.animate_lights) {
                ui.lights = content.panel_lights();
            }
            const auto panel_start = std::chrono::steady_clock::now();
            panel->frame(renderer, ui, frame, stats, frame_ms.empty() ? 0.0 : frame_ms.back(),
                         &library);
            panel_ms.push_back(std::chrono::duration<double, std::milli>(
                                   std::chrono::steady_clock::now() - panel_start)
                                   .count());
            if (ui.lights_edited) {
                content.set_lights(ui.lights);
            }
            const tangent::ViewInput in = panel->view_input();
            if (in.drag != glm::dvec2(0.0) || in.wheel != 0.0) {
                orbit.rotate(in.drag.x, in.drag.y, h);
                orbit.zoom(in.wheel);
                orbiting = true;
            }
        } else {
            for (const std::string& line : library.poll(renderer)) {
                std::cerr << "tangent-demo: " << line << "\n";
            }
        }
        print_log();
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
            offscreen->finish();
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
        for (std::size_t i = 0; i < renderer.material_count(); ++i) {
            const tangent::MaterialHandle mh = renderer.material_at(i);
            std::printf("material %-16s %-8s %s\n", renderer.material(mh)->name.c_str(),
                        std::string(tangent::tier_name(renderer.material_tier(mh)->tier)).c_str(),
                        renderer.material_tier(mh)->reason.c_str());
        }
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
            {"active", nlohmann::json::parse(tangent::capabilities_json(renderer.active()))}};
        nlohmann::json materials = nlohmann::json::array();
        for (std::size_t i = 0; i < renderer.material_count(); ++i) {
            const tangent::MaterialHandle mh = renderer.material_at(i);
            const tangent::TierChoice* c = renderer.material_tier(mh);
            int passes = 0;  // over the last frame's items drawn with it
            for (std::size_t k = 0; k < last_items.size() && k < stats.item_passes.size(); ++k) {
                passes += last_items[k].index == mh.index ? stats.item_passes[k] : 0;
            }
            materials.push_back({{"name", renderer.material(mh)->name},
                                 {"technique", tangent::tier_name(c->tier)},
                                 {"reason", c->reason},
                                 {"passes", passes}});
        }
        r["materials"] = materials;
        r["frame_ms"] = {{"median", median}, {"p95", p95}};
        r["fps"] = median > 0.0 ? 1000.0 / median : 0.0;
        r["frames"] = frame_ms.size();
        r["size"] = {{"width", opt.width}, {"height", opt.height}};
        r["headless"] = headless;
        r["panel"] = panel != nullptr;
        const glm::dvec3 eye = orbit.eye();
        r["camera"] = {
            {"orbited", orbiting}, {"eye", {eye.x, eye.y, eye.z}}, {"distance", orbit.distance}};
        if (panel) {
            r["panel_ms"] = {{"median", percentile(panel_ms, 0.5)},
                             {"p95", percentile(panel_ms, 0.95)}};
        }
        nlohmann::json files = nlohmann::json::array();
        for (std::size_t i = 0; i < library.watcher().size(); ++i) {
            const tangent::MaterialBinding& b = library.watcher().at(i);
            files.push_back({{"path", b.path}, {"loaded", b.from_file}, {"error", b.error}});
        }
        r["material_files"] = files;
        r["material_reloads"] = library.watcher().reloads();
        r["stats"] = {{"passes", stats.passes},
                      {"passes_per_tier",
                       {{"gouraud", stats.passes_per_tier[0]},
                        {"dot3", stats.passes_per_tier[1]},
                        {"perpixel", stats.passes_per_tier[2]}}},
                      {"vertices_updated", stats.vertices_updated},
                      {"half_vectors_updated", stats.half_vectors_updated},
                      {"pairs_recomputed", stats.pairs_recomputed},
                      {"pairs_reused", stats.pairs_reused},
                      {"cpu_ms", stats.cpu_ms},
                      {"gpu_ms", stats.gpu_ms},
                      {"cpu_update_ms", stats.cpu_update_ms}};
        if (gltf) {
            const tangent::SceneStats& ss = content.graph.stats();
            r["scene"] = {{"path", opt.scene},
                          {"nodes", ss.nodes},
                          {"nodes_visible", ss.nodes_visible},
                          {"nodes_culled", ss.nodes_culled},
                          {"lights", ss.lights},
                          {"lights_used", ss.lights_used},
                          {"pairs_planned", ss.pairs_planned}};
        }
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
        auto gltf = tangent::load_gltf(opt.scene);
        if (!gltf) {
            std::cerr << "tangent-demo: --scene: " << gltf.error() << "\n";
            return 1;
        }
        return run(opt, &gltf.value());
    }
    return run(opt, nullptr);
}
