#pragma once
// DSST's scale filter (Danelljan, Häger, Shahbaz Khan, Felsberg, "Accurate Scale Estimation for Robust
// Visual Tracking", BMVC 2014): a 1-D correlation filter over S scale samples. Sample n (n = −(S−1)/2 ..
// (S−1)/2) is the target box at scale s·aⁿ around the position, resampled to a fixed model size (area at
// most max_area px), described by FHOG and weighted by a Hann window over n; the filter is learned against
// a Gaussian over n (σ = sigma_factor·√S) with the DCF update of dcf.hpp along the scale axis only.
// estimate() gives the factor aⁿ of the best sample (parabola-refined between samples).
#include <skytrack/tracking/detail/fhog.hpp>

#include <opencv2/core.hpp>

#include <vector>

namespace skytrack::tracking::detail {

struct ScaleFilterConfig {
  int scales = 33;             // S (DSST: 33)
  double step = 1.02;          // a (DSST: 1.02)
  double sigma_factor = 0.25;  // DSST: 1/4
  double lambda = 1e-2;        // DSST: 0.01
  double max_area_px = 512.0;  // DSST: 512 (32x16)
  int cell_px = 4;
};

class ScaleFilter {
 public:
  // target_px: the target's size in frame px at scale 1.
  void configure(const ScaleFilterConfig& config, cv::Size2d target_px);
  [[nodiscard]] bool trained() const { return trained_; }
  // grey: CV_8UC1 frame; scale: the current scale (relative to target_px).
  void train(const cv::Mat& grey, cv::Point2d centre, double scale, double rate);
  // The factor to multiply the current scale by (1 before the first train()).
  [[nodiscard]] double estimate(const cv::Mat& grey, cv::Point2d centre, double scale);

 private:
  void samples(const cv::Mat& grey, cv::Point2d centre, double scale);  // → samples_ (D × S, CV_32F)

  ScaleFilterConfig config_;
  cv::Size2d target_px_;
  cv::Size model_size_;   // px
  std::vector<float> window_;
  std::vector<float> factors_;  // aⁿ
  bool trained_ = false;
  Fhog fhog_;
  FeatureMaps features_;
  cv::Mat largest_;       // the largest sample's region, resampled once
  cv::Mat one_;           // one scale sample (model_size_)
  cv::Mat scratch_;
  cv::Mat samples_;       // D × S
  cv::Mat spec_;          // D × S complex (rows: one feature along the scales)
  cv::Mat label_spec_;    // 1 × S complex
  cv::Mat num_;           // D × S complex: conj(A)
  cv::Mat den_;           // 1 × S real
  cv::Mat product_;
};

}  // namespace skytrack::tracking::detail
