// tangent-demo: the paper's three spheres (fig. 5) under an orbiting point light, or any glTF
// scene, windowed or headless, every material drawn by the best tier the (masked) driver allows.
// DESIGN §9 holds the flag contract. A host as a game would write one: it owns the context, the
// scene graph and the panel, polls the material files in one place and applies the panel's edits
// before each frame.
#include "content.hpp"
#include "demo_options.hpp"

#include <tangent/mask.hpp>
#include <tangent/material_library.hpp>
#include <tangent/orbit_camera.hpp>
#include <tangent/panel.hpp>
#include <tangent/platform.hpp>
#include <tangent/process_memory.hpp>
#include <tangent/report.hpp>
#include <tangent/texture_io.hpp>
#include <tangent/workarounds.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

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

tangent::ReportTiming timing(const std::vector<double>& v) {
    return {percentile(v, 0.5), percentile(v, 0.95)};
}

// Frames left out of the timing: the first ones upload textures and buffers and build programs.
// A fifth of the run, at most 10 (none of a one-frame run).
std::size_t warmup_frames(std::size_t frames) {
    return std::min<std::size_t>(10, frames / 5);
}

// After the warm-up.
tangent::ReportTiming steady_timing(const std::vector<double>& v) {
    const std::size_t skip = warmup_frames(v.size());
    return timing(std::vector<double>(v.begin() + std::ptrdiff_t(skip), v.end()));
}

// Resident memory when main() starts: the libraries mapped and their static initializers run
// (OpenImageIO's closure alone is 125 MB here), before any context or asset.
std::size_t startup_rss_bytes = 0;
std::size_t loaded_rss_bytes = 0;  // once the --scene file is loaded (before any context)
bool heap_trim_applied = false;    // apply_llvmpipe_heap_trim: return the heap after uploads

// Where the material files live: --materials, else beside a glTF scene, else the shipped
// assets/materials (looked up from the working directory, then the source tree).
std::filesystem::path materials_dir(const demo::Options& opt) {
    if (!opt.materials.empty()) {
        return opt.materials;
    }
    if (!opt.scene.empty() && !opt.crowd) {
        return std::filesystem::path(opt.scene).parent_path() / "materials";
    }
    std::error_code ec;
    if (std::filesystem::is_directory("assets/materials", ec)) {
        return "assets/materials";
    }
    return std::filesystem::path(TANGENT_ASSETS_DIR) / "materials";
}

bool disabled(const demo::Options& opt, std::string_view workaround) {
    const auto& d = opt.disabled_workarounds;
    return std::find(d.begin(), d.end(), workaround) != d.end();
}

// The GL context the demo owns: a window when a display exists, else an offscreen one.
struct Surface {
    std::unique_ptr<tangent::HeadlessContext> offscreen;
    std::unique_ptr<tangent::Window> window;

    static tangent::Result<Surface> open(const demo::Options& opt, bool headless) {
        Surface s;
        if (headless) {
            tangent::HeadlessDesc d{opt.width, opt.height, true};
            d.profile = opt.profile.value_or(tangent::GlProfile::Compatibility);
            auto c = tangent::HeadlessContext::create(d);
            if (!c) {
                return tangent::Error{c.error()};
            }
            s.offscreen = std::move(c).value();
        } else {
            tangent::WindowDesc d{opt.width, opt.height, "Tangent — bump mapping demo"};
            d.profile = opt.profile.value_or(tangent::GlProfile::Compatibility);
            auto w = tangent::Window::create(d);
            if (!w) {
                return tangent::Error{w.error()};
            }
            s.window = std::move(w).value();
        }
        return s;
    }
    int width(const demo::Options& opt) const {
        return window ? window->framebuffer_width() : opt.width;
    }
    int height(const demo::Options& opt) const {
        return window ? window->framebuffer_height() : opt.height;
    }
    tangent::Image8 read() const {
        return window ? window->read_pixels() : offscreen->read_pixels();
    }
    void present() {
        if (window) {
            window->swap_buffers();
            window->poll_events();
        } else {
            offscreen->finish();
        }
    }
};

// The host's frame loop and what it measured.
class Demo {
  public:
    Demo(const demo::Options& opt, bool headless, Surface& surface, tangent::Renderer& renderer,
         demo::Content& content, tangent::MaterialLibrary& library, tangent::Panel* panel)
        : opt_(opt),
          headless_(headless),
          surface_(surface),
          renderer_(renderer),
          content_(content),
          library_(library),
          panel_(panel),
          orbit_(tangent::OrbitCamera::from_camera(content.initial_camera(opt.width, opt.height),
                                                   content.orbit_distance())) {
        ui_.diffuse = opt.diffuse;
        ui_.specular = opt.specular;
        ui_.ambient = opt.ambient;
        // The scene carries them into every frame; the panel edits them there.
        content.scene().set_passes(opt.diffuse, opt.specular);
        content.scene().set_ambient(opt.ambient);
        ui_.clock_end = content.animation_length();
        ui_.playing = opt.animate && ui_.clock_end > 0.0;
        ui_.lights = tangent::panel_lights(content.scene());
    }

    // --select: the material the panel opens on. False when no material has that name.
    bool select(const std::string& name) {
        for (std::size_t i = 0; i < renderer_.material_count(); ++i) {
            if (renderer_.material(renderer_.material_at(i))->name == name) {
                ui_.selected = i;
                return true;
            }
        }
        return name.empty();
    }

    // Frames until `frames` are drawn (0: until the window closes).
    void run(int frames) {
        print_log();
        for (int f = 0; frames == 0 || f < frames; ++f) {
            if (surface_.window && (surface_.window->should_close() || ui_.quit)) {
                break;
            }
            step(f, frames == 0 || f == frames - 1);
        }
    }

    tangent::RunReport report(const tangent::Capabilities& supported) const;
    void print_summary(const tangent::Capabilities& supported) const;
    const tangent::Image8& last_image() const { return last_; }
    const std::vector<std::string>& gl_errors() const { return gl_errors_; }

  private:
    void step(int f, bool last_frame);
    std::optional<tangent::CameraDesc> view_camera(int w, int h);
    double posed_ = -1.0;  // the scene clock the glTF animation was last posed at
    void panel_frame(const tangent::FrameDesc& frame, int h);
    void measure_accuracy(const tangent::FrameDesc& frame);
    void print_log();

    const demo::Options& opt_;
    bool headless_;
    Surface& surface_;
    tangent::Renderer& renderer_;
    demo::Content& content_;
    tangent::MaterialLibrary& library_;
    tangent::Panel* panel_;
    tangent::PanelState ui_;
    tangent::OrbitCamera orbit_;  // starts on the scene's camera, takes over on the first drag
    bool orbiting_ = false;       // the user has dragged or zoomed
    double angle_ = 0.0;
    Clock::time_point previous_ = Clock::now();
    std::vector<double> frame_ms_, panel_ms_;
    std::vector<tangent::RunReport::MemorySample> memory_;  // after each tenth of a counted run
    tangent::FrameStats stats_;
    std::vector<tangent::MaterialHandle> last_items_;
    std::vector<std::string> gl_errors_;
    tangent::Image8 last_;
    std::set<std::string> logged_;  // lines printed, so the summary says each tier line once
    bool compare_pending_ = false;  // the panel's "Compare tiers", run before the next frame
    std::optional<tangent::FrameAccuracy> accuracy_;
    std::optional<std::string> accuracy_error_;
};

// With the panel open the scene is drawn into the part of the view beside it: an off-centre
// projection (at most 60% of the view given to the panel), so picking and culling see the same
// camera.
std::optional<tangent::CameraDesc> Demo::view_camera(int w, int h) {
    const double aspect = double(w) / std::max(h, 1);
    std::optional<tangent::CameraDesc> view;
    if (orbiting_) {
        view = orbit_.camera(aspect);
    }
    const auto rect = panel_ && ui_.visible ? panel_->widget("window") : std::nullopt;
    const double inset = rect ? std::clamp(rect->max.x + 10.0, 0.0, 0.6 * w) : 0.0;
    if (inset > 0.0) {
        if (!view) {
            view = orbit_.camera(aspect);
        }
        const double k = (double(w) - inset) / double(w);
        view->projection = glm::translate(glm::dmat4(1.0), glm::dvec3(inset / w, 0.0, 0.0)) *
                           glm::scale(glm::dmat4(1.0), glm::dvec3(k, k, 1.0)) * view->projection;
    }
    return view;
}

void Demo::step(int f, bool last_frame) {
    const auto start = Clock::now();
    const double dt = std::chrono::duration<double>(start - previous_).count();
    previous_ = start;
    // The light orbits while "animate" is on; headless runs step per frame so images repeat.
    if (ui_.animate_lights && f > 0) {
        angle_ += headless_ ? 0.05 : std::min(dt, 0.1) * 0.8;
    }
    if (ui_.animate_lights) {
        content_.orbit_light(angle_);
    }
    content_.animate(std::uint64_t(f));
    if (ui_.clock_end > 0.0) {
        if (ui_.playing && f > 0) {
            ui_.clock =
                std::fmod(ui_.clock + (headless_ ? 1.0 / 60.0 : std::min(dt, 0.1)), ui_.clock_end);
        }
        if (ui_.clock != posed_) {  // a paused, unscrubbed clock moves nothing
            content_.pose(ui_.clock);
            posed_ = ui_.clock;
        }
    }
    const int w = surface_.width(opt_), h = surface_.height(opt_);
    tangent::FrameDesc frame = content_.frame(w, h, view_camera(w, h));
    if (compare_pending_ && panel_) {
        // Draws the view in every tier into the back buffer, then the frame below draws over it.
        panel_->set_tier_comparison(tangent::compare_tiers(renderer_, frame));
        compare_pending_ = false;
    }
    const std::size_t texture_bytes = stats_.texture_bytes;
    stats_ = renderer_.render(frame);
    if (heap_trim_applied && stats_.texture_bytes != texture_bytes) {
        tangent::return_freed_heap();  // what the uploads decoded and freed, kept by the trim
    }
    // --accuracy: the last frame (every 120th in a window run until closed) against its reference.
    if (opt_.accuracy && (opt_.frames ? last_frame : f % 120 == 0)) {
        measure_accuracy(frame);
    }
    last_items_.clear();
    for (const tangent::DrawItem& item : frame.items) {
        last_items_.push_back(item.material);
    }
    for (const std::string& line : library_.poll(renderer_)) {  // the one place files are polled
        std::cerr << "tangent-demo: " << line << "\n";
    }
    if (panel_) {
        panel_frame(frame, h);
    }
    print_log();
    // Without a frame count the last frame is unknown until the window closes, so a windowed
    // --screenshot then reads back every frame (a cost paid only when asked for).
    if (last_frame && !opt_.screenshot.empty()) {
        last_ = surface_.read();
    }
    surface_.present();
    for (std::string& e : tangent::drain_gl_errors()) {
        gl_errors_.push_back("frame " + std::to_string(f) + ": " + e);
    }
    frame_ms_.push_back(ms_since(start));
    if (opt_.frames && *opt_.frames >= 10 && (f + 1) % (*opt_.frames / 10) == 0) {
        memory_.push_back({std::size_t(f + 1), tangent::process_status_bytes("RssAnon"),
                           renderer_.live_gl_objects().total()});
    }
}

// The panel draws over the frame; its edits are applied now, before the next frame.
void Demo::panel_frame(const tangent::FrameDesc& frame, int h) {
    const auto start = Clock::now();
    const tangent::PanelEdits edits = panel_->draw(
        renderer_, ui_, frame, stats_, frame_ms_.empty() ? 0.0 : frame_ms_.back(), &library_);
    // With the scene: light edits land on its light nodes, and ui_.lights is read back from it.
    panel_->note(tangent::apply_panel_edits(edits, renderer_, ui_, &library_, &content_.scene()));
    compare_pending_ = compare_pending_ || edits.compare_tiers;
    panel_ms_.push_back(ms_since(start));
    const tangent::ViewInput in = panel_->view_input();
    if (in.drag != glm::dvec2(0.0) || in.wheel != 0.0) {
        orbit_.rotate(in.drag.x, in.drag.y, h);
        orbit_.zoom(in.wheel);
        orbiting_ = true;
    }
}

void Demo::measure_accuracy(const tangent::FrameDesc& frame) {
    const auto snapshot = tangent::snapshot_frame(renderer_, frame);
    const tangent::Image8 drawn = tangent::read_framebuffer(frame.width, frame.height);
    auto a = tangent::measure_frame_accuracy(*snapshot, drawn, tangent::kAccuracyWidth,
                                             tangent::accuracy_height(frame));
    if (a) {
        accuracy_ = std::move(a).value();
        accuracy_error_.reset();
    } else {
        accuracy_error_ = a.error();
    }
}

void Demo::print_log() {
    for (const std::string& line : renderer_.take_log()) {
        (headless_ ? std::cout : std::cerr) << line << "\n";
        logged_.insert(line);
    }
    if (panel_) {
        for (const std::string& line : panel_->take_log()) {
            std::cerr << "tangent-demo: " << line << "\n";
        }
    }
}

void Demo::print_summary(const tangent::Capabilities& supported) const {
    for (std::size_t i = 0; i < renderer_.material_count(); ++i) {
        const tangent::MaterialHandle mh = renderer_.material_at(i);
        // The reason only where the log has not said this very choice already.
        const std::string& name = renderer_.material(mh)->name;
        const tangent::TierChoice& c = *renderer_.material_tier(mh);
        const bool said = logged_.count(tangent::describe_choice(name, c)) != 0;
        std::printf("material %-16s %-8s %s\n", name.c_str(),
                    std::string(tangent::tier_name(c.tier)).c_str(),
                    said ? "(as above)" : c.reason.c_str());
    }
    const tangent::ReportTiming t = steady_timing(frame_ms_);
    std::printf("frames %zu  frame_ms median %.3f  p95 %.3f  after %zu warm-up  (%s)\n",
                frame_ms_.size(), t.median, t.p95, warmup_frames(frame_ms_.size()),
                supported.renderer.c_str());
    std::printf(
        "draw_calls %d  triangles %zu  lod_items %zu  bytes_uploaded %zu  buffer_bytes %zu  "
        "render cpu %.3f ms (in draw calls %.3f, own %.2f us per draw)\n",
        stats_.draw_calls, stats_.triangles, stats_.lod_items, stats_.bytes_uploaded,
        stats_.buffer_bytes, stats_.cpu_ms, stats_.draw_call_ms, stats_.own_us_per_draw());
}

tangent::RunReport Demo::report(const tangent::Capabilities& supported) const {
    tangent::RunReport r;
    r.supported = supported;
    r.active = renderer_.active();
    std::set<const tangent::Image8*> images;  // shared images counted once
    std::set<const void*> sources;            // ImageSource::held_id
    for (std::size_t i = 0; i < renderer_.material_count(); ++i) {
        const tangent::MaterialHandle mh = renderer_.material_at(i);
        tangent::ReportMaterial m{renderer_.material(mh)->name, renderer_.material_tier(mh)->tier,
                                  renderer_.material_tier(mh)->reason, 0};
        for (std::size_t k = 0; k < last_items_.size() && k < stats_.item_passes.size(); ++k) {
            m.passes += last_items_[k].index == mh.index ? stats_.item_passes[k] : 0;
        }
        const tangent::MaterialDesc& d = *renderer_.material(mh);
        if (d.pbr && d.resolved_from) {  // resolve_pbr's maps replaced the diffuse and specular
            for (const tangent::MapImage* img : {&d.diffuse_texture, &d.specular_texture}) {
                m.baked_bytes += std::size_t(img->width()) * img->height() * img->channels();
            }
        }
        r.materials.push_back(std::move(m));
        std::vector<const tangent::Image8*> held;  // a map released after its upload holds none
        std::vector<const tangent::ImageSource*> sourced;
        for (const tangent::MapImage* map : d.maps()) {
            held.push_back(map->resident());
            sourced.push_back(map->source());
        }
        if (d.pbr) {
            held.insert(held.end(), {d.pbr->base_texture.get(), d.pbr->metal_rough_texture.get()});
            sourced.insert(sourced.end(),
                           {d.pbr->base_source.get(), d.pbr->metal_rough_source.get()});
        }
        for (const auto* img : held) {
            if (img && images.insert(img).second) {
                r.image_bytes += img->pixels.size();
            }
        }
        for (const auto* src : sourced) {
            if (src && sources.insert(src->held_id()).second) {
                r.image_source_bytes += src->encoded_bytes();
            }
        }
    }
    r.frame_ms = steady_timing(frame_ms_);
    r.frames = frame_ms_.size();
    r.warmup_frames = warmup_frames(frame_ms_.size());
    r.first_frame_ms = frame_ms_.empty() ? 0.0 : frame_ms_.front();
    r.peak_rss_bytes = tangent::process_status_bytes("VmHWM");
    r.startup_rss_bytes = startup_rss_bytes;
    r.loaded_rss_bytes = loaded_rss_bytes;
    r.rss_anon_bytes = tangent::process_status_bytes("RssAnon");
    r.rss_file_bytes = tangent::process_status_bytes("RssFile");
    r.memory_samples = memory_;
    r.width = opt_.width;
    r.height = opt_.height;
    r.headless = headless_;
    r.panel = panel_ != nullptr;
    if (panel_) {
        r.panel_ms = timing(panel_ms_);
    }
    r.camera = tangent::ReportCamera{orbiting_, orbit_.eye(), orbit_.distance};
    for (std::size_t i = 0; i < library_.watcher().size(); ++i) {
        const tangent::MaterialBinding& b = library_.watcher().at(i);
        r.material_files.push_back({b.path, b.from_file, b.error});
    }
    r.material_reloads = library_.watcher().reloads();
    r.stats = stats_;
    if (!opt_.scene.empty()) {
        r.scene_path = opt_.scene;
        r.scene = content_.stats();
    }
    if (const tangent::GltfScene* g = content_.gltf()) {
        r.gltf_extensions =
            tangent::RunReport::GltfExtensions{g->extensions_used, g->extensions_ignored};
    }
    r.gl_errors = gl_errors_;
    r.accuracy = accuracy_;
    r.accuracy_error = accuracy_error_;
    if (const auto env = renderer_.environment(content_.scene().environment())) {
        r.environment = tangent::ReportEnvironment{env->name, env->sh_ms, env->prefilter_ms,
                                                   int(env->reflection.levels.size())};
    }
    for (const tangent::Workaround& w : tangent::known_workarounds()) {
        r.workarounds.push_back(
            {std::string(w.name), std::string(w.reason), !disabled(opt_, w.name)});
    }
    return r;
}

// The screenshot, the report and the GL errors: 1 when any of them failed.
int write_outputs(const demo::Options& opt, const Demo& demo,
                  const tangent::Capabilities& supported) {
    int rc = 0;
    if (!opt.screenshot.empty() && demo.last_image().width > 0) {
        if (auto s = tangent::save_image(demo.last_image(), opt.screenshot); !s) {
            std::cerr << "tangent-demo: --screenshot: " << s.error() << "\n";
            rc = 1;
        }
    }
    if (!opt.report.empty()) {
        std::ofstream out(opt.report);
        out << tangent::run_report_json(demo.report(supported));
        if (!out) {
            std::cerr << "tangent-demo: --report: cannot write '" << opt.report << "'\n";
            rc = 1;
        }
    }
    if (!demo.gl_errors().empty()) {
        std::cerr << "tangent-demo: " << demo.gl_errors().size()
                  << " GL error(s); first: " << demo.gl_errors().front() << "\n";
        rc = 1;
    }
    return rc;
}

int run(const demo::Options& opt, const tangent::GltfScene* gltf,
        std::shared_ptr<const tangent::EnvironmentCube> environment) {
    const bool headless = opt.headless || !tangent::display_available();
    auto surface = Surface::open(opt, headless);
    if (!surface) {
        std::cerr << "tangent-demo: " << surface.error() << "\n";
        return 1;
    }
    const tangent::Capabilities supported = tangent::probe_capabilities();
    if (!disabled(opt, tangent::kWorkaroundLlvmpipeHeapTrim)) {
        heap_trim_applied = tangent::apply_llvmpipe_heap_trim(supported);
    }
    tangent::enable_gl_debug_output(supported);
    tangent::RendererDesc rd;
    rd.mask = opt.mask;
    rd.return_heap_after_uploads = heap_trim_applied;
    rd.lod_pixels = opt.lod_pixels;
    rd.compress_textures = opt.compress_textures;
    rd.release_uploaded_images = opt.release_uploaded_images;
    rd.dot3_fused_specular = opt.dot3_fused_specular;
    auto renderer = tangent::Renderer::create(supported, rd);
    if (!renderer) {
        std::cerr << "tangent-demo: " << renderer.error() << "\n";
        return 1;
    }
    tangent::EnvironmentHandle env;
    if (environment) {  // prepared before the first frame, so that every frame is lit by it
        auto added = (*renderer)->add_environment(std::move(environment), *opt.environment);
        if (!added) {
            std::cerr << "tangent-demo: --environment: " << added.error() << "\n";
            return 1;
        }
        env = *added;
        (*renderer)->wait_for_environment(env);
    }
    demo::Content content;
    content.load(**renderer, opt, gltf, env);
    // Material files: applied now when they exist, watched while the demo runs, saved from the
    // panel. A file that fails to load is reported and the scene's material stays.
    tangent::MaterialLibrary library;
    library.bind_all(**renderer, materials_dir(opt));
    for (const std::string& line : library.take_log()) {
        std::cerr << "tangent-demo: " << line << "\n";
    }
    std::unique_ptr<tangent::Panel> panel;
    if (opt.panel.value_or(!headless)) {
        tangent::PanelDesc pd;
        pd.glfw_window = surface->window ? surface->window->native_handle() : nullptr;
        pd.latch_keys = !disabled(opt, tangent::kWorkaroundImguiLostKeyPress);
        auto p = tangent::Panel::create(pd);
        if (!p) {
            std::cerr << "tangent-demo: " << p.error() << "\n";
            return 1;
        }
        panel = std::move(p).value();
    }
    Demo demo(opt, headless, *surface, **renderer, content, library, panel.get());
    if (!demo.select(opt.select)) {
        std::cerr << "tangent-demo: --select: no material named '" << opt.select << "'\n";
        return 2;
    }
    demo.run(opt.frames.value_or(headless ? 120 : 0));  // 0: until the window closes
    if (headless) {
        demo.print_summary(supported);
    }
    return write_outputs(opt, demo, supported);
}

}  // namespace

int main(int argc, char** argv) {
    startup_rss_bytes = tangent::process_status_bytes("VmRSS");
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
    auto profile = tangent::gl_profile_from_environment();
    if (!profile) {
        std::cerr << "tangent-demo: " << profile.error() << "\n";
        return 2;
    }
    opt.profile = opt.profile.value_or(*profile);
    auto workarounds = tangent::disabled_workarounds_from_environment();
    if (!workarounds) {
        std::cerr << "tangent-demo: " << workarounds.error() << "\n";
        return 2;
    }
    opt.disabled_workarounds = std::move(workarounds).value();
    std::shared_ptr<const tangent::EnvironmentCube> environment;
    if (opt.environment == "studio") {
        environment =
            std::make_shared<const tangent::EnvironmentCube>(tangent::studio_environment(128));
    } else if (opt.environment && *opt.environment != "none") {
        auto cube = tangent::load_environment(*opt.environment);
        if (!cube) {
            std::cerr << "tangent-demo: --environment: " << cube.error() << "\n";
            return 1;
        }
        environment = std::make_shared<const tangent::EnvironmentCube>(std::move(cube).value());
    }
    if (!opt.scene.empty() && !opt.crowd) {
        auto gltf = tangent::load_gltf(opt.scene);
        if (!gltf) {
            std::cerr << "tangent-demo: --scene: " << gltf.error() << "\n";
            return 1;
        }
        loaded_rss_bytes = tangent::process_status_bytes("VmRSS");
        return run(opt, &gltf.value(), std::move(environment));
    }
    loaded_rss_bytes = tangent::process_status_bytes("VmRSS");
    return run(opt, nullptr, std::move(environment));
}
