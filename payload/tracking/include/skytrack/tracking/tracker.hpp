#pragma once
// skytrack::tracking::Tracker — the paper's tracker (ZNCC eq. 1, 36 rotated templates eq. 2–3, Kalman
// search window eq. 7–12), with OpenCV's shape: init(frame, box), update(frame) → result or "not found
// this frame". Params::paper() is the paper exactly; Params::defaults() adds what real footage needs,
// every addition a switch in Params (see tracker-anchors.md for why the paper's method alone fails).
//
// Frames: CV_8UC1 (grey) or CV_8UC3 (BGR), the same size and type for every update() after init().
// Positions are frame pixels, x right, y down, origin at the top-left corner of the image (cv::Rect's
// convention): a box {x, y, w, h} has its centre at (x + w/2, y + h/2).
#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <skytrack/shared/expected.hpp>
#include <skytrack/shared/validation.hpp>

namespace skytrack::tracking {

// Track state machine (DESIGN.md):
//
//  ACQUIRING ──found──▶ TRACKING ──missed──▶ COASTING ──missed N / window > frame──▶ LOST ──▶ (whole-frame search)
//      ▲                    ▲                    │                                     │
//      └── new template ────┴──────found─────────┴──────────────found──────────────────┘
//
// ACQUIRING: after init(); init() searches a window around the given box, init_from_template() the
// whole frame (or, given a centre, a window around it). COASTING: no detection this frame, the Kalman prediction goes on and its window grows.
// LOST: the window is no longer worth searching; every update() searches the whole frame.
enum class TrackState { Acquiring, Tracking, Coasting, Lost };
[[nodiscard]] std::string_view to_string(TrackState state);

enum class TrackError {
  EmptyTemplate,            // the box/patch has no pixels
  ZeroVarianceTemplate,     // a flat patch: ZNCC (eq. 1) is undefined
  TemplateTooSmall,         // smaller than Params::min_template_px on a side
  TemplateLargerThanFrame,  // the patch does not fit in the frame
  EmptyFrame,
  FrameTypeMismatch,        // not CV_8UC1/CV_8UC3, or not the type given to init()
  FrameSizeMismatch,        // not the size given to init()
  NotInitialised,           // update() before a successful init()
  BoxOutsideFrame,          // init() box not inside the frame
  InvalidParams,            // Params::validate() failed (the constructor keeps them; init() refuses)
  NonFiniteInput,           // a NaN/inf time stamp or hint
  TimeNotIncreasing,        // t_s not after the previous frame's
};
[[nodiscard]] std::string_view to_string(TrackError error);

// How the rotated copies of the template (eq. 2–3, s = 1) are made.
enum class RotationCopies {
  ZeroCorners,  // the paper: warpAffine of the w×h patch about its centre; pixels that come from outside
                // the patch are 0 (BORDER_CONSTANT). Tolerates only about ±3–5° between copies.
  Context,      // each copy is the centre w×h of a rotated larger patch cut from the frame around the target
                // (side = the patch diagonal), so every copy is filled with real pixels.
};

// Where a detection comes from in one score map.
enum class DetectionRule {
  CentroidAboveThreshold,  // the paper: centroid of all positions (all rotations) with ZNCC ≥ match_threshold
  BestPeak,                // the best peak, accepted by the relative rule below (Params::relative_*)
};

// What finds the target in each frame while tracking.
enum class AppearanceModel {
  Zncc,               // the paper: ZNCC of the grey template (and its rotated copies), eq. 1–3
  CorrelationFilter,  // a correlation filter on FHOG + grey with a colour-histogram likelihood and a DSST scale
                      // filter (Staple/DSST, detail/appearance.hpp); the ZNCC template proposes candidates for
                      // the whole-frame re-detection, which the filter verifies
};

struct Params {
  // --- Detection: ZNCC (eq. 1, cv::matchTemplate TM_CCOEFF_NORMED) ---
  DetectionRule detection = DetectionRule::CentroidAboveThreshold;
  double match_threshold = 0.9;       // absolute ZNCC for a match (paper 0.9); with relative_decision the floor
  bool relative_decision = false;     // accept a peak relative to the recent accepted scores, not one number
  double relative_ratio = 0.7;        // accept when score ≥ relative_ratio × median of the recent scores
  int score_history = 20;             // how many recent accepted scores the median uses
  double min_peak_sharpness = 0.0;    // peak minus the map's mean, in map standard deviations (0 = off)
  bool subpixel_peak = false;         // parabola fit through the peak and its 4 neighbours
  int min_template_px = 4;            // smallest template side accepted by init()
  int zncc_blocks = 1;                // the warp-window search scores each block of an n×n split of the
                                      // template by its own ZNCC, averaged: robust to a shadow across part of
                                      // it (1 = one ZNCC over the whole template)

  // --- Model resolution: the template is resampled to about this many pixels (0 = frame pixels) ---
  double model_area_px = 0.0;         // e.g. 1024 ⇒ a 355x255 target is matched as 38x27; cost ∝ this
  double template_inner_fraction = 1.0;  // the template is the central fraction of the box (per side): less
                                         // background in it to drift with; the box reported keeps its size

  // --- Rotation bank (eq. 2–3, s = 1) ---
  int rotation_copies = 36;                                 // copies at 360°/N (paper: 36, 10°)
  RotationCopies rotation_copy_mode = RotationCopies::ZeroCorners;
  bool warp_window = false;          // while tracking, rotate/scale the search window instead of the template
                                      // (any angle, no corners) — only the upright model template is matched
  double track_rotation_span_deg = 180.0;  // while tracking, search angles within ± this of the last (180 = all)
  double track_rotation_step_deg = 10.0;   // angle step inside that span (warp_window) / the bank's step

  // --- Scale (the paper assumes none; its conclusion proposes scale from altitude) ---
  int scale_count = 1;                // scales searched around the current one per frame (1 = off, odd)
  double scale_step = 1.03;           // ratio between neighbouring scales
  double scale_penalty = 0.0;         // subtracted from the score per scale step away from the current
  double scale_min = 0.2, scale_max = 5.0;  // clamp of the cumulative scale
  double scale_learning_rate = 1.0;   // the scale moves this fraction (in log) toward the best one per frame
  bool use_scale_hint = true;         // set_scale_hint() replaces the current scale

  // --- Template update (paper: fixed template) ---
  double template_update_rate = 0.0;  // blend weight of the new appearance per accepted frame (0 = off)
  double template_update_min_ratio = 0.85;  // update only when score ≥ this × recent median
  double anchor_min_zncc = 0.0;       // refuse an update whose template scores below this against the original
  double anchor_weight = 0.0;         // score map = (1 − w)·ZNCC(current) + w·ZNCC(original): the original keeps
                                      // the running template from drifting in position and scale (0 = off)

  // --- Kalman filter: state (x, y, vx, vy) px, A eq. 7, Q eq. 8–10, H eq. 11, R eq. 12 ---
  double kalman_sigma = 0.4;          // σ1..σ4 of eq. 8–10 (paper 0.4)
  double kalman_time_unit_s = 1.0 / 30.0;  // dt in A and Q is (t_k − t_k−1) / this: the paper's σ is per
                                           // frame at its nominal rate; a dropped frame gives dt = 2
  double measurement_var_px2 = 1.0;   // R = this · I (paper: I, eq. 12)
  double initial_position_var_px2 = 1.0;   // P0 position block
  double initial_velocity_var = 4.0;       // P0 velocity block, (px per time unit)²
  double gate_chi2 = 0.0;             // reject a measurement whose Mahalanobis d² exceeds this (0 = off)
  double gate_bypass_ratio = 1.0;     // ...unless its score ≥ this × recent median (≥ 1 = never bypass)
  // A weak peak where the filter expects the target: a peak the relative rule refuses is still accepted
  // when its score ≥ consistent_ratio × recent median and its Mahalanobis d² ≤ consistent_chi2 (a shadow
  // or glare on the target lowers the score, not the position). It corrects the filter but neither enters
  // the score history nor updates the template; at most consistent_max_run of them until the next strong
  // detection (an occluder at the prediction cannot hold the track). consistent_ratio = 0: off.
  double consistent_ratio = 0.0;
  double consistent_chi2 = 4.0;
  int consistent_max_run = 3;

  // --- Search window: centred on the prediction, half-size = window_sigmas·sqrt(P) + template half-size ---
  double window_sigmas = 3.0;
  double window_min_margin_px = 0.0;  // lower bound on window_sigmas·sqrt(P) in frame pixels
  double window_min_margin_rel = 0.0; // ...and in units of the target's larger side
  double window_max_margin_rel = 1e9; // upper bound in units of the target's larger side

  // --- State machine ---
  // The first update after init() comes within this many frame periods of the init frame when the two are
  // a sequence's neighbours (10 fps is 3). Later than that (a selection cut from a frame buffered seconds
  // ago), the target may be anywhere its covariance allows: that first search is the whole covariance
  // window (no window_max_margin_rel cap; LOST, so a whole-frame search, when it covers the frame), and the
  // correlation filter learnt on the old frame is dropped, so the ZNCC bank acquires and the filter learns
  // again where the target is found (as for a stored patch).
  double fresh_init_periods = 6.0;
  int lost_after_misses = 1000000;    // COASTING → LOST after missing the target for this many frame periods
                                      // (kalman_time_unit_s each: a dropped frame counts; paper: when the
                                      // window outgrows the frame)
  bool stop_when_lost = false;        // on LOST the Kalman velocity is zeroed (KalmanFilter::stop): the estimate
                                      // stays where the target was last seen, moved only by add_image_shift(),
                                      // instead of running on at a velocity nothing confirms — a gimbal that
                                      // follows the estimate holds there, where the target is likeliest to
                                      // reappear (the paper's filter just keeps predicting)

  // --- Whole-frame re-detection (start of init_from_template, and LOST) ---
  int pyramid_levels = 0;             // 0 = brute force at full resolution (paper); n = halve n times first
  int pyramid_min_template_px = 8;    // don't go coarser than a template side of this many px
  int redetect_candidates = 3;        // coarse peaks refined at full resolution
  double redetect_ratio = 0.8;        // a re-detection needs score ≥ this × recent median (relative mode);
                                      // the initial filter's (redetect_initial_model): peak and APCE both

  // --- Ego-motion: add_image_shift() moves the prediction (and a template hint) ---
  bool use_image_shift = true;

  // --- Appearance model (beyond the paper); literature defaults: Staple (Bertinetto et al. 2016), DSST
  //     (Danelljan et al. 2014), LMCF (Wang et al. 2017) ---
  AppearanceModel appearance = AppearanceModel::Zncc;
  double cf_padding = 1.0;                  // context: patch = box + this·(w + h)/2 per dimension (Staple 1)
  double cf_template_area_px = 150.0 * 150.0;  // the patch is resampled to about this area (Staple 150²)
  int cf_cell_px = 4;                       // FHOG cell (4 in KCF, DSST, Staple)
  double cf_lambda = 1e-3;                  // filter regulariser λ (Staple 1e-3)
  double cf_output_sigma_factor = 1.0 / 16.0;  // Gaussian label σ = √(w·h)·this (Staple, DSST 1/16)
  double cf_learning_rate = 0.01;           // filter update rate η per frame period (Staple 0.01), compounded
                                            // over the periods a frame stands for (also the two below)
  double colour_merge = 0.3;                // response = (1 − m)·filter + m·colour (Staple 0.3; 0 = no colour)
  int colour_bins = 32;                     // histogram bins per channel (Staple 32)
  double colour_learning_rate = 0.04;       // colour histograms' update rate (Staple 0.04)
  double colour_inner_padding = 0.2;        // object histogram: the box shrunk by this·(w + h)/2 (Staple 0.2)
  int scale_filter_scales = 33;             // scale samples (DSST 33; 0 = no scale filter)
  double scale_filter_step = 1.02;          // DSST a
  double scale_filter_learning_rate = 0.025;  // DSST η
  double scale_filter_max_area_px = 512.0;  // DSST's scale sample size bound
  // Confidence (LMCF's rule): a frame is confident when its response peak ≥ confident_peak_ratio × and its
  // APCE ≥ confident_apce_ratio × their medians over the last score_history confident frames. Only
  // confident frames update the model. A peak that is not confident but ≥ weak_peak_ratio × the median
  // (and, with gate_chi2 > 0, within that Mahalanobis d² of the prediction) still corrects the Kalman
  // filter (COASTING, following it); below, the frame is a miss (COASTING on the prediction alone).
  double confident_peak_ratio = 0.7;        // LMCF β1
  double confident_apce_ratio = 0.45;       // LMCF β2
  double weak_peak_ratio = 0.5;
  bool kalman_search_centre = true;         // search around the Kalman prediction (false: the last position)
  int max_search_tiles = 9;                 // a window wider than one patch is covered by up to this many
                                            // patches; wider still, it is searched like a re-detection
  bool redetect_candidates_zncc = true;     // re-detection: the ZNCC whole-frame peaks as candidates (besides
                                            // the last position), each verified by the filter
  bool redetect_initial_model = true;       // re-detection also verifies them with the filter learnt at init
                                            // and never since (TLD's and LCT's long-term check): a target that
                                            // looks again as it was selected is re-acquired, though the learnt
                                            // model drifted from it; the learnt model restarts there

  static Params paper();     // the paper, exactly
  static Params defaults();  // what works on real footage (tracker-anchors.md)
  [[nodiscard]] FieldErrors validate() const;  // every bad field (empty = valid)

 private:
  void validate_appearance(FieldErrors& out) const;
};

struct KalmanSnapshot {
  Eigen::Vector4d x = Eigen::Vector4d::Zero();  // (x, y, vx, vy): px, px per kalman_time_unit_s
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
};

struct TrackResult {
  bool found = false;           // false = "not found this frame" (not a failure: the object may be hidden)
  cv::Point2d position;         // sub-pixel, frame pixels (Kalman estimate; the prediction when not found)
  cv::Rect2d box;               // the target box in frame pixels
  double score = 0.0;           // ZNCC of the detection (best peak), 0 when none
  double rotation_deg = 0.0;    // of the target relative to the template, counter-clockwise
  double scale = 1.0;           // of the target relative to the template
  TrackState state = TrackState::Acquiring;
  cv::Rect search_window;       // the window searched this frame (whole frame when re-detecting)
  KalmanSnapshot kalman;        // after this frame's correction (or prediction only)
  Eigen::Vector2d innovation = Eigen::Vector2d::Zero();  // z − Hx⁻ when measured (px)
  double mahalanobis2 = 0.0;    // d² of that innovation
  bool gated_out = false;       // a detection existed but the Kalman gate rejected it
  bool weak = false;            // accepted as a weak peak at the prediction (Params::consistent_ratio)
  double process_ms = 0.0;      // time spent in update()
};

namespace detail {
class TrackerImpl;
}

class Tracker {
 public:
  explicit Tracker(Params params = Params::defaults());
  ~Tracker();
  Tracker(Tracker&&) noexcept;
  Tracker& operator=(Tracker&&) noexcept;
  Tracker(const Tracker&) = delete;
  Tracker& operator=(const Tracker&) = delete;

  // Operator selection: cut the template from `frame` at `box`; tracking starts there.
  [[nodiscard]] skytrack::expected<void, TrackError> init(const cv::Mat& frame, const cv::Rect& box, double t_s);
  // Stored template (autonomous mode): whole-frame search from the next update.
  [[nodiscard]] skytrack::expected<void, TrackError> init_from_template(const cv::Mat& patch, double t_s);
  // A template from elsewhere with a prior on where the target was at t_s (frame pixels of the frames
  // to come): the Kalman filter starts there, so the first update searches the window around its
  // prediction, not the whole frame; not found there, the window grows and LOST searches everywhere.
  // (The ground station's own patch of a selection whose frame the payload no longer has.)
  [[nodiscard]] skytrack::expected<void, TrackError> init_from_template(const cv::Mat& patch, double t_s,
                                                                        cv::Point2d centre_px);
  // t_s: capture time in seconds (any epoch, increasing) → the real dt in A and Q.
  [[nodiscard]] skytrack::expected<TrackResult, TrackError> update(const cv::Mat& frame, double t_s);

  // The next update searches the whole frame (re-detection, as in LOST): the caller knows the target may
  // be anywhere by now (a selection seconds old), where a window around the old place would hold only
  // background, whose best peak the first search (no score history yet) would take.
  void redetect_next();
  // The next update's search margin (frame px around the target) is at most this: the caller knows how far
  // the target can have gone (a placed template: its speed bound × the age of the frame it was cut from),
  // where the Kalman covariance, grown over seconds from the paper's σ, would cover the frame.
  void limit_next_margin(double margin_px);
  // Scale of the target relative to the template, e.g. from altitude (altitude_at_init / altitude_now).
  void set_scale_hint(double scale);
  // Image motion the gimbal itself causes since the last update (px, added to the next prediction).
  void add_image_shift(cv::Point2d shift_px);

  [[nodiscard]] const Params& params() const;
  [[nodiscard]] TrackState state() const;

 private:
  std::unique_ptr<detail::TrackerImpl> impl_;
};

}  // namespace skytrack::tracking
