#pragma once
// Plain value types passed between the control law, the drivers and the payload loop (STYLE.md 1).
// Frames: pan is positive to the right (seen from behind the camera), tilt positive up; both in
// radians from the gimbal's mechanical zero. Rates in rad/s.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include <skytrack/shared/clock.hpp>

namespace skytrack::gimbal {

enum class Axis : std::uint8_t { pan = 0, tilt = 1 };
inline constexpr std::size_t kAxisCount = 2;
inline constexpr std::array<Axis, kAxisCount> kAxes{Axis::pan, Axis::tilt};
[[nodiscard]] constexpr std::size_t index(Axis a) { return static_cast<std::size_t>(a); }
[[nodiscard]] constexpr std::string_view to_string(Axis a) { return a == Axis::pan ? "pan" : "tilt"; }

// What one axis is asked to do: hold an angle (rad) or turn at a rate (rad/s).
enum class AxisMode : std::uint8_t { angle, rate };
[[nodiscard]] constexpr std::string_view to_string(AxisMode m) { return m == AxisMode::angle ? "angle" : "rate"; }

struct AxisSetpoint {
  AxisMode mode = AxisMode::rate;
  double value = 0.0;  // rad when mode == angle, rad/s when mode == rate
};

// One command for both axes, stamped with the time it was decided.
struct Setpoint {
  std::array<AxisSetpoint, kAxisCount> axis{};
  MonoTime stamp{};
  [[nodiscard]] AxisSetpoint& operator[](Axis a) { return axis[index(a)]; }
  [[nodiscard]] const AxisSetpoint& operator[](Axis a) const { return axis[index(a)]; }
  [[nodiscard]] static Setpoint rates(double pan_rads, double tilt_rads, MonoTime stamp) {
    return Setpoint{{AxisSetpoint{AxisMode::rate, pan_rads}, AxisSetpoint{AxisMode::rate, tilt_rads}}, stamp};
  }
  [[nodiscard]] static Setpoint angles(double pan_rad, double tilt_rad, MonoTime stamp) {
    return Setpoint{{AxisSetpoint{AxisMode::angle, pan_rad}, AxisSetpoint{AxisMode::angle, tilt_rad}}, stamp};
  }
};

// The measured attitude. `stamp` is when it was measured (the driver's best estimate, e.g. when
// the position answer arrived), not when it was read out of the driver. `valid` is false until a
// first measurement exists.
struct Attitude {
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
  double pan_rate_rads = 0.0;
  double tilt_rate_rads = 0.0;
  MonoTime stamp{};
  bool valid = false;
  [[nodiscard]] double angle_rad(Axis a) const { return a == Axis::pan ? pan_rad : tilt_rad; }
  [[nodiscard]] double rate_rads(Axis a) const { return a == Axis::pan ? pan_rate_rads : tilt_rate_rads; }
};

//  Ok ──error──▶ Degraded ──N errors / silence / fault──▶ Lost
//   ▲               │                                      │
//   └───────────────┴────────── answers again ─────────────┘
// Lost means at least one axis cannot be moved: the caller stops commanding and tells the ground.
enum class HealthState : std::uint8_t { ok, degraded, lost };
[[nodiscard]] constexpr std::string_view to_string(HealthState h) {
  switch (h) {
    case HealthState::ok: return "ok";
    case HealthState::degraded: return "degraded";
    case HealthState::lost: return "lost";
  }
  return "?";
}

struct Health {
  HealthState state = HealthState::ok;
  std::string reason;  // empty when ok; names the axis/controller and the cause otherwise
  [[nodiscard]] bool usable() const { return state != HealthState::lost; }
};

// Mechanical range and dynamics of one axis. min_rad/max_rad are the hard stops.
struct AxisLimits {
  double min_rad = -3.14159265358979323846;
  double max_rad = 3.14159265358979323846;
  double max_rate_rads = 2.0;
  double max_accel_rads2 = 10.0;
};

struct Capabilities {
  std::string backend;  // "sim", "faulhaber-serial", "canopen"
  std::array<bool, kAxisCount> has_axis{true, true};
  bool angle_mode = true;
  bool rate_mode = true;
  std::array<AxisLimits, kAxisCount> limits{};
  double encoder_rad_per_count = 1e-4;  // 100 µrad per count, the paper's controllers (III.B)
  [[nodiscard]] const AxisLimits& limit(Axis a) const { return limits[index(a)]; }
};

}  // namespace skytrack::gimbal
