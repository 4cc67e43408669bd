#pragma once
// The default preset's appearance model: Staple's pair of complementary learners (Bertinetto et al., CVPR
// 2016) — a correlation filter on FHOG plus a grey channel (dcf.hpp, fhog.hpp) and a colour-histogram
// likelihood (colour_model.hpp), their responses merged as (1 − m)·filter + m·colour — with DSST's scale
// filter (scale_filter.hpp).
//
// Geometry: the patch is the target box plus padding·(w + h)/2 on each dimension (Staple's context; DSST
// and KCF pad by a factor of the size instead), centred on the target and resampled so its area is about
// template_area_px (template px), a whole number of cells on a DFT-friendly grid. That resolution is fixed at
// init(): the cost does not grow with the target, and a target at scale s is sampled from a patch s times
// as large. Frames: CV_8UC3 (BGR) or CV_8UC1; `grey` is the frame in grey (the caller converts once).
#include <skytrack/tracking/detail/colour_model.hpp>
#include <skytrack/tracking/detail/dcf.hpp>
#include <skytrack/tracking/detail/fhog.hpp>
#include <skytrack/tracking/detail/scale_filter.hpp>

#include <opencv2/core.hpp>

namespace skytrack::tracking::detail {

struct AppearanceConfig {
  double padding = 1.0;                 // Staple: 1
  double template_area_px = 150.0 * 150.0;  // Staple's fixed_area
  int cell_px = 4;                      // FHOG cell (Staple, DSST, KCF: 4)
  double lambda = 1e-3;                 // Staple: 1e-3
  double output_sigma_factor = 1.0 / 16.0;  // label σ = √(w·h)·this (template px); Staple, DSST: 1/16
  double colour_merge = 0.3;            // Staple's merge factor; 0 = filter only (no colour model)
  int colour_bins = 32;                 // per channel (Staple: 32)
  double colour_inner_padding = 0.2;    // object histogram from the box shrunk by this·(w + h)/2 (Staple)
  bool scale_filter = true;
  ScaleFilterConfig scale;
};

// One evaluation of the model on a patch.
struct Located {
  cv::Point2d centre;    // where the peak puts the target (frame px)
  ResponsePeak response; // of the merged response
};

class Appearance {
 public:
  // target_px: the target's size at scale 1; it is learnt at `scale` around `centre`.
  void init(const cv::Mat& frame, const cv::Mat& grey, cv::Point2d centre, cv::Size2d target_px, double scale,
            const AppearanceConfig& config);
  [[nodiscard]] bool ready() const { return filter_.trained(); }
  // The model evaluated on the patch centred at `at` with the target at `scale` (relative to init).
  [[nodiscard]] Located locate(const cv::Mat& frame, cv::Point2d at, double scale);
  // Learns the target at `centre`, `scale`: filter at rate_filter, colour model at rate_colour.
  void learn(const cv::Mat& frame, cv::Point2d centre, double scale, double rate_filter, double rate_colour);
  // DSST: the factor the scale changed by (1 when off); learn_scale() trains it at the new scale.
  [[nodiscard]] double scale_change(const cv::Mat& grey, cv::Point2d centre, double scale);
  void learn_scale(const cv::Mat& grey, cv::Point2d centre, double scale, double rate);
  // How far from a patch's centre the target can be and still be found (frame px, the smaller axis).
  [[nodiscard]] double search_radius_px(double scale) const;
  [[nodiscard]] cv::Size2d target_px() const { return target_px_; }

 private:
  void sample(const cv::Mat& frame, cv::Point2d at, double scale);  // → patch_, features_

  AppearanceConfig config_;
  cv::Size2d target_px_;   // at scale 1
  cv::Size2d region_px_;   // the patch in frame px at scale 1
  cv::Size grid_;          // cells
  cv::Size patch_size_;    // template px = grid_ · cell
  double template_per_frame_ = 1.0;  // at scale 1
  cv::Rect target_rect_;   // the target in the template patch
  cv::Rect inner_rect_;    // the object histogram's box
  CorrelationFilter filter_;
  ColourModel colour_;
  ScaleFilter scale_;
  Fhog fhog_;
  FeatureMaps features_;
  cv::Mat patch_;          // template-resolution patch, frame type
  cv::Mat patch_grey_;
  cv::Mat scratch_;
  cv::Mat response_;
  cv::Mat likelihood_;
  cv::Mat cell_means_;
  cv::Mat integral_;
  cv::Mat colour_response_;
};

}  // namespace skytrack::tracking::detail
