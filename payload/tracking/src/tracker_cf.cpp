// The tracker's correlation-filter path (Params::appearance == CorrelationFilter): the Kalman filter
// predicts where to look and its covariance sizes the window, as in the paper; the appearance model
// (detail/appearance.hpp) finds the target there; its confidence decides the state. Rates and counts are
// per frame period (Params::kalman_time_unit_s), so dropped frames or a 10 fps camera change how much
// happens per frame, not per second:
//
//   confident (LMCF rule, Params::confident_*)   → TRACKING: the Kalman filter is corrected, the model learns
//   not confident, but a peak ≥ weak_peak_ratio × the usual one   → COASTING: corrected, nothing learnt
//   neither                                         → COASTING, a miss: prediction only, the window grows
//   misses for lost_after_misses frame periods, or a window over the whole frame → LOST: every frame, the last position and
//     the ZNCC template's whole-frame candidates are each verified by the filter; a confident one re-acquires
//     (the Kalman filter restarts there, sec. III.D step 1). When none is, the filter learnt at init verifies
//     them too (Params::redetect_initial_model): a confident one re-acquires and the learnt filter restarts
//     from it, since it no longer knew the target as it looks again.
#include "tracker_impl.hpp"

#include <algorithm>
#include <cmath>

namespace skytrack::tracking::detail {
namespace {

// Re-detection tries the initial filter at the selection's scale too once the scale has moved by more.
constexpr double kInitialScaleTolerance = 0.05;

AppearanceConfig appearance_config(const Params& p) {
  AppearanceConfig c;
  c.padding = p.cf_padding;
  c.template_area_px = p.cf_template_area_px;
  c.cell_px = p.cf_cell_px;
  c.lambda = p.cf_lambda;
  c.output_sigma_factor = p.cf_output_sigma_factor;
  c.colour_merge = p.colour_merge;
  c.colour_bins = p.colour_bins;
  c.colour_inner_padding = p.colour_inner_padding;
  c.scale_filter = p.scale_filter_scales > 0;
  c.scale.scales = std::max(1, p.scale_filter_scales);
  c.scale.step = p.scale_filter_step;
  c.scale.max_area_px = p.scale_filter_max_area_px;
  return c;
}

}  // namespace

double TrackerImpl::per_period(double rate) const {
  // η per frame period compounds over the periods since the last frame: what the model would have learnt
  // had no frame been dropped (a 10 fps sequence learns three periods' worth per frame).
  return 1.0 - std::pow(1.0 - rate, std::clamp(frame_periods_, 0.0, 1e3));
}

void TrackerImpl::init_appearance(const cv::Mat& frame, cv::Point2d centre) {
  appearance_.init(frame, grey_, centre, cv::Size2d(box_size_), scale_, appearance_config(params));
  initial_appearance_ = Appearance{};
  if (params.redetect_initial_model) {
    AppearanceConfig c = appearance_config(params);
    c.scale_filter = false;  // it only verifies candidates, at the scales cf_redetect gives it
    initial_appearance_.init(frame, grey_, centre, cv::Size2d(box_size_), scale_, c);
  }
  initial_scale_ = scale_;
  initial_peak_ref_ = initial_apce_ref_ = 0.0;
  peak_history_ = ScoreHistory(params.score_history);
  apce_history_ = ScoreHistory(params.score_history);
  last_position_ = centre;
}

bool TrackerImpl::confident(const Located& l) const {
  if (!std::isfinite(l.response.peak) || !std::isfinite(l.response.apce)) return false;
  if (warming_up()) return true;  // the first frame after init: no history to compare with yet
  return l.response.peak >= params.confident_peak_ratio * peak_history_.median() &&
         l.response.apce >= params.confident_apce_ratio * apce_history_.median();
}

bool TrackerImpl::confident_initial(const Located& l) const {
  if (!std::isfinite(l.response.peak) || !std::isfinite(l.response.apce)) return false;
  // Lost before the first history filled: the medians so far.
  const double peak_ref = initial_peak_ref_ > 0.0 ? initial_peak_ref_ : peak_history_.median();
  const double apce_ref = initial_apce_ref_ > 0.0 ? initial_apce_ref_ : apce_history_.median();
  // A whole-frame candidate has no prior on its place, so like the ZNCC path's re-detection it must come
  // close to the usual (redetect_ratio), not just pass the frame-to-frame confidence of confident().
  return l.response.peak >= params.redetect_ratio * peak_ref && l.response.apce >= params.redetect_ratio * apce_ref;
}

bool TrackerImpl::weak(const Located& l) const {
  if (!std::isfinite(l.response.peak) || peak_history_.empty()) return false;
  if (l.response.peak < params.weak_peak_ratio * peak_history_.median()) return false;
  return params.gate_chi2 <= 0.0 || kf_.mahalanobis2({l.centre.x, l.centre.y}) <= params.gate_chi2;
}

bool TrackerImpl::warming_up() const { return peak_history_.empty(); }

std::optional<Located> TrackerImpl::cf_search_tiles(const cv::Mat& frame, const SearchWindow& w, cv::Point2d centre,
                                                    bool& wide) {
  wide = false;
  const double radius = std::max(1.0, appearance_.search_radius_px(scale_));
  if (w.margin <= radius) return std::nullopt;
  // Patches every `step` px, n each way, so that together they reach the margin.
  const int n = static_cast<int>(std::ceil((w.margin - radius) / (2.0 * radius)));
  if ((2 * n + 1) * (2 * n + 1) > params.max_search_tiles) {
    wide = true;
    return std::nullopt;
  }
  const double step = (w.margin - radius) / n;
  std::optional<Located> best;
  for (int iy = -n; iy <= n; ++iy) {
    for (int ix = -n; ix <= n; ++ix) {
      const cv::Point2d at = centre + cv::Point2d(ix * step, iy * step);
      if ((ix == 0 && iy == 0) || at.x < -radius || at.y < -radius || at.x > grey_.cols + radius ||
          at.y > grey_.rows + radius)
        continue;
      const Located l = appearance_.locate(frame, at, scale_);
      if (!best || l.response.peak > best->response.peak) best = l;
    }
  }
  return best;
}

std::optional<Located> TrackerImpl::cf_redetect(const cv::Mat& frame, const cv::Rect& within, bool& by_initial,
                                                double& at_scale) {
  by_initial = false;
  at_scale = scale_;
  std::vector<cv::Point2d>& points = redetect_points_;
  points.clear();
  if (cv::Rect2d(within).contains(last_position_)) points.push_back(last_position_);
  if (params.redetect_candidates_zncc) {
    (void)redetect_whole_frame(&candidates_);
    for (const Detection& d : candidates_) {
      if (std::isfinite(d.centre.x) && std::isfinite(d.centre.y) && cv::Rect2d(within).contains(d.centre))
        points.push_back(d.centre);
    }
  }
  std::optional<Located> best;
  for (const cv::Point2d at : points) {
    const Located l = appearance_.locate(frame, at, scale_);
    if (!best || l.response.peak > best->response.peak) best = l;
  }
  if ((best && confident(*best)) || !initial_appearance_.ready() || peak_history_.empty()) return best;
  // The initial filter, at the current scale and (when that has moved away from it) at the selection's:
  // a scale learnt on what was not the target is no better a guess than the one the target was selected at.
  std::optional<Located> initial;
  for (const double s : {scale_, initial_scale_}) {
    if (s != scale_ && std::abs(std::log(scale_ / initial_scale_)) < std::log(1.0 + kInitialScaleTolerance)) continue;
    for (const cv::Point2d at : points) {
      const Located l = initial_appearance_.locate(frame, at, s);
      if (confident_initial(l) && (!initial || l.response.peak > initial->response.peak)) {
        initial = l;
        at_scale = s;
      }
    }
  }
  if (!initial) return best;
  by_initial = true;
  return initial;
}

void TrackerImpl::cf_accept(const cv::Mat& frame, const Located& l, Acceptance how, TrackResult& r) {
  const Eigen::Vector2d z(l.centre.x, l.centre.y);
  if (how == Acceptance::Redetected) {
    kf_.reset(z);  // sec. III.D step 1: a whole-frame detection is the initial state
  } else {
    const KalmanUpdate u = kf_.update(z, 0.0);
    r.innovation = u.innovation;
    r.mahalanobis2 = u.mahalanobis2;
  }
  const bool learn = how != Acceptance::Weak;
  missed_frames_ = 0.0;
  whole_frame_next_ = false;
  state = learn ? TrackState::Tracking : TrackState::Coasting;
  peak_history_.push(l.response.peak);
  apce_history_.push(l.response.apce);
  if (initial_peak_ref_ <= 0.0 && peak_history_.full()) {
    initial_peak_ref_ = peak_history_.median();
    initial_apce_ref_ = apce_history_.median();
  }
  if (learn) {
    // DSST's order: position at the old scale, then the scale there, then both models learn.
    scale_ = std::clamp(scale_ * appearance_.scale_change(grey_, l.centre, scale_), params.scale_min, params.scale_max);
    appearance_.learn(frame, l.centre, scale_, per_period(params.cf_learning_rate),
                      per_period(params.colour_learning_rate));
    appearance_.learn_scale(grey_, l.centre, scale_, per_period(params.scale_filter_learning_rate));
  }
  last_position_ = l.centre;
  r.found = true;
  r.weak = !learn;
  r.score = l.response.peak;
  r.position = l.centre;
}

void TrackerImpl::update_cf(const cv::Mat& frame, const SearchWindow& w, TrackResult& r) {
  const cv::Rect frame_rect(0, 0, grey_.cols, grey_.rows);
  // LOST, or the caller's redetect_next(): the whole frame, as the ZNCC path does.
  const bool lost = state == TrackState::Lost || whole_frame_next_;
  r.search_window = lost ? frame_rect : (w.window & frame_rect);
  // The patch at the prediction first; when it is not confident (or the model is still warming up), the
  // rest of the window: more patches, or — wider than max_search_tiles patches, or LOST — re-detection.
  std::optional<Located> centre;
  if (!lost) {
    centre = appearance_.locate(frame, params.kalman_search_centre ? w.predicted : last_position_, scale_);
    if (!warming_up() && confident(*centre)) {
      cf_accept(frame, *centre, Acceptance::Confident, r);
      finish_cf(r);
      return;
    }
  }
  bool wide = lost;
  std::optional<Located> other = lost ? std::nullopt : cf_search_tiles(frame, w, centre->centre, wide);
  const bool redetected = wide;
  bool by_initial = false;
  double at_scale = scale_;
  if (wide) other = cf_redetect(frame, r.search_window, by_initial, at_scale);
  if (by_initial) {
    // The initial filter knew the target where the learnt one did not: the learnt one starts again there.
    scale_ = std::clamp(at_scale, params.scale_min, params.scale_max);
    appearance_.init(frame, grey_, other->centre, cv::Size2d(box_size_), scale_, appearance_config(params));
    cf_accept(frame, *other, Acceptance::Redetected, r);
    finish_cf(r);
    return;
  }
  const bool other_better = other && (!centre || other->response.peak > centre->response.peak);
  const std::optional<Located>& best = other_better ? other : centre;
  if (best && confident(*best)) {
    cf_accept(frame, *best, other_better && redetected ? Acceptance::Redetected : Acceptance::Confident, r);
  } else if (centre && weak(*centre)) {
    cf_accept(frame, *centre, Acceptance::Weak, r);
  } else {
    missed_frames_ += frame_periods_;
    if (state == TrackState::Tracking || state == TrackState::Acquiring) state = TrackState::Coasting;
    if (state == TrackState::Coasting && missed_frames_ >= params.lost_after_misses) state = TrackState::Lost;
    r.found = false;
    r.score = centre ? std::max(0.0, centre->response.peak) : 0.0;
    r.position = {kf_.x()(0), kf_.x()(1)};
  }
  finish_cf(r);
}

void TrackerImpl::finish_cf(TrackResult& r) const {
  r.state = state;
  r.scale = scale_;
  r.rotation_deg = 0.0;
  const cv::Size2d size = target_size_px();
  r.box = cv::Rect2d(r.position.x - 0.5 * size.width, r.position.y - 0.5 * size.height, size.width, size.height);
}

}  // namespace skytrack::tracking::detail
