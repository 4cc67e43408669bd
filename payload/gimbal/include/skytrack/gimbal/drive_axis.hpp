#pragma once
// What the backends share: their capabilities from the config, a position-controlled drive axis'
// motor counts <-> radians from the axis' mechanical zero (FAULHABER controllers and CiA 402 drives
// count the same way: encoder resolution, direction, zero offset), and what such an axis last reported.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include <skytrack/gimbal/config.hpp>
#include <skytrack/gimbal/types.hpp>

namespace skytrack::gimbal::detail {

// The position a drive last reported for its axis, and the angle and rate derived from it.
struct MeasuredPosition {
  std::optional<std::int32_t> counts;
  std::optional<MonoTime> at;  // when it arrived; reset when the drive restarts (no rate across that)
  double angle_rad = 0.0;
  double rate_rads = 0.0;      // from the last two reports, smoothed over two

  void take(std::int32_t c, double angle, MonoTime now) {
    if (at) {
      const double dt_s = seconds_between(*at, now);
      if (dt_s > 1e-4) rate_rads = 0.5 * rate_rads + 0.5 * (angle - angle_rad) / dt_s;
    }
    angle_rad = angle;
    counts = c;
    at = now;
  }
};

// Both axes' last reports as the driver interface's Attitude: valid once both have reported, stamped
// with the newer report.
[[nodiscard]] inline Attitude attitude_of(const MeasuredPosition& pan, const MeasuredPosition& tilt) {
  Attitude att;
  att.valid = pan.counts.has_value() && tilt.counts.has_value();
  att.pan_rad = pan.angle_rad;
  att.tilt_rad = tilt.angle_rad;
  att.pan_rate_rads = pan.rate_rads;
  att.tilt_rate_rads = tilt.rate_rads;
  if (pan.at && tilt.at) att.stamp = std::max(*pan.at, *tilt.at);
  return att;
}

[[nodiscard]] inline Capabilities capabilities_of(const GimbalConfig& config, std::string backend) {
  Capabilities caps;
  caps.backend = std::move(backend);
  caps.limits = {config.pan, config.tilt};
  caps.encoder_rad_per_count = config.encoder_rad_per_count;
  return caps;
}

[[nodiscard]] inline std::int32_t drive_counts(const DriveAxisConfig& axis, double rad, double rad_per_count) {
  const double c = std::round(rad / rad_per_count) * (axis.invert ? -1.0 : 1.0) + axis.zero_count;
  return static_cast<std::int32_t>(std::clamp(c, -2147483647.0, 2147483647.0));
}

[[nodiscard]] inline double drive_angle_rad(const DriveAxisConfig& axis, std::int32_t counts, double rad_per_count) {
  const double rel = static_cast<double>(counts) - axis.zero_count;
  return (axis.invert ? -rel : rel) * rad_per_count;
}

}  // namespace skytrack::gimbal::detail
