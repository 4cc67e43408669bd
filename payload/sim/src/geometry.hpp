#pragma once
// Pinhole camera on a two-axis gimbal over a flat ground (see simulator.hpp for the conventions).
#include <cmath>
#include <opencv2/core.hpp>
#include <skytrack/sim/simulator.hpp>

namespace skytrack::sim::detail {

struct View {
  cv::Matx33d world_to_image;  // homography: (x_m, y_m, 1) on the ground -> image pixels
};

// R maps camera axes to world axes: R = Ry(pan) * Rx(tilt); the optical axis R*e_z at pan = tilt = 0
// is world +z (down). Ry(+) swings the axis toward +x; Rx(+) toward -y (image up).
[[nodiscard]] inline cv::Matx33d camera_to_world(GimbalAngles a) {
  const double cp = std::cos(a.pan_rad), sp = std::sin(a.pan_rad);
  const double ct = std::cos(a.tilt_rad), st = std::sin(a.tilt_rad);
  const cv::Matx33d ry{cp, 0, sp, 0, 1, 0, -sp, 0, cp};
  const cv::Matx33d rx{1, 0, 0, 0, ct, -st, 0, st, ct};
  return ry * rx;
}

[[nodiscard]] inline cv::Matx33d intrinsics(double f_px, int width_px, int height_px) {
  return {f_px, 0, width_px / 2.0, 0, f_px, height_px / 2.0, 0, 0, 1};
}

// H = K * R^T * [e1 e2 (-A)] with A = (ax, ay, -altitude): a ground point (x, y, 0) minus A is
// (x - ax, y - ay, altitude).
[[nodiscard]] inline cv::Matx33d ground_to_image(const cv::Matx33d& k, GimbalAngles a, cv::Point2d aircraft_m,
                                                 double altitude_m) {
  const cv::Matx33d m{1, 0, -aircraft_m.x, 0, 1, -aircraft_m.y, 0, 0, altitude_m};
  return k * camera_to_world(a).t() * m;
}

[[nodiscard]] inline cv::Point2d apply(const cv::Matx33d& h, cv::Point2d p) {
  const cv::Vec3d q = h * cv::Vec3d{p.x, p.y, 1.0};
  return {q[0] / q[2], q[1] / q[2]};
}

// The pointing whose optical axis passes through the ground point: R*e_z = (cos t sin p, -sin t,
// cos t cos p) must be parallel to r = (dx, dy, altitude).
[[nodiscard]] inline GimbalAngles centring(cv::Point2d target_m, cv::Point2d aircraft_m, double altitude_m) {
  const double dx = target_m.x - aircraft_m.x;
  const double dy = target_m.y - aircraft_m.y;
  const double r = std::sqrt(dx * dx + dy * dy + altitude_m * altitude_m);
  return {std::atan2(dx, altitude_m), std::asin(-dy / r)};
}

}  // namespace skytrack::sim::detail
