// Our tracker behind EvalTracker, as named presets: "paper" (Params::paper(), the paper exactly),
// "skytrack" (Params::defaults()), and one ablation per addition, "skytrack-no-<addition>": the
// defaults with that one switch group put back to the paper's value, so the eval shows what each
// addition buys. An ablation is listed only when it differs from the defaults.
#include <skytrack/tracking/tracker.hpp>

#include "presets.hpp"

namespace skytrack::eval::detail {
namespace {

using tracking::Params;

class SkytrackTracker final : public EvalTracker {
 public:
  SkytrackTracker(std::string name, Params params) : name_{std::move(name)}, params_{std::move(params)} {}

  expected<void, TrackerFailure> init(const cv::Mat& frame, const cv::Rect& box, double t_s) override {
    tracker_ = std::make_unique<tracking::Tracker>(params_);
    if (auto ok = tracker_->init(frame, box, t_s); !ok) {
      tracker_.reset();
      return skytrack::unexpected(
          TrackerFailure{TrackerError::InitFailed, name_ + ": " + std::string{tracking::to_string(ok.error())}});
    }
    return {};
  }

  expected<std::optional<cv::Rect2d>, TrackerFailure> update(const cv::Mat& frame, double t_s) override {
    if (!tracker_) return skytrack::unexpected(TrackerFailure{TrackerError::UpdateFailed, name_ + ": not initialised"});
    auto result = tracker_->update(frame, t_s);
    if (!result) {
      return skytrack::unexpected(
          TrackerFailure{TrackerError::UpdateFailed, name_ + ": " + std::string{tracking::to_string(result.error())}});
    }
    if (!result->found) return std::optional<cv::Rect2d>{};
    return std::optional<cv::Rect2d>{result->box};
  }

 private:
  std::string name_;
  Params params_;
  std::unique_ptr<tracking::Tracker> tracker_;
};

// Puts `field` back to the paper's value; says whether that changed anything.
template <typename T>
bool take(T& field, const T& paper_value) {
  if (field == paper_value) return false;
  field = paper_value;
  return true;
}

struct Ablation {
  std::string suffix;
  std::string what;
  bool (*apply)(Params& p, const Params& paper);  // returns false when the defaults already match the paper
};

std::vector<Ablation> ablations() {
  return {
      {"no-relative", "absolute ZNCC threshold instead of the relative decision rule and peak sharpness",
       [](Params& p, const Params& q) {
         bool c = take(p.relative_decision, q.relative_decision);
         c = take(p.min_peak_sharpness, q.min_peak_sharpness) || c;
         return take(p.match_threshold, q.match_threshold) || c;
       }},
      {"no-bestpeak", "the paper's centroid of all matches instead of the best peak",
       [](Params& p, const Params& q) { return take(p.detection, q.detection); }},
      {"no-subpixel", "integer peak position",
       [](Params& p, const Params& q) { return take(p.subpixel_peak, q.subpixel_peak); }},
      {"no-resample", "template matched at frame resolution",
       [](Params& p, const Params& q) { return take(p.model_area_px, q.model_area_px); }},
      {"no-context", "rotated copies with zero-filled corners, no window warping",
       [](Params& p, const Params& q) {
         bool c = take(p.rotation_copy_mode, q.rotation_copy_mode);
         return take(p.warp_window, q.warp_window) || c;
       }},
      {"no-prune", "all rotations searched every frame",
       [](Params& p, const Params& q) {
         bool c = take(p.track_rotation_span_deg, q.track_rotation_span_deg);
         return take(p.track_rotation_step_deg, q.track_rotation_step_deg) || c;
       }},
      {"no-scale", "no scale bank",
       [](Params& p, const Params& q) {
         bool c = take(p.scale_count, q.scale_count);
         return take(p.scale_learning_rate, q.scale_learning_rate) || c;
       }},
      {"no-inner", "template is the whole box (no inner fraction)",
       [](Params& p, const Params& q) { return take(p.template_inner_fraction, q.template_inner_fraction); }},
      {"no-update", "fixed template (no guarded update)",
       [](Params& p, const Params& q) { return take(p.template_update_rate, q.template_update_rate); }},
      {"no-anchor", "no original-template anchor (neither in the score map nor as an update check)",
       [](Params& p, const Params& q) {
         bool c = take(p.anchor_min_zncc, q.anchor_min_zncc);
         return take(p.anchor_weight, q.anchor_weight) || c;
       }},
      {"no-blocks", "one ZNCC over the whole template instead of the mean over its 2x2 blocks",
       [](Params& p, const Params& q) { return take(p.zncc_blocks, q.zncc_blocks); }},
      {"no-weak", "no weak peak accepted at the prediction (consistent_ratio)",
       [](Params& p, const Params& q) { return take(p.consistent_ratio, q.consistent_ratio); }},
      {"no-gate", "every detection corrects the Kalman filter (no outlier gate)",
       [](Params& p, const Params& q) {
         bool c = take(p.gate_chi2, q.gate_chi2);
         return take(p.gate_bypass_ratio, q.gate_bypass_ratio) || c;
       }},
      {"no-window-bounds", "search window sized from the covariance alone",
       [](Params& p, const Params& q) {
         bool c = take(p.window_min_margin_px, q.window_min_margin_px);
         c = take(p.window_min_margin_rel, q.window_min_margin_rel) || c;
         return take(p.window_max_margin_rel, q.window_max_margin_rel) || c;
       }},
      {"no-lost-state", "never gives up the Kalman window for a whole-frame search",
       [](Params& p, const Params& q) { return take(p.lost_after_misses, q.lost_after_misses); }},
      {"no-pyramid", "whole-frame re-detection by brute force at full resolution",
       [](Params& p, const Params& q) { return take(p.pyramid_levels, q.pyramid_levels); }},
  };
}

TrackerSpec spec(std::string name, std::string description, Params params) {
  return TrackerSpec{name, std::move(description),
                     [name, params] { return std::make_unique<SkytrackTracker>(name, params); }};
}

}  // namespace

std::vector<TrackerSpec> skytrack_presets() {
  const Params defaults = Params::defaults();
  const Params paper = Params::paper();
  std::vector<TrackerSpec> specs;
  specs.push_back(spec("skytrack", "skytrack default preset (Params::defaults())", defaults));
  specs.push_back(spec("paper", "the paper's method exactly (Params::paper())", paper));
  for (const auto& ablation : ablations()) {
    Params p = defaults;
    if (!ablation.apply(p, paper) || p.validate()) continue;  // same as the defaults, or not a valid mix
    specs.push_back(spec("skytrack-" + ablation.suffix, "skytrack minus one addition: " + ablation.what, p));
  }
  return specs;
}

}  // namespace skytrack::eval::detail
