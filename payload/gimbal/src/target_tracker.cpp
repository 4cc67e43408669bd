#include "target_tracker.hpp"

#include <algorithm>
#include <cmath>

namespace skytrack::gimbal::detail {

std::optional<double> TargetTracker::update(std::optional<double> measured_rad, MonoTime now, const AxisLimits& lim) {
  const double dt = last_ ? std::clamp(seconds_between(*last_, now), 0.0, 0.5) : 0.0;
  last_ = now;
  if (sp_.mode == AxisMode::angle) {
    target_ = std::clamp(sp_.value, lim.min_rad, lim.max_rad);
    last_rate_ = 0.0;
    return target_;
  }
  if (!target_) {
    if (!measured_rad) return std::nullopt;
    target_ = *measured_rad;
  }
  const double rate = std::clamp(sp_.value, -lim.max_rate_rads, lim.max_rate_rads);
  if (rate == 0.0) {
    // Stop where the axis is when the rate drops to zero, then hold that target: re-snapping it to
    // a measurement a cycle old every cycle would keep the motor chasing its own lag.
    if (last_rate_ != 0.0 && measured_rad) target_ = std::clamp(*measured_rad, lim.min_rad, lim.max_rad);
    last_rate_ = 0.0;
    return target_;
  }
  last_rate_ = rate;
  double t = *target_ + rate * dt;
  if (measured_rad) {
    const double lead = std::max(std::abs(rate) * kLeadS, 1e-6);
    t = std::clamp(t, *measured_rad - lead, *measured_rad + lead);
  }
  target_ = std::clamp(t, lim.min_rad, lim.max_rad);
  return target_;
}

}  // namespace skytrack::gimbal::detail
