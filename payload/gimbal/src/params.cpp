#include <skytrack/gimbal/params.hpp>

#include <array>
#include <cmath>
#include <string>

namespace skytrack::gimbal {
namespace {

constexpr ControlParams kDefaults{};
using P = ControlParams;
constexpr std::array kTable{
    ParamSpec{"GMB_KP", &P::kp_per_s, 0.0, 50.0, kDefaults.kp_per_s, "1/s", "proportional gain: rate per angle error"},
    ParamSpec{"GMB_KD", &P::kd_s, 0.0, 5.0, kDefaults.kd_s, "s", "derivative gain: rate per error rate"},
    ParamSpec{"GMB_D_HZ", &P::d_cutoff_hz, 0.1, 100.0, kDefaults.d_cutoff_hz, "Hz", "low-pass cut-off of the derivative"},
    ParamSpec{"GMB_DEADBAND_PX", &P::deadband_px, 0.0, 100.0, kDefaults.deadband_px, "px", "no correction below this error"},
    ParamSpec{"GMB_MAX_RATE", &P::max_rate_rads, 0.01, 10.0, kDefaults.max_rate_rads, "rad/s", "commanded rate limit"},
    ParamSpec{"GMB_MAX_ACC", &P::max_accel_rads2, 0.1, 100.0, kDefaults.max_accel_rads2, "rad/s/s", "commanded rate slew limit"},
    ParamSpec{"GMB_FF_GAIN", &P::ff_gain, 0.0, 2.0, kDefaults.ff_gain, "", "feed-forward of the target velocity"},
    ParamSpec{"GMB_FF_RAW", &P::ff_raw_image, 0.0, 1.0, kDefaults.ff_raw_image, "", "1: tracker velocity includes gimbal motion"},
    ParamSpec{"GMB_LAT_COMP", &P::latency_comp, 0.0, 1.0, kDefaults.latency_comp, "", "1: compensate gimbal motion since capture"},
    ParamSpec{"GMB_SOFT_MRG", &P::soft_margin_rad, 0.0, 0.5, kDefaults.soft_margin_rad, "rad", "soft stop inside each hard stop"},
    ParamSpec{"GMB_STOP_LEAD", &P::stop_lead_s, 0.0, 1.0, kDefaults.stop_lead_s, "s", "reaction time the soft stop allows for"},
    ParamSpec{"GMB_MAN_RATE", &P::manual_rate_rads, 0.01, 10.0, kDefaults.manual_rate_rads, "rad/s", "joystick full-deflection rate"},
    ParamSpec{"GMB_MAN_TOUT", &P::manual_timeout_s, 0.05, 10.0, kDefaults.manual_timeout_s, "s", "joystick setpoint watchdog"},
    ParamSpec{"GMB_ANGLE_OUT", &P::angle_output, 0.0, 1.0, kDefaults.angle_output, "", "1: angle setpoints, 0: rate setpoints"},
};

consteval bool names_fit() {
  for (const auto& s : kTable)
    if (s.name.empty() || s.name.size() > 16) return false;
  return true;
}
static_assert(names_fit(), "MAVLink param_id holds at most 16 characters");

}  // namespace

std::span<const ParamSpec> control_param_table() { return kTable; }

const ParamSpec* find_param(std::string_view name) {
  for (const auto& s : kTable)
    if (s.name == name) return &s;
  return nullptr;
}

expected<double, ParamError> get_param(const ControlParams& p, std::string_view name) {
  const ParamSpec* s = find_param(name);
  if (!s) return unexpected(ParamError::unknown_name);
  return p.*(s->member);
}

expected<void, ParamError> set_param(ControlParams& p, std::string_view name, double value) {
  const ParamSpec* s = find_param(name);
  if (!s) return unexpected(ParamError::unknown_name);
  if (!std::isfinite(value)) return unexpected(ParamError::not_finite);
  if (value < s->min || value > s->max) return unexpected(ParamError::out_of_range);
  p.*(s->member) = value;
  return {};
}

FieldErrors ControlParams::validate() const {
  FieldErrors bad;
  for (const auto& s : kTable) {
    const double v = this->*(s.member);
    if (!std::isfinite(v) || v < s.min || v > s.max)
      bad.push_back({std::string{s.name}, "must be in " + std::to_string(s.min) + "…" + std::to_string(s.max) +
                                              (std::isfinite(v) ? ", got " + std::to_string(v) : ", got a non-finite value")});
  }
  return bad;
}

}  // namespace skytrack::gimbal
