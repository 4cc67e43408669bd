#include "path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace skytrack::sim::detail {
namespace {

constexpr int kSamples = 4000;  // dense enough that the chord heading is smooth (< 0.1 deg steps)

// Uniform Catmull-Rom between p1 and p2.
cv::Point2d catmull_rom(const cv::Point2d& p0, const cv::Point2d& p1, const cv::Point2d& p2,
                        const cv::Point2d& p3, double u) {
  const double u2 = u * u;
  const double u3 = u2 * u;
  return 0.5 * ((2.0 * p1) + (-p0 + p2) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u2 +
                (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * u3);
}

}  // namespace

TargetPath::TargetPath(const PathConfig& c) {
  std::vector<double> raw_speed;
  if (c.kind == PathKind::ellipse) {
    // Starts at the bottom of the ellipse (largest y). On the map as drawn (y down, the nadir image's
    // view) clockwise travel from the bottom goes toward -x, counter-clockwise toward +x.
    const double sx = c.clockwise ? -1.0 : 1.0;
    for (int i = 0; i <= kSamples; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kSamples;
      points_.emplace_back(c.centre_x_m + sx * c.radius_x_m * std::sin(a),
                           c.centre_y_m + c.radius_y_m * std::cos(a));
      raw_speed.push_back(c.speed_mps * (1.0 + c.speed_variation * std::sin(2.0 * a)));
    }
  } else {
    const auto& w = c.waypoints;
    const int n = static_cast<int>(w.size());
    const int per = kSamples / n;
    auto wp = [&](int i) { return cv::Point2d{w[((i % n) + n) % n].x_m, w[((i % n) + n) % n].y_m}; };
    auto sp = [&](int i) { return w[((i % n) + n) % n].speed_mps; };
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < per; ++k) {
        const double u = static_cast<double>(k) / per;
        points_.push_back(catmull_rom(wp(i - 1), wp(i), wp(i + 1), wp(i + 2), u));
        raw_speed.push_back(sp(i) + (sp(i + 1) - sp(i)) * u);
      }
    }
    points_.push_back(points_.front());
    raw_speed.push_back(raw_speed.front());
  }
  arc_m_.assign(points_.size(), 0.0);
  times_s_.assign(points_.size(), 0.0);
  speed_mps_ = raw_speed;
  for (std::size_t i = 1; i < points_.size(); ++i) {
    const double ds = cv::norm(points_[i] - points_[i - 1]);
    arc_m_[i] = arc_m_[i - 1] + ds;
    times_s_[i] = times_s_[i - 1] + ds / (0.5 * (speed_mps_[i] + speed_mps_[i - 1]));
  }
}

PathState TargetPath::at(double time_s) const {
  const double period = period_s();
  double t = std::fmod(time_s, period);
  if (t < 0) t += period;
  const auto it = std::upper_bound(times_s_.begin(), times_s_.end(), t);
  const std::size_t i1 =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - times_s_.begin()), 1, times_s_.size() - 1);
  const std::size_t i0 = i1 - 1;
  const double span = times_s_[i1] - times_s_[i0];
  const double u = span > 0 ? (t - times_s_[i0]) / span : 0.0;
  PathState s;
  s.position_m = points_[i0] + (points_[i1] - points_[i0]) * u;
  // Heading from a chord a few samples wide: smooth across sample boundaries.
  const std::size_t n = points_.size() - 1;  // distinct points (closed)
  const cv::Point2d ahead = points_[(i1 + 2) % n];
  const cv::Point2d behind = points_[(i0 + n - 2) % n];
  s.heading_rad = std::atan2(ahead.y - behind.y, ahead.x - behind.x);
  s.speed_mps = speed_mps_[i0] + (speed_mps_[i1] - speed_mps_[i0]) * u;
  return s;
}

}  // namespace skytrack::sim::detail
