#pragma once
// The control law's tunables as a table the payload turns into MAVLink parameters (PARAM_VALUE,
// PARAM_SET): name (≤ 16 characters, MAVLink's param_id), the ControlParams member it reads and
// writes, range, default, unit. set_param() refuses a value outside [min, max] with the reason.
#include <cstdint>
#include <span>
#include <string_view>

#include <skytrack/gimbal/config.hpp>
#include <skytrack/gimbal/control_law.hpp>
#include <skytrack/shared/expected.hpp>

namespace skytrack::gimbal {

struct ParamSpec {
  std::string_view name;  // e.g. "GMB_KP"
  double ControlParams::*member;
  double min;
  double max;
  double default_value;
  std::string_view unit;  // "1/s", "px", "rad/s", "" for flags
  std::string_view description;
};

[[nodiscard]] std::span<const ParamSpec> control_param_table();
[[nodiscard]] const ParamSpec* find_param(std::string_view name);

enum class ParamError : std::uint8_t { unknown_name, out_of_range, not_finite };
[[nodiscard]] constexpr std::string_view to_string(ParamError e) {
  switch (e) {
    case ParamError::unknown_name: return "no such parameter";
    case ParamError::out_of_range: return "value outside the parameter's range";
    case ParamError::not_finite: return "value is not finite";
  }
  return "?";
}

[[nodiscard]] expected<double, ParamError> get_param(const ControlParams& p, std::string_view name);
[[nodiscard]] expected<void, ParamError> set_param(ControlParams& p, std::string_view name, double value);

}  // namespace skytrack::gimbal
