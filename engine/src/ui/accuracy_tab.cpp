#include "ui/accuracy_tab.hpp"

#include "gl/imgui_gl.hpp"

#include <tangent/platform.hpp>

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstring>

namespace tangent::detail {
namespace {

// FNV-1a over the bytes of plain values.
struct Hash {
    std::uint64_t h = 1469598103934665603ull;
    template <class T>
    void add(const T& v) {
        const auto* b = reinterpret_cast<const unsigned char*>(&v);
        for (std::size_t i = 0; i < sizeof(T); ++i) {
            h = (h ^ b[i]) * 1099511628211ull;
        }
    }
    void add_text(const std::string& s) {
        for (char c : s) {
            add(c);
        }
    }
};

void add_material(Hash& h, const Renderer& r, MaterialHandle m) {
    const MaterialDesc* d = r.material(m);
    if (!d) {
        return;
    }
    h.add(d->diffuse);
    h.add(d->specular);
    h.add(d->shininess);
    h.add(d->normal_scale);
    h.add(d->diffuse_enabled);
    h.add(d->specular_enabled);
    h.add(d->double_sided);
    h.add(d->diffuse_texture.id());
    h.add(d->normal_map.id());
    h.add(d->color_encoding);
    h.add(r.material_tier(m)->tier);
}

}  // namespace

std::uint64_t frame_signature(const Renderer& r, const FrameDesc& f) {
    Hash h;
    h.add(f.width);
    h.add(f.height);
    h.add(f.camera.view);
    h.add(f.camera.projection);
    h.add(f.diffuse);
    h.add(f.specular);
    h.add(f.output);
    for (const LightDesc& l : f.lights) {
        h.add(l.kind);
        h.add(l.position);
        h.add(l.direction);
        h.add(l.color);
        h.add(l.intensity);
    }
    for (const DrawItem& item : f.items) {
        h.add(item.mesh);
        h.add(item.material);
        h.add(item.world);
        add_material(h, r, item.material);
    }
    const CapabilityMask& m = r.mask();
    for (const std::string& e : m.disabled_extensions) {
        h.add_text(e);
    }
    h.add(m.max_gl_version.value_or(GlVersion{}));
    h.add(m.max_texture_units.value_or(0));
    h.add(m.technique.has_value() ? int(*m.technique) : -1);
    return h.h;
}

AccuracyTab::~AccuracyTab() {
    if (job_.valid()) {
        job_.wait();
    }
    imgui_texture_delete(heat_texture_);
}

void AccuracyTab::start(const Renderer& r, const FrameDesc& drawn, std::uint64_t signature) {
    // The view as drawn, read back before the panel draws over it; the frame copied with its
    // meshes and materials, so the host may change them while the worker measures.
    Image8 image = read_framebuffer(drawn.width, drawn.height);
    auto snapshot = snapshot_frame(r, drawn);
    const int h = accuracy_height(drawn);
    job_ = std::async(std::launch::async, [snapshot, image = std::move(image), h] {
        return measure_frame_accuracy(*snapshot, image, kAccuracyWidth, h);
    });
    running_ = signature;
    ++stats_.references_started;
}

void AccuracyTab::poll() {
    if (!job_.valid() || job_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
        return;
    }
    Result<FrameAccuracy> r = job_.get();
    ++stats_.references_finished;
    shown_ = running_;
    if (!r) {
        error_ = r.error();
        result_.reset();
        return;
    }
    error_.clear();
    result_ = std::move(r).value();
    stats_.last_reference_ms = result_->reference_ms;
    heat_texture_ = imgui_texture(heat_texture_, result_->heat.width, result_->heat.height,
                                  result_->heat.pixels.data());
}

void AccuracyTab::draw(const Renderer& r, const FrameDesc& drawn, const FrameStats& stats,
                       double frame_ms, PanelEdits& edits,
                       const std::function<void(const std::string&)>& remember) {
    poll();
    const std::uint64_t signature = frame_signature(r, drawn);
    if (!job_.valid() && signature != shown_ && drawn.width > 0 && drawn.height > 0) {
        start(r, drawn, signature);
    }
    if (ImGui::Button("Compare tiers")) {
        edits.compare_tiers = true;
    }
    remember("accuracy.compare");
    ImGui::SameLine();
    ImGui::TextDisabled(job_.valid() ? "measuring..." : "up to date");
    results(stats, frame_ms);
    plot();
}

void AccuracyTab::results(const FrameStats& stats, double frame_ms) {
    if (!error_.empty()) {
        ImGui::TextWrapped("%s", error_.c_str());
        return;
    }
    if (!result_) {
        return;
    }
    const FrameAccuracy& a = *result_;
    ImGui::Text("view: RMSE %.4f  PSNR %.1f dB at %dx%d", a.rmse, a.psnr_db, a.width, a.height);
    ImGui::Text("reference %.1f ms (CPU, worker)  frame %.2f ms  cpu %.2f ms", a.reference_ms,
                frame_ms, stats.cpu_ms);
    if (ImGui::BeginTable("per_material", 4, ImGuiTableFlags_SizingFixedFit)) {
        for (const char* h : {"material", "RMSE", "PSNR", "pixels"}) {
            ImGui::TableSetupColumn(h);
        }
        ImGui::TableHeadersRow();
        for (const MaterialAccuracy& m : a.per_material) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(m.name.c_str());
            ImGui::TableNextColumn();
            ImGui::Text("%.4f", m.rmse);
            ImGui::TableNextColumn();
            ImGui::Text("%.1f", m.psnr_db);
            ImGui::TableNextColumn();
            ImGui::Text("%zu", m.pixels);
        }
        ImGui::EndTable();
    }
    const float w = std::min(ImGui::GetContentRegionAvail().x, 320.0f);
    const void* id = reinterpret_cast<void*>(std::uintptr_t(heat_texture_));
    ImGui::Image(const_cast<void*>(id), ImVec2(w, w * float(a.height) / float(a.width)));
    ImGui::TextDisabled("error: black 0, red 0.125, yellow 0.25+");
}

// Error against frame time, one dot per configuration, the Pareto front joined.
void AccuracyTab::plot() {
    if (comparison_.empty()) {
        return;
    }
    double max_ms = 1e-6, max_err = 1e-6;
    for (const TierPoint& p : comparison_) {
        max_ms = std::max(max_ms, p.frame_ms);
        max_err = std::max(max_err, p.rmse);
    }
    const ImVec2 size(std::min(ImGui::GetContentRegionAvail().x, 340.0f), 150.0f);
    const ImVec2 o = ImGui::GetCursorScreenPos();
    ImGui::Dummy(size);
    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRect(o, ImVec2(o.x + size.x, o.y + size.y), IM_COL32(120, 120, 130, 255));
    auto at = [&](const TierPoint& p) {
        return ImVec2(o.x + 8.0f + float(p.frame_ms / max_ms) * (size.x - 90.0f),
                      o.y + size.y - 8.0f - float(p.rmse / max_err) * (size.y - 16.0f));
    };
    std::vector<const TierPoint*> front;
    for (const TierPoint& p : comparison_) {
        if (p.pareto) {
            front.push_back(&p);
        }
    }
    std::sort(front.begin(), front.end(),
              [](const TierPoint* a, const TierPoint* b) { return a->frame_ms < b->frame_ms; });
    for (std::size_t i = 1; i < front.size(); ++i) {
        dl->AddLine(at(*front[i - 1]), at(*front[i]), IM_COL32(90, 200, 120, 255), 2.0f);
    }
    for (const TierPoint& p : comparison_) {
        const ImU32 c = p.pareto ? IM_COL32(90, 220, 120, 255) : IM_COL32(220, 120, 90, 255);
        dl->AddCircleFilled(at(p), 4.0f, c);
        dl->AddText(ImVec2(at(p).x + 6.0f, at(p).y - 7.0f), c, p.label.c_str());
    }
    ImGui::TextDisabled("x: frame ms (max %.1f)  y: RMSE (max %.3f)  green: Pareto front", max_ms,
                        max_err);
}

}  // namespace tangent::detail

namespace tangent {
namespace {

// The configurations: each tier the renderer's mask allows, and dot3 at 2 and 3 units.
std::vector<std::pair<std::string, CapabilityMask>> configurations(const Renderer& r) {
    std::vector<std::pair<std::string, CapabilityMask>> out;
    const CapabilityMask base = r.mask();
    for (const Tier t : {Tier::PerPixel, Tier::Dot3, Tier::Gouraud}) {
        if (base.technique && *base.technique < t) {
            continue;
        }
        CapabilityMask m = base;
        m.technique = t;
        out.emplace_back(std::string(tier_name(t)), m);
        if (t == Tier::Dot3) {
            for (int units : {3, 2}) {
                if (r.active().max_texture_units > units) {
                    m.max_texture_units = units;
                    out.emplace_back("dot3 " + std::to_string(units) + " units", m);
                }
            }
        }
    }
    return out;
}

// Three frames under the current mask; the median wall time of render() to glFinish.
double timed_frames(Renderer& r, const FrameDesc& frame, Image8& drawn) {
    std::vector<double> ms;
    for (int k = 0; k < 3; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        r.render(frame);
        drawn = read_framebuffer(frame.width, frame.height);  // waits for the GPU
        ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count());
    }
    std::sort(ms.begin(), ms.end());
    return ms[1];
}

bool uses_tier(const Renderer& r, const FrameDesc& frame, Tier t) {
    for (const DrawItem& item : frame.items) {
        if (const TierChoice* c = r.material_tier(item.material); c && c->tier == t) {
            return true;
        }
    }
    return false;
}

}  // namespace

std::shared_ptr<FrameSnapshot> snapshot_frame(const Renderer& r, const FrameDesc& frame) {
    auto s = FrameSnapshot::take(
        frame, [&](MeshHandle h) { return r.mesh(h); },
        [&](MaterialHandle h) { return r.material(h); });
    s->environment = r.environment(frame.environment);
    return s;
}

std::vector<TierPoint> compare_tiers(Renderer& r, const FrameDesc& frame, int width) {
    const CapabilityMask saved = r.mask();
    const auto snapshot = snapshot_frame(r, frame);
    const auto reference =
        render_accuracy_reference(*snapshot, frame.width, width, accuracy_height(frame, width));
    if (!reference) {
        return {};  // the reference refuses the frame: nothing to plot
    }
    std::vector<TierPoint> points;
    for (const auto& [label, mask] : configurations(r)) {
        r.set_mask(mask);
        if (!uses_tier(r, frame, *mask.technique)) {
            continue;  // the driver (or the mask) does not allow this tier for the view
        }
        TierPoint p{label, mask, 0.0, 0.0, 0.0, false};
        Image8 drawn;
        p.frame_ms = timed_frames(r, frame, drawn);
        if (auto a = compare_to_reference(*snapshot, *reference, drawn)) {
            p.rmse = a->rmse;
            p.psnr_db = a->psnr_db;
            points.push_back(std::move(p));
        }
    }
    r.set_mask(saved);
    for (TierPoint& p : points) {
        p.pareto = std::none_of(points.begin(), points.end(), [&](const TierPoint& q) {
            return &q != &p && q.rmse <= p.rmse && q.frame_ms <= p.frame_ms &&
                   (q.rmse < p.rmse || q.frame_ms < p.frame_ms);
        });
    }
    return points;
}

}  // namespace tangent
