// skytrack::tracking::Tracker: input checks, the Kalman window, the state machine, the result.
#include "tracker_impl.hpp"

#include <skytrack/tracking/detail/matching.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace skytrack::tracking {

namespace detail {

ScoreHistory::ScoreHistory(int capacity)
    : values_(static_cast<std::size_t>(std::max(1, capacity))), scratch_(values_.size()) {}

void ScoreHistory::push(double score) {
  values_[static_cast<std::size_t>(next_)] = score;
  next_ = (next_ + 1) % static_cast<int>(values_.size());
  count_ = std::min(count_ + 1, static_cast<int>(values_.size()));
}

double ScoreHistory::median() const {
  if (count_ == 0) return 0.0;
  std::copy_n(values_.begin(), count_, scratch_.begin());
  const auto mid = scratch_.begin() + count_ / 2;
  std::nth_element(scratch_.begin(), mid, scratch_.begin() + count_);
  return *mid;
}

namespace {

KalmanFilter::Config kalman_config(const Params& p) {
  return {p.kalman_sigma, p.measurement_var_px2, p.initial_position_var_px2, p.initial_velocity_var};
}

double model_factor(const Params& p, cv::Size box) {
  if (p.model_area_px <= 0.0) return 1.0;
  return std::min(1.0, std::sqrt(p.model_area_px / (static_cast<double>(box.width) * box.height)));
}

}  // namespace

TrackerImpl::TrackerImpl(Params p) : params(p), kf_(kalman_config(p)), history_(p.score_history) {}

skytrack::expected<void, TrackError> TrackerImpl::check_frame(const cv::Mat& frame, bool at_init) const {
  if (frame.empty()) return skytrack::unexpected(TrackError::EmptyFrame);
  if (frame.type() != CV_8UC1 && frame.type() != CV_8UC3) return skytrack::unexpected(TrackError::FrameTypeMismatch);
  if (!at_init && frame_type_ >= 0) {
    if (frame.type() != frame_type_) return skytrack::unexpected(TrackError::FrameTypeMismatch);
    if (frame.size() != frame_size_) return skytrack::unexpected(TrackError::FrameSizeMismatch);
  }
  return {};
}

void TrackerImpl::to_grey(const cv::Mat& frame) {
  if (frame.channels() == 3) {
    cv::cvtColor(frame, grey_, cv::COLOR_BGR2GRAY);  // grey_ keeps its buffer from frame to frame
  } else {
    frame.copyTo(grey_);
  }
  pyr_built_ = 0;
}

skytrack::expected<void, TrackError> TrackerImpl::set_template(const cv::Mat& model_template) {
  if (detail::stddev(model_template) < 1e-3) return skytrack::unexpected(TrackError::ZeroVarianceTemplate);
  model_template.copyTo(templ_);
  model_template.copyTo(anchor_);
  ++templ_version_;
  ++anchor_version_;
  model_template.convertTo(templ_acc_, CV_32F);
  return {};
}

void TrackerImpl::build_banks(const cv::Mat& grey, cv::Point2d centre, const cv::Mat& stored_patch) {
  // The bank covers the whole box (not only the inner template): more pixels for the whole-frame search.
  bank_size_ = {std::max(2, static_cast<int>(std::lround(box_size_.width * model_f_))),
                std::max(2, static_cast<int>(std::lround(box_size_.height * model_f_)))};
  const int n = params.rotation_copies;
  if (params.rotation_copy_mode == RotationCopies::Context && !grey.empty()) {
    bank_.clear();
    for (int i = 0; i < n; ++i) {
      cv::Mat copy(bank_size_, CV_8UC1);
      sample_at(centre, -360.0 * i / n, k_frame_per_model(1.0), bank_size_, copy);
      bank_.push_back(copy);
    }
  } else if (bank_size_ == model_size_) {
    bank_ = rotated_copies_zero_corners(templ_, n);
  } else {
    cv::Mat full(bank_size_, CV_8UC1);
    if (!grey.empty()) {
      sample_at(centre, 0.0, k_frame_per_model(1.0), bank_size_, full);
    } else {
      cv::resize(stored_patch, full, bank_size_, 0, 0, cv::INTER_AREA);
    }
    bank_ = rotated_copies_zero_corners(full, n);
  }
  ++bank_version_;
  bank_pyramid_.clear();
  for (int j = 1; j <= params.pyramid_levels; ++j) {
    const cv::Size s(std::max(2, bank_size_.width >> j), std::max(2, bank_size_.height >> j));
    std::vector<cv::Mat> level_bank;
    for (const cv::Mat& copy : bank_) {
      cv::Mat small;
      cv::resize(copy, small, s, 0, 0, cv::INTER_AREA);
      level_bank.push_back(small);
    }
    bank_pyramid_.push_back(std::move(level_bank));
  }
}

cv::Size2d TrackerImpl::target_size_px() const { return {box_size_.width * scale_, box_size_.height * scale_}; }

cv::Size TrackerImpl::size_model(cv::Size box) {
  box_size_ = box;
  scale_ = 1.0;
  const cv::Size inner(std::max(params.min_template_px, static_cast<int>(std::lround(box.width * params.template_inner_fraction))),
                       std::max(params.min_template_px, static_cast<int>(std::lround(box.height * params.template_inner_fraction))));
  model_f_ = model_factor(params, inner);
  model_size_ = {std::max(params.min_template_px, static_cast<int>(std::lround(inner.width * model_f_))),
                 std::max(params.min_template_px, static_cast<int>(std::lround(inner.height * model_f_)))};
  model_f_ = static_cast<double>(model_size_.width) / inner.width;  // exact for x; y within half a pixel
  return inner;
}

void TrackerImpl::reset_state(double t_s, bool from_stored) {
  kf_ = KalmanFilter(kalman_config(params));
  history_ = ScoreHistory(params.score_history);
  angle_deg_ = 0.0;
  missed_frames_ = 0.0;
  weak_run_ = 0;
  pending_shift_ = {};
  scale_hint_ = 0.0;
  t_prev_s_ = t_s;
  state = TrackState::Acquiring;
  whole_frame_next_ = from_stored;
  first_update_ = !from_stored;
  appearance_ = Appearance{};
}

skytrack::expected<void, TrackError> TrackerImpl::init(const cv::Mat& frame, const cv::Rect& box, double t_s) {
  initialised_ = false;
  if (!params.validate().empty()) return skytrack::unexpected(TrackError::InvalidParams);
  if (!std::isfinite(t_s)) return skytrack::unexpected(TrackError::NonFiniteInput);
  if (auto ok = check_frame(frame, true); !ok) return ok;
  if (box.width <= 0 || box.height <= 0) return skytrack::unexpected(TrackError::EmptyTemplate);
  if (box.width > frame.cols || box.height > frame.rows) return skytrack::unexpected(TrackError::TemplateLargerThanFrame);
  if ((box & cv::Rect(0, 0, frame.cols, frame.rows)) != box) return skytrack::unexpected(TrackError::BoxOutsideFrame);
  if (std::min(box.width, box.height) < params.min_template_px) return skytrack::unexpected(TrackError::TemplateTooSmall);
  to_grey(frame);
  const cv::Size inner = size_model(box.size());
  const cv::Point2d centre(box.x + 0.5 * box.width, box.y + 0.5 * box.height);
  cv::Mat model(model_size_, CV_8UC1);
  if (model_f_ == 1.0 && inner == box.size()) {
    grey_(box).copyTo(model);  // the paper: the operator's patch itself
  } else {
    sample_at(centre, 0.0, k_frame_per_model(1.0), model_size_, model);
  }
  if (auto ok = set_template(model); !ok) return ok;
  build_banks(grey_, centre, cv::Mat());
  frame_size_ = frame.size();
  frame_type_ = frame.type();
  reset_state(t_s, false);
  kf_.reset({centre.x, centre.y});
  if (params.appearance == AppearanceModel::CorrelationFilter) init_appearance(frame, centre);
  initialised_ = true;
  return {};
}

skytrack::expected<void, TrackError> TrackerImpl::init_from_template(const cv::Mat& patch, double t_s) {
  initialised_ = false;
  if (!params.validate().empty()) return skytrack::unexpected(TrackError::InvalidParams);
  if (!std::isfinite(t_s)) return skytrack::unexpected(TrackError::NonFiniteInput);
  if (patch.empty()) return skytrack::unexpected(TrackError::EmptyTemplate);
  if (patch.type() != CV_8UC1 && patch.type() != CV_8UC3) return skytrack::unexpected(TrackError::FrameTypeMismatch);
  if (std::min(patch.cols, patch.rows) < params.min_template_px) return skytrack::unexpected(TrackError::TemplateTooSmall);
  cv::Mat grey_patch;
  if (patch.channels() == 3) {
    cv::cvtColor(patch, grey_patch, cv::COLOR_BGR2GRAY);
  } else {
    grey_patch = patch;
  }
  const cv::Size inner = size_model(patch.size());
  const cv::Mat full_patch = grey_patch;
  grey_patch = grey_patch(cv::Rect((patch.cols - inner.width) / 2, (patch.rows - inner.height) / 2, inner.width, inner.height));
  cv::Mat model;
  cv::resize(grey_patch, model, model_size_, 0, 0, cv::INTER_AREA);
  if (auto ok = set_template(model); !ok) return ok;
  grey_.release();
  build_banks(cv::Mat(), {}, full_patch);  // no context around a stored patch: zero corners
  frame_type_ = -1;
  reset_state(t_s, true);  // the appearance model is learnt on the first frame the template is found in
  initialised_ = true;
  return {};
}

skytrack::expected<void, TrackError> TrackerImpl::init_from_template(const cv::Mat& patch, double t_s,
                                                                    cv::Point2d centre_px) {
  if (!std::isfinite(centre_px.x) || !std::isfinite(centre_px.y)) return skytrack::unexpected(TrackError::NonFiniteInput);
  if (auto ok = init_from_template(patch, t_s); !ok) return ok;
  kf_.reset({centre_px.x, centre_px.y});
  whole_frame_next_ = false;
  first_update_ = true;  // placed where it was cut, maybe seconds ago
  return {};
}

void TrackerImpl::set_scale_hint(double scale) {
  if (std::isfinite(scale) && scale > 0.0) scale_hint_ = scale;
}

void TrackerImpl::add_image_shift(cv::Point2d shift_px) {
  if (std::isfinite(shift_px.x) && std::isfinite(shift_px.y)) pending_shift_ += shift_px;
}

TrackerImpl::SearchWindow TrackerImpl::search_window(bool capped) {
  SearchWindow w;
  const cv::Rect frame_rect(0, 0, grey_.cols, grey_.rows);
  w.predicted = {kf_.x()(0), kf_.x()(1)};
  const cv::Size2d target = target_size_px();
  const double side = std::max(target.width, target.height);
  const double sd = std::sqrt(std::max(kf_.P()(0, 0), kf_.P()(1, 1)));
  const double floor_px = std::max(params.window_min_margin_px, params.window_min_margin_rel * side);
  double cap_px = capped ? params.window_max_margin_rel * side : static_cast<double>(std::max(grey_.cols, grey_.rows));
  if (next_margin_cap_px_ > 0.0) cap_px = std::min(cap_px, next_margin_cap_px_);
  next_margin_cap_px_ = 0.0;
  w.margin = std::clamp(params.window_sigmas * sd, floor_px, std::max(floor_px, cap_px));
  w.window = cv::Rect(static_cast<int>(std::floor(w.predicted.x - 0.5 * target.width - w.margin)),
                      static_cast<int>(std::floor(w.predicted.y - 0.5 * target.height - w.margin)),
                      static_cast<int>(std::ceil(target.width + 2.0 * w.margin)),
                      static_cast<int>(std::ceil(target.height + 2.0 * w.margin)));
  // LOST when the window would cover the whole frame (the paper), or after lost_after_misses misses.
  if (state != TrackState::Lost && !whole_frame_next_ && (w.window & frame_rect) == frame_rect) state = TrackState::Lost;
  return w;
}

void TrackerImpl::update_zncc(const SearchWindow& w, TrackResult& r) {
  const cv::Rect frame_rect(0, 0, grey_.cols, grey_.rows);
  const cv::Point2d predicted = w.predicted;
  const double margin = w.margin;
  const cv::Rect window = w.window;
  detail::Detection d;
  detail::Detection near;  // the best peak close to the prediction (warp search with consistent_ratio)
  const bool whole_frame = whole_frame_next_ || state == TrackState::Lost;
  if (whole_frame) {
    d = redetect_whole_frame();
    r.search_window = frame_rect;
  } else if (params.warp_window) {
    const double k = k_frame_per_model(scale_);
    const double frame_side = std::max(grey_.cols, grey_.rows);  // bounds the window (and its buffer)
    // Where a weak peak would still be consistent with the prediction: d² ≤ consistent_chi2 along the
    // larger axis of the innovation covariance S = P + R.
    const double s_max = std::max(kf_.P()(0, 0), kf_.P()(1, 1)) + params.measurement_var_px2;
    d = search_window_warp(predicted, std::min(margin, frame_side) / k, angle_deg_, params.track_rotation_span_deg,
                           params.track_rotation_step_deg, params.consistent_ratio > 0.0 ? &near : nullptr,
                           std::sqrt(params.consistent_chi2 * s_max) / k);
    r.search_window = window & frame_rect;
  } else {
    r.search_window = window & frame_rect;
    d = search_window_bank(r.search_window);
  }

  if (d.found && !(std::isfinite(d.centre.x) && std::isfinite(d.centre.y))) d.found = false;
  bool weak = false;
  if (!d.found && !whole_frame) {
    if (accept_weak(d)) {
      d.found = weak = true;
    } else if (near.score > -2.0 && accept_weak(near)) {
      d = near;
      d.found = weak = true;
    }
  }
  if (d.found && whole_frame) {
    kf_.reset({d.centre.x, d.centre.y});  // sec. III.D step 1: the detection is the initial state
  } else if (d.found) {
    const bool bypass = !history_.empty() && d.score >= params.gate_bypass_ratio * history_.median();
    const KalmanUpdate u = kf_.update({d.centre.x, d.centre.y}, bypass ? 0.0 : params.gate_chi2);
    r.innovation = u.innovation;
    r.mahalanobis2 = u.mahalanobis2;
    if (!u.accepted) {
      r.gated_out = true;
      d.found = false;
    }
  }

  if (d.found) {
    whole_frame_next_ = false;
    missed_frames_ = 0.0;
    weak_run_ = weak ? weak_run_ + 1 : 0;
    state = TrackState::Tracking;
    if (!weak) {
      maybe_update_template(d);
      history_.push(d.score);
    }
    angle_deg_ = d.angle_deg;
    scale_ = std::exp((1.0 - params.scale_learning_rate) * std::log(scale_) +
                      params.scale_learning_rate * std::log(d.scale));
  } else {
    missed_frames_ += frame_periods_;  // weak_run_ goes on: only a strong detection ends a run of weak ones
    if (state == TrackState::Tracking) state = TrackState::Coasting;
    if ((state == TrackState::Coasting || state == TrackState::Acquiring) && !whole_frame_next_ &&
        missed_frames_ >= params.lost_after_misses)
      state = TrackState::Lost;
  }

  r.found = d.found;
  r.weak = weak;
  r.score = std::max(0.0, d.score);
  r.rotation_deg = d.found ? d.angle_deg : angle_deg_;
  r.scale = scale_;
  r.state = state;
  r.position = {kf_.x()(0), kf_.x()(1)};
  const cv::Size2d size = target_size_px();
  r.box = cv::Rect2d(r.position.x - 0.5 * size.width, r.position.y - 0.5 * size.height, size.width, size.height);
}

skytrack::expected<TrackResult, TrackError> TrackerImpl::update(const cv::Mat& frame, double t_s) {
  const auto started = std::chrono::steady_clock::now();
  if (!initialised_) return skytrack::unexpected(TrackError::NotInitialised);
  if (auto ok = check_frame(frame, false); !ok) return skytrack::unexpected(ok.error());
  if (!std::isfinite(t_s)) return skytrack::unexpected(TrackError::NonFiniteInput);
  if (t_s <= t_prev_s_) return skytrack::unexpected(TrackError::TimeNotIncreasing);
  if (frame_type_ < 0) {  // first frame after init_from_template
    if (box_size_.width > frame.cols || box_size_.height > frame.rows)
      return skytrack::unexpected(TrackError::TemplateLargerThanFrame);
    frame_size_ = frame.size();
    frame_type_ = frame.type();
  }
  to_grey(frame);
  frame_periods_ = (t_s - t_prev_s_) / params.kalman_time_unit_s;
  kf_.predict(frame_periods_);
  t_prev_s_ = t_s;
  if (params.use_image_shift && (pending_shift_.x != 0.0 || pending_shift_.y != 0.0))
    kf_.shift({pending_shift_.x, pending_shift_.y});
  pending_shift_ = {};
  if (params.use_scale_hint && scale_hint_ > 0.0) scale_ = std::clamp(scale_hint_, params.scale_min, params.scale_max);
  scale_hint_ = 0.0;

  TrackResult r;
  const bool was_lost = state == TrackState::Lost;
  // An init frame long before this one (Params::fresh_init_periods): the filter learnt there would take
  // whatever now lies at the old place for the target (its first answer has no history to refuse it).
  const bool stale_init = first_update_ && frame_periods_ > params.fresh_init_periods;
  first_update_ = false;
  if (stale_init) appearance_ = Appearance{};
  const SearchWindow w = search_window(!stale_init);
  if (cf_active()) {
    update_cf(frame, w, r);
  } else {
    update_zncc(w, r);
    if (params.appearance == AppearanceModel::CorrelationFilter && r.found) init_appearance(frame, r.position);
  }
  if (params.stop_when_lost && state == TrackState::Lost && !was_lost) {
    kf_.stop();
  }
  r.kalman = {kf_.x(), kf_.P()};
  r.process_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return r;
}

}  // namespace detail

Tracker::Tracker(Params params) : impl_(std::make_unique<detail::TrackerImpl>(params)) {}
Tracker::~Tracker() = default;
Tracker::Tracker(Tracker&&) noexcept = default;
Tracker& Tracker::operator=(Tracker&&) noexcept = default;

skytrack::expected<void, TrackError> Tracker::init(const cv::Mat& frame, const cv::Rect& box, double t_s) {
  return impl_->init(frame, box, t_s);
}
skytrack::expected<void, TrackError> Tracker::init_from_template(const cv::Mat& patch, double t_s) {
  return impl_->init_from_template(patch, t_s);
}
skytrack::expected<void, TrackError> Tracker::init_from_template(const cv::Mat& patch, double t_s,
                                                                cv::Point2d centre_px) {
  return impl_->init_from_template(patch, t_s, centre_px);
}
skytrack::expected<TrackResult, TrackError> Tracker::update(const cv::Mat& frame, double t_s) {
  return impl_->update(frame, t_s);
}
void Tracker::redetect_next() { impl_->redetect_next(); }
void Tracker::limit_next_margin(double margin_px) { impl_->limit_next_margin(margin_px); }
void Tracker::set_scale_hint(double scale) { impl_->set_scale_hint(scale); }
void Tracker::add_image_shift(cv::Point2d shift_px) { impl_->add_image_shift(shift_px); }
const Params& Tracker::params() const { return impl_->params; }
TrackState Tracker::state() const { return impl_->state; }

}  // namespace skytrack::tracking
