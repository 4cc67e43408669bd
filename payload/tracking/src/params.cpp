// Presets and validation of skytrack::tracking::Params, and the enums' names.
#include <skytrack/tracking/tracker.hpp>

#include <cmath>

namespace skytrack::tracking {

std::string_view to_string(TrackState state) {
  switch (state) {
    case TrackState::Acquiring: return "acquiring";
    case TrackState::Tracking: return "tracking";
    case TrackState::Coasting: return "coasting";
    case TrackState::Lost: return "lost";
  }
  return "unknown";
}

std::string_view to_string(TrackError error) {
  switch (error) {
    case TrackError::EmptyTemplate: return "empty template";
    case TrackError::ZeroVarianceTemplate: return "zero-variance template (flat patch: ZNCC undefined)";
    case TrackError::TemplateTooSmall: return "template smaller than Params::min_template_px";
    case TrackError::TemplateLargerThanFrame: return "template larger than the frame";
    case TrackError::EmptyFrame: return "empty frame";
    case TrackError::FrameTypeMismatch: return "frame type not CV_8UC1/CV_8UC3 or not the type given to init()";
    case TrackError::FrameSizeMismatch: return "frame size differs from the one given to init()";
    case TrackError::NotInitialised: return "tracker not initialised";
    case TrackError::BoxOutsideFrame: return "box not inside the frame";
    case TrackError::InvalidParams: return "invalid tracker parameters";
    case TrackError::NonFiniteInput: return "non-finite time stamp or hint";
    case TrackError::TimeNotIncreasing: return "time stamp not after the previous frame's";
  }
  return "unknown";
}

Params Params::paper() { return Params{}; }

Params Params::defaults() {
  Params p;
  p.detection = DetectionRule::BestPeak;
  p.match_threshold = 0.3;
  p.relative_decision = true;
  p.relative_ratio = 0.6;
  p.subpixel_peak = true;
  p.model_area_px = 1024.0;
  p.template_inner_fraction = 0.6;
  p.rotation_copy_mode = RotationCopies::Context;
  p.warp_window = true;
  p.track_rotation_span_deg = 5.0;
  p.track_rotation_step_deg = 5.0;
  p.scale_count = 3;
  p.scale_step = 1.03;
  p.scale_penalty = 0.005;
  p.template_update_rate = 0.1;
  p.template_update_min_ratio = 0.85;
  p.anchor_min_zncc = 0.2;
  p.anchor_weight = 0.5;
  p.scale_learning_rate = 0.9;
  p.zncc_blocks = 2;
  p.consistent_ratio = 0.4;
  p.measurement_var_px2 = 1.0;
  p.initial_velocity_var = 16.0;
  p.gate_chi2 = 25.0;
  p.gate_bypass_ratio = 0.95;
  p.window_min_margin_rel = 0.3;
  p.window_max_margin_rel = 1.0;
  p.lost_after_misses = 10;
  p.pyramid_levels = 3;
  // A coarse level's template at least 8 px a side: at 5 px (a 26 px template at 1/4) a whole-frame search
  // ranked a tree above the car it was cut from, turned 80 degrees since (the 4 s late selection of
  // e2e_operator). The sequences cannot choose it: none of their runs re-detects (lost 0.000 at 5 and 8,
  // identical figures; `--grid pyramid_min_template_px=5,8 --cross-validate`).
  p.pyramid_min_template_px = 8;
  p.redetect_candidates = 5;
  p.redetect_ratio = 0.92;
  p.stop_when_lost = true;
  p.appearance = AppearanceModel::CorrelationFilter;
  p.gate_chi2 = 0.0;  // the filter's weak peaks: followed by their score, wherever the window holds them
  // Chosen by leave-one-sequence-out cross-validation over the 13 sequences of ../shared/data (README,
  // "The tracker"): the grid scale_filter_scales {17, 33} x cf_learning_rate {0.01, 0.02} x colour_merge
  // {0.3, 0.5}; 33 scales and colour 0.3 are DSST's and Staple's own values, the rate is twice Staple's.
  p.scale_filter_scales = 33;
  p.cf_learning_rate = 0.02;
  p.colour_merge = 0.3;
  return p;
}

FieldErrors Params::validate() const {
  FieldErrors out;
  auto bad = [&out](const char* field, const char* why) { out.push_back({field, why}); };
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(match_threshold) || match_threshold < -1.0 || match_threshold > 1.0)
    bad("match_threshold", "must be in [-1, 1]");
  if (!finite(relative_ratio) || relative_ratio <= 0.0 || relative_ratio > 1.0)
    bad("relative_ratio", "must be in (0, 1]");
  if (score_history < 1) bad("score_history", "must be >= 1");
  if (!finite(min_peak_sharpness) || min_peak_sharpness < 0.0) bad("min_peak_sharpness", "must be >= 0");
  if (min_template_px < 2) bad("min_template_px", "must be >= 2");
  if (zncc_blocks < 1 || zncc_blocks > 4) bad("zncc_blocks", "must be in [1, 4]");
  if (!finite(model_area_px) || model_area_px < 0.0 || (model_area_px > 0.0 && model_area_px < 16.0))
    bad("model_area_px", "must be 0 (off) or >= 16");
  if (!finite(template_inner_fraction) || template_inner_fraction < 0.2 || template_inner_fraction > 1.0)
    bad("template_inner_fraction", "must be in [0.2, 1]");
  if (rotation_copies < 1 || rotation_copies > 360) bad("rotation_copies", "must be in [1, 360]");
  if (!finite(track_rotation_span_deg) || track_rotation_span_deg < 0.0 || track_rotation_span_deg > 180.0)
    bad("track_rotation_span_deg", "must be in [0, 180]");
  if (!finite(track_rotation_step_deg) || track_rotation_step_deg <= 0.0 || track_rotation_step_deg > 180.0)
    bad("track_rotation_step_deg", "must be in (0, 180]");
  if (scale_count < 1 || scale_count % 2 == 0 || scale_count > 15) bad("scale_count", "must be odd, 1..15");
  if (!finite(scale_step) || scale_step <= 1.0 || scale_step > 2.0) bad("scale_step", "must be in (1, 2]");
  if (!finite(scale_penalty) || scale_penalty < 0.0) bad("scale_penalty", "must be >= 0");
  if (!finite(scale_min) || !finite(scale_max) || scale_min <= 0.0 || scale_max < scale_min)
    bad("scale_max", "needs 0 < scale_min <= scale_max");
  if (!finite(template_update_rate) || template_update_rate < 0.0 || template_update_rate > 1.0)
    bad("template_update_rate", "must be in [0, 1]");
  if (!finite(anchor_weight) || anchor_weight < 0.0 || anchor_weight > 1.0)
    bad("anchor_weight", "must be in [0, 1]");
  if (!finite(scale_learning_rate) || scale_learning_rate <= 0.0 || scale_learning_rate > 1.0)
    bad("scale_learning_rate", "must be in (0, 1]");
  if (!finite(template_update_min_ratio) || template_update_min_ratio < 0.0)
    bad("template_update_min_ratio", "must be >= 0");
  if (!finite(anchor_min_zncc) || anchor_min_zncc < -1.0 || anchor_min_zncc > 1.0)
    bad("anchor_min_zncc", "must be in [-1, 1]");
  if (!finite(kalman_sigma) || kalman_sigma <= 0.0) bad("kalman_sigma", "must be > 0");
  if (!finite(kalman_time_unit_s) || kalman_time_unit_s <= 0.0) bad("kalman_time_unit_s", "must be > 0");
  if (!finite(measurement_var_px2) || measurement_var_px2 <= 0.0) bad("measurement_var_px2", "must be > 0");
  if (!finite(initial_position_var_px2) || initial_position_var_px2 <= 0.0)
    bad("initial_position_var_px2", "must be > 0");
  if (!finite(initial_velocity_var) || initial_velocity_var < 0.0) bad("initial_velocity_var", "must be >= 0");
  if (!finite(gate_chi2) || gate_chi2 < 0.0) bad("gate_chi2", "must be >= 0 (0 = off)");
  if (!finite(gate_bypass_ratio) || gate_bypass_ratio < 0.0) bad("gate_bypass_ratio", "must be >= 0");
  if (!finite(consistent_ratio) || consistent_ratio < 0.0 || consistent_ratio > 1.0)
    bad("consistent_ratio", "must be in [0, 1] (0 = off)");
  if (!finite(consistent_chi2) || consistent_chi2 <= 0.0) bad("consistent_chi2", "must be > 0");
  if (consistent_max_run < 1) bad("consistent_max_run", "must be >= 1");
  if (!finite(window_sigmas) || window_sigmas <= 0.0) bad("window_sigmas", "must be > 0");
  if (!finite(window_min_margin_px) || window_min_margin_px < 0.0) bad("window_min_margin_px", "must be >= 0");
  if (!finite(window_min_margin_rel) || window_min_margin_rel < 0.0)
    bad("window_min_margin_rel", "must be >= 0");
  if (!(window_max_margin_rel >= window_min_margin_rel) || window_max_margin_rel <= 0.0)
    bad("window_max_margin_rel", "must be > 0 and >= window_min_margin_rel");
  if (!finite(fresh_init_periods) || fresh_init_periods < 1.0) bad("fresh_init_periods", "must be >= 1");
  if (lost_after_misses < 1) bad("lost_after_misses", "must be >= 1");
  if (pyramid_levels < 0 || pyramid_levels > 6) bad("pyramid_levels", "must be in [0, 6]");
  if (pyramid_min_template_px < 2) bad("pyramid_min_template_px", "must be >= 2");
  if (redetect_candidates < 1 || redetect_candidates > 32) bad("redetect_candidates", "must be in [1, 32]");
  if (!finite(redetect_ratio) || redetect_ratio <= 0.0 || redetect_ratio > 1.5)
    bad("redetect_ratio", "must be in (0, 1.5]");
  if (pyramid_levels > 0 && !warp_window) bad("pyramid_levels", "needs warp_window (coarse-to-fine refines by warping)");
  validate_appearance(out);
  return out;
}

void Params::validate_appearance(FieldErrors& out) const {
  auto bad = [&out](const char* field, const char* why) { out.push_back({field, why}); };
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (appearance != AppearanceModel::Zncc && appearance != AppearanceModel::CorrelationFilter)
    bad("appearance", "unknown model");
  if (!in(cf_padding, 0.0, 10.0)) bad("cf_padding", "must be in [0, 10]");
  if (!in(cf_template_area_px, 256.0, 1e6)) bad("cf_template_area_px", "must be in [256, 1e6]");
  if (cf_cell_px < 1 || cf_cell_px > 16) bad("cf_cell_px", "must be in [1, 16]");
  else if (cf_template_area_px < 64.0 * cf_cell_px * cf_cell_px)
    bad("cf_template_area_px", "must hold at least 8x8 cells of cf_cell_px");
  if (!in(cf_lambda, 1e-9, 1e3)) bad("cf_lambda", "must be in [1e-9, 1e3]");
  if (!in(cf_output_sigma_factor, 1e-3, 1.0)) bad("cf_output_sigma_factor", "must be in [0.001, 1]");
  if (!in(cf_learning_rate, 0.0, 1.0)) bad("cf_learning_rate", "must be in [0, 1]");
  if (!in(colour_merge, 0.0, 1.0)) bad("colour_merge", "must be in [0, 1]");
  if (colour_bins < 2 || colour_bins > 256 || (colour_bins & (colour_bins - 1)) != 0)
    bad("colour_bins", "must be a power of two in [2, 256]");
  if (!in(colour_learning_rate, 0.0, 1.0)) bad("colour_learning_rate", "must be in [0, 1]");
  if (!in(colour_inner_padding, 0.0, 1.0)) bad("colour_inner_padding", "must be in [0, 1]");
  if (scale_filter_scales < 0 || scale_filter_scales > 65 || (scale_filter_scales > 0 && scale_filter_scales % 2 == 0))
    bad("scale_filter_scales", "must be 0 (off) or odd, up to 65");
  if (!in(scale_filter_step, 1.001, 1.5)) bad("scale_filter_step", "must be in [1.001, 1.5]");
  if (!in(scale_filter_learning_rate, 0.0, 1.0)) bad("scale_filter_learning_rate", "must be in [0, 1]");
  if (!in(scale_filter_max_area_px, 64.0, 1e5)) bad("scale_filter_max_area_px", "must be in [64, 1e5]");
  if (!in(confident_peak_ratio, 0.0, 2.0)) bad("confident_peak_ratio", "must be in [0, 2]");
  if (!in(confident_apce_ratio, 0.0, 2.0)) bad("confident_apce_ratio", "must be in [0, 2]");
  if (!in(weak_peak_ratio, 0.0, 2.0)) bad("weak_peak_ratio", "must be in [0, 2]");
    if (max_search_tiles < 1 || max_search_tiles > 49) bad("max_search_tiles", "must be in [1, 49]");
}

}  // namespace skytrack::tracking
