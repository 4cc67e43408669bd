// The correlation-filter + colour appearance model with DSST scale (appearance.hpp).
#include <skytrack/tracking/detail/appearance.hpp>
#include <skytrack/tracking/detail/patch.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace skytrack::tracking::detail {
namespace {

// The smallest DFT-friendly cell count ≥ n (and ≥ 4).
int grid_cells(double n) { return cv::getOptimalDFTSize(std::max(4, static_cast<int>(std::lround(n)))); }

}  // namespace

void Appearance::init(const cv::Mat& frame, const cv::Mat& grey, cv::Point2d centre, cv::Size2d target_px,
                      double scale, const AppearanceConfig& config) {
  config_ = config;
  target_px_ = target_px;
  const double avg = 0.5 * (target_px.width + target_px.height);
  const cv::Size2d region(target_px.width + config.padding * avg, target_px.height + config.padding * avg);
  template_per_frame_ = std::sqrt(config.template_area_px / (region.width * region.height));
  const int cell = config.cell_px;
  grid_ = {grid_cells(region.width * template_per_frame_ / cell), grid_cells(region.height * template_per_frame_ / cell)};
  patch_size_ = {grid_.width * cell, grid_.height * cell};
  region_px_ = {patch_size_.width / template_per_frame_, patch_size_.height / template_per_frame_};
  const cv::Size2d t(target_px.width * template_per_frame_, target_px.height * template_per_frame_);
  const auto centred = [&](cv::Size2d s) {
    const cv::Size whole(std::max(1, static_cast<int>(std::lround(s.width))), std::max(1, static_cast<int>(std::lround(s.height))));
    return cv::Rect((patch_size_.width - whole.width) / 2, (patch_size_.height - whole.height) / 2, whole.width, whole.height) &
           cv::Rect(0, 0, patch_size_.width, patch_size_.height);
  };
  target_rect_ = centred(t);
  const double shrink = config.colour_inner_padding * 0.5 * (t.width + t.height);
  inner_rect_ = centred({std::max(1.0, t.width - shrink), std::max(1.0, t.height - shrink)});
  const double sigma_cells = std::sqrt(t.width * t.height) * config.output_sigma_factor / cell;
  filter_.configure(grid_, sigma_cells, config.lambda);
  colour_.configure(config.colour_bins, frame.channels());
  if (config.scale_filter) {
    ScaleFilterConfig s = config.scale;
    s.cell_px = cell;
    scale_.configure(s, target_px);
  }
  learn(frame, centre, scale, 1.0, 1.0);
  if (config.scale_filter) scale_.train(grey, centre, scale, 1.0);
}

void Appearance::sample(const cv::Mat& frame, cv::Point2d at, double scale) {
  crop_resized(frame, at, {region_px_.width * scale, region_px_.height * scale}, patch_size_, patch_, scratch_);
  if (patch_.channels() == 3) {
    cv::cvtColor(patch_, patch_grey_, cv::COLOR_BGR2GRAY);
  } else {
    patch_grey_ = patch_;
  }
  fhog_.compute(patch_grey_, config_.cell_px, features_);
  // + the mean grey of each cell, centred on 0 (DSST and Staple add the intensity to HOG).
  features_.resize(kFhogChannels + 1);
  cv::Mat& g = features_.back();
  cv::resize(patch_grey_, g, grid_, 0, 0, cv::INTER_AREA);
  g.convertTo(g, CV_32F, 1.0 / 255.0, -0.5);
}

Located Appearance::locate(const cv::Mat& frame, cv::Point2d at, double scale) {
  sample(frame, at, scale);
  filter_.respond(features_, response_);
  if (config_.colour_merge > 0.0 && colour_.trained()) {
    colour_.likelihood(patch_, likelihood_);
    cv::resize(likelihood_, cell_means_, grid_, 0, 0, cv::INTER_AREA);
    const cv::Size2d target_cells(target_rect_.width / static_cast<double>(config_.cell_px),
                                  target_rect_.height / static_cast<double>(config_.cell_px));
    colour_response(cell_means_, target_cells, integral_, colour_response_);
    cv::addWeighted(response_, 1.0 - config_.colour_merge, colour_response_, config_.colour_merge, 0.0, response_);
  }
  Located out;
  out.response = analyse_response(response_);
  const double frame_per_cell = config_.cell_px * scale / template_per_frame_;
  out.centre = at + out.response.shift_cells * frame_per_cell;
  return out;
}

void Appearance::learn(const cv::Mat& frame, cv::Point2d centre, double scale, double rate_filter,
                       double rate_colour) {
  sample(frame, centre, scale);
  filter_.train(features_, rate_filter);
  if (config_.colour_merge > 0.0) colour_.train(patch_, target_rect_, inner_rect_, rate_colour);
}

double Appearance::scale_change(const cv::Mat& grey, cv::Point2d centre, double scale) {
  return config_.scale_filter ? scale_.estimate(grey, centre, scale) : 1.0;
}

void Appearance::learn_scale(const cv::Mat& grey, cv::Point2d centre, double scale, double rate) {
  if (config_.scale_filter) scale_.train(grey, centre, scale, rate);
}

double Appearance::search_radius_px(double scale) const {
  return 0.5 * std::min(region_px_.width - target_px_.width, region_px_.height - target_px_.height) * scale;
}

}  // namespace skytrack::tracking::detail
