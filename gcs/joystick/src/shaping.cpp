#include "skytrack/gcs/joystick/shaping.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace skytrack::gcs {

std::string_view to_string(ButtonAction action) { return name_of(kButtonActionNames, action); }

std::optional<ButtonAction> button_action_from_string(std::string_view name) {
  return value_of(kButtonActionNames, name);
}

namespace {
void validate_axis(FieldErrors& out, const AxisShaping& a, const std::string& name) {
  if (a.index < 0 || a.index > 31) out.push_back({name + ".axis", fmt::format("{} not in [0, 31]", a.index)});
  if (!(a.deadband >= 0.0 && a.deadband <= 0.9)) {
    out.push_back({name + ".deadband", fmt::format("{} not in [0, 0.9]", a.deadband)});
  }
  if (!(a.expo >= 0.0 && a.expo <= 1.0)) out.push_back({name + ".expo", fmt::format("{} not in [0, 1]", a.expo)});
}
}  // namespace

FieldErrors JoystickConfig::validate() const {
  FieldErrors out;
  validate_axis(out, yaw, "yaw");
  validate_axis(out, pitch, "pitch");
  if (yaw.index == pitch.index) out.push_back({"pitch.axis", fmt::format("{} is also the yaw axis", pitch.index)});
  if (!(stream_rate_hz >= 1.0 && stream_rate_hz <= 100.0)) {
    out.push_back({"stream_rate_hz", fmt::format("{} not in [1, 100]", stream_rate_hz)});
  }
  if (keepalive_ms < 20 || keepalive_ms > 60000) {
    out.push_back({"keepalive_ms", fmt::format("{} not in [20, 60000]", keepalive_ms)});
  }
  if (!(min_change >= 0.0 && min_change <= 0.5)) out.push_back({"min_change", fmt::format("{} not in [0, 0.5]", min_change)});
  for (const auto& [button, action] : buttons) {
    if (button < 0 || button > 63) out.push_back({"buttons", fmt::format("button {} not in [0, 63]", button)});
  }
  return out;
}

double normalise_raw_axis(std::int16_t raw) {
  return std::clamp(static_cast<double>(raw) / 32767.0, -1.0, 1.0);
}

double shape_axis(double x, const AxisShaping& s) {
  x = std::clamp(x, -1.0, 1.0);
  const double magnitude = std::abs(x);
  if (magnitude < s.deadband || magnitude == 0.0) return 0.0;
  const double rescaled = std::copysign((magnitude - s.deadband) / (1.0 - s.deadband), x);
  double y = s.expo * rescaled * rescaled * rescaled + (1.0 - s.expo) * rescaled;
  if (s.inverted) y = -y;
  return std::clamp(y, -1.0, 1.0);
}

StickInterpreter::Output StickInterpreter::interpret(const JoystickSample& sample) {
  Output out;
  if (!sample.connected) {
    previous_buttons_.clear();
    return out;
  }
  auto axis = [&](const AxisShaping& s) {
    const auto i = static_cast<std::size_t>(s.index);
    return i < sample.axes.size() ? shape_axis(normalise_raw_axis(sample.axes[i]), s) : 0.0;
  };
  out.rates.pitch = axis(config_.pitch);
  out.rates.yaw = axis(config_.yaw);
  previous_buttons_.resize(sample.buttons.size(), false);
  for (std::size_t b = 0; b < sample.buttons.size(); ++b) {
    if (sample.buttons[b] && !previous_buttons_[b]) {
      if (auto it = config_.buttons.find(static_cast<int>(b)); it != config_.buttons.end()) {
        out.actions.push_back(it->second);
      }
    }
    previous_buttons_[b] = sample.buttons[b];
  }
  return out;
}

}  // namespace skytrack::gcs
