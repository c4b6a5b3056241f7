#pragma once
// The panel's Accuracy tab (DESIGN §6, live): what the tier drew against the CPU reference of the
// same view, per material and overall, with a heat map, recomputed on a worker thread only when
// the view, a material, a tier, the mask, the lights or the pass toggles change. "Compare tiers"
// asks the host (PanelEdits::compare_tiers) to draw the view in every tier, and plots error
// against frame time with the Pareto front.
#include <tangent/accuracy.hpp>
#include <tangent/panel.hpp>

#include <cstdint>
#include <functional>
#include <future>
#include <optional>
#include <string>
#include <vector>

namespace tangent::detail {

class AccuracyTab {
  public:
    ~AccuracyTab();
    // Builds the tab's widgets (ImGui's current frame); starts a measurement when the frame
    // changed, reading it back now (before the panel draws over it). `remember` records widget
    // rects for tests by id.
    void draw(const Renderer& r, const FrameDesc& drawn, const FrameStats& stats, double frame_ms,
              PanelEdits& edits, const std::function<void(const std::string&)>& remember);
    void set_comparison(std::vector<TierPoint> points) { comparison_ = std::move(points); }
    const std::optional<FrameAccuracy>& result() const { return result_; }
    const std::vector<TierPoint>& comparison() const { return comparison_; }
    AccuracyStats stats() const { return stats_; }

  private:
    void poll();
    void start(const Renderer& r, const FrameDesc& drawn, std::uint64_t signature);
    void results(const FrameStats& stats, double frame_ms);
    void plot();
    std::uint64_t shown_ = 0, running_ = 0;
    std::future<Result<FrameAccuracy>> job_;
    std::optional<FrameAccuracy> result_;
    std::string error_;
    unsigned heat_texture_ = 0;
    std::vector<TierPoint> comparison_;
    AccuracyStats stats_;
};

// What the view's frame depends on, as one number: camera, lights, items, materials and their
// tiers, the mask and the pass toggles.
std::uint64_t frame_signature(const Renderer& r, const FrameDesc& f);

}  // namespace tangent::detail
