#include <skytrack/gimbal/driver.hpp>

#include <cmath>

namespace skytrack::gimbal {

expected<void, DriverError> check_setpoint(const Setpoint& sp, const Capabilities& caps) {
  for (const Axis a : kAxes) {
    const AxisSetpoint& s = sp[a];
    if (!std::isfinite(s.value)) return unexpected(DriverError::not_finite);
    if ((s.mode == AxisMode::angle && !caps.angle_mode) || (s.mode == AxisMode::rate && !caps.rate_mode))
      return unexpected(DriverError::mode_unsupported);
  }
  return {};
}

}  // namespace skytrack::gimbal
