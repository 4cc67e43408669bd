#pragma once
// The OTB measures (Wu, Lim, Yang, "Online Object Tracking: A Benchmark", CVPR 2013), as its toolkit
// computes them, over the scored frames of one sequence:
//   precision(t) = share of scored frames whose centre error is <= t px, t = 0, 1, ..., 50;
//   success(t)   = share of scored frames whose IoU is > t, t = 0, 0.05, ..., 1;
//   precision20  = precision(20); success AUC = mean of success(t) over the 21 thresholds.
// A scored frame where the tracker reported nothing is a miss: infinite centre error, IoU 0.
// Re-acquisitions: how often the tracker, after one or more frames without a box (scored or not: the
// target may have been hidden), reported a box on the target again (centre error <= 20 px on a scored
// frame) — what a whole-frame re-detection is for.
// Boxes are in pixels of the ORIGINAL frame (the runner divides out --scale before scoring), so
// 20 px means 20 original pixels whatever the evaluation scale.
#include <cstddef>
#include <span>
#include <vector>

#include <opencv2/core/types.hpp>

namespace skytrack::eval {

inline constexpr int kPrecisionMaxPx = 50;        // precision curve: thresholds 0..50 px, step 1
inline constexpr int kSuccessSteps = 20;          // success curve: thresholds 0..1, step 1/20
inline constexpr double kPrecisionFigurePx = 20.0;

struct FrameRecord {
  bool scored = false;    // the ground truth counts for this frame
  bool reported = false;  // the tracker gave a box
  cv::Rect2d truth;       // original pixels
  cv::Rect2d box;         // original pixels; meaningful when reported
};

[[nodiscard]] double iou(const cv::Rect2d& a, const cv::Rect2d& b);
[[nodiscard]] double centre_error_px(const cv::Rect2d& a, const cv::Rect2d& b);

[[nodiscard]] std::vector<double> precision_thresholds_px();  // 51 values
[[nodiscard]] std::vector<double> success_thresholds();       // 21 values

struct Score {
  std::size_t scored_frames = 0;
  double precision20 = 0.0;
  double success_auc = 0.0;
  double lost_fraction = 0.0;          // share of scored frames where the tracker reported nothing
  std::size_t reacquisitions = 0;
  std::vector<double> precision_curve;  // at precision_thresholds_px()
  std::vector<double> success_curve;    // at success_thresholds()
};

// All zero (and empty curves of zeros) when no frame is scored.
[[nodiscard]] Score score(std::span<const FrameRecord> frames);

struct Timing {
  double median_ms = 0.0;  // the middle value; the mean of the two middle ones for an even count
  double mean_ms = 0.0;
};
[[nodiscard]] Timing timing(std::span<const double> update_ms);

}  // namespace skytrack::eval
