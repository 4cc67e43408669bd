#pragma once
// A "lab" world for pixel checks: a uniform grey ground and a flat green target patch with a notch
// (so it is not symmetric), no noise or drift. Any pixel that is not grey belongs to a sprite.
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <skytrack/sim/config.hpp>
#include <skytrack/test/paths.hpp>
#include <string>

namespace skytrack::sim::testing {

inline constexpr int kGrey = 128;

inline SimConfig lab_config(const skytrack::test::TempDir& dir) {
  const auto ground = (dir / "grey.png").string();
  const auto patch = (dir / "green.png").string();
  cv::imwrite(ground, cv::Mat(256, 256, CV_8UC3, cv::Scalar{kGrey, kGrey, kGrey}));
  cv::Mat p(24, 60, CV_8UC3, cv::Scalar{40, 220, 40});
  p(cv::Rect{50, 0, 10, 8}).setTo(cv::Scalar{kGrey, kGrey, kGrey});  // front-left notch: not symmetric
  cv::imwrite(patch, p);
  SimConfig c = default_sim_config();
  c.ground.image = ground;
  c.target.image = patch;
  c.effects.noise_sigma = 0;
  c.effects.illumination.gain_amplitude = 0;
  return c;
}

// Pixels that are clearly the green target (not grey, not the white cloud).
inline cv::Mat green_mask(const cv::Mat& bgr) {
  cv::Mat mask;
  cv::inRange(bgr, cv::Scalar{0, 150, 0}, cv::Scalar{110, 255, 110}, mask);
  return mask;
}

inline cv::Mat non_grey_mask(const cv::Mat& bgr) {
  cv::Mat diff;
  cv::absdiff(bgr, cv::Scalar{kGrey, kGrey, kGrey}, diff);
  cv::Mat grey_diff;
  cv::transform(diff, grey_diff, cv::Matx13f{1, 1, 1});
  return grey_diff > 12;
}

inline cv::Point2d centroid(const cv::Mat& mask) {
  const cv::Moments m = cv::moments(mask, true);
  return m.m00 > 0 ? cv::Point2d{m.m10 / m.m00, m.m01 / m.m00} : cv::Point2d{-1, -1};
}

}  // namespace skytrack::sim::testing
