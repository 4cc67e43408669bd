#pragma once
// Stick shaping, the way QGroundControl does it (Joystick.cc _adjustRange / exponential):
//   x      = raw / 32767, clamped to [-1, 1]
//   |x| < deadband            -> 0
//   otherwise                 -> sign(x) * (|x| - deadband) / (1 - deadband)     (rescaled, no jump)
//   expo e in [0, 1]          -> y = e * x^3 + (1 - e) * x                        (QGC: exponentialPct / 100)
//   inverted                  -> -y
// The result is a unitless rate in [-1, 1], what GIMBAL_MANAGER_SET_MANUAL_CONTROL carries.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "skytrack/shared/enum_names.hpp"
#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/validation.hpp"

namespace skytrack::gcs {

struct AxisShaping {
  int index = 0;          // SDL axis number
  double deadband = 0.05; // fraction of full scale, [0, 0.9]
  double expo = 0.0;      // [0, 1]; QGC offers 0..0.5
  bool inverted = false;
};

// What a button does (QGC-style assignable actions, limited to what the gimbal/tracker needs).
enum class ButtonAction { track, stop, centre, select };
inline constexpr EnumNames<ButtonAction, 4> kButtonActionNames{{{"track", ButtonAction::track},
                                                                {"stop", ButtonAction::stop},
                                                                {"centre", ButtonAction::centre},
                                                                {"select", ButtonAction::select}}};
[[nodiscard]] std::string_view to_string(ButtonAction action);
[[nodiscard]] std::optional<ButtonAction> button_action_from_string(std::string_view name);

struct JoystickConfig {
  bool enabled = true;
  std::string device;        // substring of the SDL joystick name; empty = the first one found
  AxisShaping yaw{0, 0.05, 0.0, false};
  AxisShaping pitch{1, 0.05, 0.0, true};   // sticks give +y downwards; pitch up = positive
  double stream_rate_hz = 20.0;            // the highest setpoint rate (the uplink budget may cap it lower)
  int keepalive_ms = 300;                  // an unchanged stick is resent this often: keep it under the
                                           // payload's watchdogs.setpoint_timeout_ms (500 by default)
  double min_change = 0.01;                // a smaller change of the rates waits for the keepalive
  std::map<int, ButtonAction> buttons{{0, ButtonAction::track}, {1, ButtonAction::stop},
                                      {2, ButtonAction::centre}, {3, ButtonAction::select}};
  // Every bad field, by its path in the joystick section, e.g. {"pitch.deadband", "1.2 not in [0, 0.9]"}.
  [[nodiscard]] FieldErrors validate() const;
};

[[nodiscard]] double normalise_raw_axis(std::int16_t raw);
[[nodiscard]] double shape_axis(double x, const AxisShaping& shaping);

// Normalised manual-control rates, [-1, 1] each (NaN never appears here).
struct ManualRates {
  double pitch = 0.0;
  double yaw = 0.0;
  [[nodiscard]] bool centred() const { return pitch == 0.0 && yaw == 0.0; }
  friend bool operator==(const ManualRates&, const ManualRates&) = default;
};

// One reading of the device: raw axes and which buttons are down.
struct JoystickSample {
  bool connected = false;
  std::string name;
  std::vector<std::int16_t> axes;
  std::vector<bool> buttons;
};

// Turns samples into rates and button actions (rising edges only). Not connected -> zero rates.
class StickInterpreter {
 public:
  explicit StickInterpreter(JoystickConfig config) : config_{std::move(config)} {}
  struct Output {
    ManualRates rates;
    std::vector<ButtonAction> actions;
  };
  [[nodiscard]] Output interpret(const JoystickSample& sample);

 private:
  JoystickConfig config_;
  std::vector<bool> previous_buttons_;
};

}  // namespace skytrack::gcs
