#pragma once
// The target's closed path, resampled densely by arc length with a time table, so position, heading
// and speed at any time are a lookup plus a linear interpolation.
#include <opencv2/core.hpp>
#include <skytrack/sim/config.hpp>
#include <vector>

namespace skytrack::sim::detail {

struct PathState {
  cv::Point2d position_m;
  double heading_rad = 0.0;  // world frame: 0 = +x, toward +y positive
  double speed_mps = 0.0;
};

class TargetPath {
 public:
  explicit TargetPath(const PathConfig& config);
  [[nodiscard]] PathState at(double time_s) const;  // any time; the path repeats every period_s()
  [[nodiscard]] double period_s() const { return times_s_.back(); }
  [[nodiscard]] double length_m() const { return arc_m_.back(); }
  [[nodiscard]] const std::vector<cv::Point2d>& polyline() const { return points_; }  // closed: last == first

 private:
  std::vector<cv::Point2d> points_;
  std::vector<double> arc_m_;
  std::vector<double> speed_mps_;
  std::vector<double> times_s_;
};

}  // namespace skytrack::sim::detail
