// Our tracker behind EvalTracker, as named presets: "paper" (Params::paper(), the paper exactly),
// "skytrack" (Params::defaults()), and one ablation per addition, "skytrack-no-<addition>": the
// defaults with that one switch group turned off (put back to the paper's value where the paper has
// one), so the eval shows what each addition buys. An ablation is listed only when it differs from the
// defaults. Any of them takes Params fields by name after a colon: "skytrack:cf_padding=2:kalman_sigma=4"
// (what --cross-validate's grid runs).
#include <skytrack/tracking/tracker.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <variant>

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
    // The box while tracking or coasting (the estimate the gimbal follows); none when the tracker says
    // the target is lost, or has not found a stored template yet.
    if (!result->found && result->state != tracking::TrackState::Coasting) return std::optional<cv::Rect2d>{};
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
      {"no-cf", "the ZNCC template (with the additions below) instead of the correlation filter",
       [](Params& p, const Params& q) { return take(p.appearance, q.appearance); }},
      {"no-colour", "the FHOG filter alone (no colour-histogram likelihood)",
       [](Params& p, const Params&) { return take(p.colour_merge, 0.0); }},
      {"no-scale-filter", "no DSST scale filter (the box keeps its first size)",
       [](Params& p, const Params&) { return take(p.scale_filter_scales, 0); }},
      {"no-confidence", "every frame is confident: the model learns from every frame, nothing is a miss",
       [](Params& p, const Params&) {
         bool c = take(p.confident_peak_ratio, 0.0);
         return take(p.confident_apce_ratio, 0.0) || c;
       }},
      {"no-kalman-centre", "the filter searches around the last position, not the Kalman prediction",
       [](Params& p, const Params&) { return take(p.kalman_search_centre, false); }},
      {"no-weak", "a peak that is not confident never corrects the Kalman filter (always a miss)",
       [](Params& p, const Params&) { return take(p.weak_peak_ratio, 2.0); }},
      {"no-redetect-zncc", "re-detection tries only the last position (no ZNCC whole-frame candidates)",
       [](Params& p, const Params&) { return take(p.redetect_candidates_zncc, false); }},
      {"no-initial-model", "re-detection verifies candidates with the learnt filter only (not also the one learnt at init)",
       [](Params& p, const Params&) { return take(p.redetect_initial_model, false); }},
      {"no-lost-state", "never gives up the Kalman window for a whole-frame search",
       [](Params& p, const Params& q) { return take(p.lost_after_misses, q.lost_after_misses); }},
      {"no-window-bounds", "search window sized from the covariance alone",
       [](Params& p, const Params& q) {
         bool c = take(p.window_min_margin_px, q.window_min_margin_px);
         c = take(p.window_min_margin_rel, q.window_min_margin_rel) || c;
         return take(p.window_max_margin_rel, q.window_max_margin_rel) || c;
       }},
      {"no-pyramid", "whole-frame re-detection by brute force at full resolution",
       [](Params& p, const Params& q) { return take(p.pyramid_levels, q.pyramid_levels); }},
  };
}

TrackerSpec spec(std::string name, std::string description, Params params) {
  return TrackerSpec{name, std::move(description),
                     [name, params] { return std::make_unique<SkytrackTracker>(name, params); }};
}

struct Preset {
  std::string name;
  std::string description;
  Params params;
};

std::vector<Preset> presets() {
  const Params defaults = Params::defaults();
  const Params paper = Params::paper();
  std::vector<Preset> out{{"skytrack", "skytrack default preset (Params::defaults())", defaults},
                          {"paper", "the paper's method exactly (Params::paper())", paper}};
  for (const auto& ablation : ablations()) {
    Params p = defaults;
    if (!ablation.apply(p, paper) || !p.validate().empty()) continue;  // same as the defaults, or not a valid mix
    out.push_back({"skytrack-" + ablation.suffix, "skytrack minus one addition: " + ablation.what, p});
  }
  return out;
}

// The Params fields a tracker name may set ("skytrack:cf_padding=2"), by their names.
using Field = std::variant<double Params::*, int Params::*, bool Params::*>;
const std::vector<std::pair<std::string_view, Field>>& fields() {
  static const std::vector<std::pair<std::string_view, Field>> all{
      {"match_threshold", &Params::match_threshold},
      {"kalman_sigma", &Params::kalman_sigma},
      {"measurement_var_px2", &Params::measurement_var_px2},
      {"initial_velocity_var", &Params::initial_velocity_var},
      {"gate_chi2", &Params::gate_chi2},
      {"window_sigmas", &Params::window_sigmas},
      {"window_min_margin_rel", &Params::window_min_margin_rel},
      {"window_max_margin_rel", &Params::window_max_margin_rel},
      {"lost_after_misses", &Params::lost_after_misses},
      {"score_history", &Params::score_history},
      {"pyramid_levels", &Params::pyramid_levels},
      {"pyramid_min_template_px", &Params::pyramid_min_template_px},
      {"redetect_candidates", &Params::redetect_candidates},
      {"model_area_px", &Params::model_area_px},
      {"cf_padding", &Params::cf_padding},
      {"cf_template_area_px", &Params::cf_template_area_px},
      {"cf_cell_px", &Params::cf_cell_px},
      {"cf_lambda", &Params::cf_lambda},
      {"cf_output_sigma_factor", &Params::cf_output_sigma_factor},
      {"cf_learning_rate", &Params::cf_learning_rate},
      {"colour_merge", &Params::colour_merge},
      {"colour_bins", &Params::colour_bins},
      {"colour_learning_rate", &Params::colour_learning_rate},
      {"colour_inner_padding", &Params::colour_inner_padding},
      {"scale_filter_scales", &Params::scale_filter_scales},
      {"scale_filter_step", &Params::scale_filter_step},
      {"scale_filter_learning_rate", &Params::scale_filter_learning_rate},
      {"scale_filter_max_area_px", &Params::scale_filter_max_area_px},
      {"confident_peak_ratio", &Params::confident_peak_ratio},
      {"confident_apce_ratio", &Params::confident_apce_ratio},
      {"weak_peak_ratio", &Params::weak_peak_ratio},
      {"kalman_search_centre", &Params::kalman_search_centre},
      {"max_search_tiles", &Params::max_search_tiles},
      {"fresh_init_periods", &Params::fresh_init_periods},
      {"redetect_candidates_zncc", &Params::redetect_candidates_zncc},
      {"redetect_initial_model", &Params::redetect_initial_model},
  };
  return all;
}

expected<void, std::string> set_field(Params& p, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos) return skytrack::unexpected("'" + std::string{assignment} + "' is not key=value");
  const std::string_view key = assignment.substr(0, eq);
  const std::string text{assignment.substr(eq + 1)};
  const auto it = std::find_if(fields().begin(), fields().end(), [&](const auto& f) { return f.first == key; });
  if (it == fields().end()) {
    return skytrack::unexpected("'" + std::string{key} + "' is not an overridable field (" + overridable_keys() + ")");
  }
  double value = 0.0;
  std::size_t used = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    return skytrack::unexpected(std::string{key} + ": '" + text + "' is not a number");
  }
  if (const auto* d = std::get_if<double Params::*>(&it->second)) {
    p.*(*d) = value;
  } else if (const auto* i = std::get_if<int Params::*>(&it->second)) {
    if (value != std::floor(value) || std::abs(value) > 1e9) return skytrack::unexpected(std::string{key} + ": want an integer");
    p.*(*i) = static_cast<int>(value);
  } else {
    if (value != 0.0 && value != 1.0) return skytrack::unexpected(std::string{key} + ": want 0 or 1");
    p.*(std::get<bool Params::*>(it->second)) = value == 1.0;
  }
  return {};
}

}  // namespace

std::vector<TrackerSpec> skytrack_presets() {
  std::vector<TrackerSpec> specs;
  for (auto& p : presets()) specs.push_back(spec(p.name, p.description, p.params));
  return specs;
}

std::string overridable_keys() {
  std::string keys;
  for (const auto& f : fields()) keys += (keys.empty() ? "" : ", ") + std::string{f.first};
  return keys;
}

expected<TrackerSpec, std::string> skytrack_with_overrides(std::string_view name) {
  const auto colon = name.find(':');
  const std::string_view base = name.substr(0, colon);
  const auto all = presets();
  const auto it = std::find_if(all.begin(), all.end(), [&](const Preset& p) { return p.name == base; });
  if (it == all.end()) return skytrack::unexpected("'" + std::string{base} + "' is not a skytrack preset");
  Params params = it->params;
  std::string_view rest = colon == std::string_view::npos ? std::string_view{} : name.substr(colon + 1);
  while (!rest.empty()) {
    const auto next = rest.find(':');
    if (auto ok = set_field(params, rest.substr(0, next)); !ok) return skytrack::unexpected(ok.error());
    rest = next == std::string_view::npos ? std::string_view{} : rest.substr(next + 1);
  }
  if (auto bad = params.validate(); !bad.empty()) return skytrack::unexpected("'" + std::string{name} + "': " + to_string(bad));
  return spec(std::string{name}, it->description + " with " + std::string{name.substr(colon + 1)}, params);
}

}  // namespace skytrack::eval::detail
