#pragma once
// The tracker's implementation (private): state, buffers, and the search steps.
#include <skytrack/tracking/detail/appearance.hpp>
#include <skytrack/tracking/detail/kalman.hpp>
#include <skytrack/tracking/detail/matching.hpp>
#include <skytrack/tracking/tracker.hpp>

#include <opencv2/core.hpp>

#include <array>
#include <optional>
#include <vector>

namespace skytrack::tracking::detail {

// One candidate detection in frame pixels.
struct Detection {
  bool found = false;
  cv::Point2d centre;
  double score = 0.0;
  double sharpness = 0.0;
  double angle_deg = 0.0;
  double scale = 1.0;
};

// Median of the last N accepted scores (ring buffer, no allocation after construction).
class ScoreHistory {
 public:
  explicit ScoreHistory(int capacity);
  void push(double score);
  void clear() { count_ = 0; next_ = 0; }
  [[nodiscard]] bool empty() const { return count_ == 0; }
  [[nodiscard]] bool full() const { return count_ == static_cast<int>(values_.size()); }
  [[nodiscard]] double median() const;

 private:
  std::vector<double> values_;
  mutable std::vector<double> scratch_;
  int count_ = 0;
  int next_ = 0;
};

class TrackerImpl {
 public:
  explicit TrackerImpl(Params params);

  skytrack::expected<void, TrackError> init(const cv::Mat& frame, const cv::Rect& box, double t_s);
  skytrack::expected<void, TrackError> init_from_template(const cv::Mat& patch, double t_s);
  skytrack::expected<void, TrackError> init_from_template(const cv::Mat& patch, double t_s, cv::Point2d centre_px);
  void redetect_next() { whole_frame_next_ = true; }
  void limit_next_margin(double margin_px) {
    if (std::isfinite(margin_px) && margin_px > 0.0) next_margin_cap_px_ = margin_px;
  }
  skytrack::expected<TrackResult, TrackError> update(const cv::Mat& frame, double t_s);
  void set_scale_hint(double scale);
  void add_image_shift(cv::Point2d shift_px);

  Params params;
  TrackState state = TrackState::Acquiring;

 private:
  struct SearchWindow {
    cv::Point2d predicted;  // the Kalman prediction (frame px)
    double margin = 0.0;    // window_sigmas·σ, bounded (frame px)
    cv::Rect window;        // the target box grown by the margin (may reach past the frame)
  };
  // Also: LOST when the window covers the frame (the paper). `capped`: the margin at most
  // window_max_margin_rel of the target's side (false: the covariance alone, bounded by the frame).
  SearchWindow search_window(bool capped);
  void update_zncc(const SearchWindow& w, TrackResult& r);  // the paper's path (and the CF's first lock)

  // The correlation-filter path (tracker_cf.cpp).
  [[nodiscard]] bool cf_active() const {
    return params.appearance == AppearanceModel::CorrelationFilter && appearance_.ready();
  }
  void init_appearance(const cv::Mat& frame, cv::Point2d centre);
  void update_cf(const cv::Mat& frame, const SearchWindow& w, TrackResult& r);
  // The best peak of the patches (beside the one at `centre`) that cover the window; nullopt when one
  // patch covers it, or (with `wide`) when it needs more than max_search_tiles of them.
  [[nodiscard]] std::optional<Located> cf_search_tiles(const cv::Mat& frame, const SearchWindow& w,
                                                       cv::Point2d centre, bool& wide);
  [[nodiscard]] bool warming_up() const;  // no confident frame since init: no medians yet
  void finish_cf(TrackResult& r) const;
  // Re-detection: the best filter response at the last position and the ZNCC whole-frame candidates;
  // only candidates inside `within` count. When none is confident, the initial filter's best confident
  // one, with `by_initial` set and `at_scale` the scale it was found at.
  [[nodiscard]] std::optional<Located> cf_redetect(const cv::Mat& frame, const cv::Rect& within, bool& by_initial,
                                                   double& at_scale);
  [[nodiscard]] bool confident(const Located& l) const;
  [[nodiscard]] bool confident_initial(const Located& l) const;  // against the first full history's medians
  [[nodiscard]] bool weak(const Located& l) const;  // not confident, but followed (Params::weak_peak_ratio)
  enum class Acceptance { Confident, Weak, Redetected };  // Redetected restarts the Kalman filter there
  void cf_accept(const cv::Mat& frame, const Located& l, Acceptance how, TrackResult& r);
  [[nodiscard]] double per_period(double rate) const;  // a learning rate per period, over this update's dt

  skytrack::expected<void, TrackError> check_frame(const cv::Mat& frame, bool at_init) const;
  void to_grey(const cv::Mat& frame);
  // Both inits: box_size_, scale 1, model_f_ and model_size_ for a template of `box` frame px; returns
  // the inner part of the box the model is learnt from (Params::template_inner_fraction).
  cv::Size size_model(cv::Size box);
  // Both inits: the filter, histories and search state as after a fresh start at t_s. A stored
  // template (`from_stored`) has no position yet, so its first update searches the whole frame.
  void reset_state(double t_s, bool from_stored);
  skytrack::expected<void, TrackError> set_template(const cv::Mat& model_template);
  void build_banks(const cv::Mat& grey, cv::Point2d centre, const cv::Mat& stored_patch);
  void allocate_buffers();

  // Searches; each returns the best detection it accepts by its own rule (found = false otherwise).
  Detection search_window_bank(const cv::Rect& window);                        // paper: rotated templates
  // `near` (optional): also the best peak within near_radius_model_px of the window centre, for accept_weak.
  Detection search_window_warp(cv::Point2d centre, double margin_model_px, double angle_centre_deg,
                               double angle_span_deg, double angle_step_deg, Detection* near = nullptr,
                               double near_radius_model_px = 0.0);   // warp the window
  // `refined` (optional): every refined candidate, best first.
  Detection redetect_whole_frame(std::vector<Detection>* refined = nullptr);
  bool accept(const Detection& d, double ratio) const;
  bool accept_weak(const Detection& d) const;  // Params::consistent_ratio: weak, but where it was expected
  void maybe_update_template(const Detection& d);

  [[nodiscard]] double k_frame_per_model(double scale) const { return scale / model_f_; }
  [[nodiscard]] cv::Size2d target_size_px() const;
  // Frame pyramid level L (built on demand) and the sampling there of a model image at c, α, k.
  const cv::Mat& level(int L);
  int level_for(double k) const;
  void sample_at(cv::Point2d c, double angle_deg, double k, cv::Size size, cv::Mat& out);
  static cv::Mat view(cv::Mat& buffer, cv::Size size, int type);  // grow-only buffer, ROI header of `size`

  KalmanFilter kf_;
  bool initialised_ = false;
  bool whole_frame_next_ = false;
  double next_margin_cap_px_ = 0.0;  // limit_next_margin(): > 0 bounds the next update's margin
  bool first_update_ = false;  // init() was the last call: Params::fresh_init_periods decides the next one
  cv::Size frame_size_;
  int frame_type_ = -1;
  double t_prev_s_ = 0.0;
  cv::Mat grey_;                 // reused grey conversion of the current frame
  std::vector<cv::Mat> pyr_;     // pyr_[0] = grey_, pyr_[L] = pyrDown(pyr_[L−1]), built on demand
  int pyr_built_ = 0;            // levels valid for this frame

  double model_f_ = 1.0;         // model px per frame px at scale 1
  cv::Size box_size_;            // template size in frame px (scale 1)
  cv::Size model_size_;          // template size in model px
  cv::Size bank_size_;           // rotated copies' size in model px (the whole box)
  cv::Mat templ_;                // current template (CV_8UC1, model px)
  cv::Mat templ_acc_;            // its running blend (CV_32FC1)
  cv::Mat anchor_;               // the original template
  std::vector<cv::Mat> bank_;    // rotated copies (paper: zero corners; default: context)
  std::vector<std::vector<cv::Mat>> bank_pyramid_;  // bank_ halved j times, j = 1..levels
  std::uint64_t bank_version_ = 0;  // bumped by build_banks (coarse_bank_'s cache key)
  std::uint64_t coarse_slice_ = 0;  // redetect_whole_frame: which slice of the copies, when they are spread

  double angle_deg_ = 0.0;
  double scale_ = 1.0;
  double scale_hint_ = 0.0;      // > 0 when a hint is pending
  cv::Point2d pending_shift_;
  double missed_frames_ = 0.0;   // time since the last detection, in frame periods (kalman_time_unit_s)
  double frame_periods_ = 1.0;   // this update's dt in frame periods (a dropped frame makes it 2)
  int weak_run_ = 0;             // consecutive weak acceptances (Params::consistent_max_run)
  ScoreHistory history_;

  cv::Mat window_buf_;           // preallocated sample/result buffers (ROI headers are used per frame)
  cv::Mat result_buf_;
  cv::Mat anchor_result_buf_;
  BlockZncc coarse_bank_;        // the whole-frame search's ZNCC: one coarse frame, every rotated copy
  BlockZncc blocks_;             // the warp search's ZNCC (Params::zncc_blocks), spectra shared across windows
  std::uint64_t templ_version_ = 0;   // bumped whenever templ_ / anchor_ change (BlockZncc's cache key)
  std::uint64_t anchor_version_ = 0;
  cv::Mat patch_buf_;
  cv::Mat coarse_frame_buf_;
  cv::Mat coarse_result_buf_;
  cv::Mat candidate_buf_;

  Appearance appearance_;        // Params::appearance == CorrelationFilter, once initialised on a frame
  ScoreHistory peak_history_{20};  // response peaks / APCE of the recent confident frames
  ScoreHistory apce_history_{20};
  // Params::redetect_initial_model: the filter as learnt at init, and the medians of the first full
  // history (how confident the filter was while the target still looked as selected).
  Appearance initial_appearance_;
  double initial_peak_ref_ = 0.0;
  double initial_apce_ref_ = 0.0;
  double initial_scale_ = 1.0;   // the scale it was learnt at
  cv::Point2d last_position_;    // of the last accepted detection
  std::vector<Detection> candidates_;
  std::vector<cv::Point2d> redetect_points_;  // cf_redetect's places to verify
};

}  // namespace skytrack::tracking::detail
