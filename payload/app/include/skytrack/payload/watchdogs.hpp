#pragma once
// The two timeouts that make the payload safe when the ground goes quiet (DESIGN.md "The protocol",
// reference fact 4): the ground station counts as gone after watchdogs.gcs_timeout_ms without a
// heartbeat (joystick rates go to zero, tracking goes on), and a joystick setpoint older than
// watchdogs.setpoint_timeout_ms means zero rate. Pure: time is passed in.
#include <chrono>
#include <cmath>
#include <optional>

#include <skytrack/shared/clock.hpp>

namespace skytrack::payload {

//   NEVER_SEEN ──heartbeat──▶ UP ──timeout──▶ LOST ──heartbeat──▶ UP
enum class LinkEvent { none, connected, lost, back };

class LinkWatchdog {
 public:
  explicit LinkWatchdog(std::chrono::milliseconds timeout) : timeout_{timeout} {}
  // A GCS heartbeat arrived. Returns connected / back when it changes the state.
  LinkEvent heartbeat(MonoTime now);
  // Call periodically; returns lost once when the timeout passes.
  LinkEvent poll(MonoTime now);
  [[nodiscard]] bool up() const { return state_ == State::up; }
  [[nodiscard]] bool ever_seen() const { return state_ != State::never_seen; }
  [[nodiscard]] int lost_count() const { return lost_count_; }

 private:
  enum class State { never_seen, up, lost };
  std::chrono::milliseconds timeout_;
  State state_ = State::never_seen;
  MonoTime last_{};
  int lost_count_ = 0;
};

// A manual setpoint for the gimbal: angles to hold and/or rates to move at. NaN = not given.
struct ManualSetpoint {
  double pitch_rad = std::nan("");
  double yaw_rad = std::nan("");
  double pitch_rate_rads = std::nan("");
  double yaw_rate_rads = std::nan("");
};

// What the manual path asks of the gimbal right now.
struct ManualOutput {
  bool active = false;               // the joystick (or an angle command) owns the gimbal
  std::optional<double> pitch_rad;   // angle targets
  std::optional<double> yaw_rad;
  double pitch_rate_rads = 0.0;      // rate targets (0 when stale)
  double yaw_rate_rads = 0.0;
};

// Joystick setpoints with their watchdog. Rates expire after the setpoint timeout or when the link
// is lost; angle targets (from DO_GIMBAL_MANAGER_PITCHYAW or SET_PITCHYAW angles) are held until the
// tracker takes over or `release()`, but a stale rate never keeps moving the gimbal.
class ManualControl {
 public:
  explicit ManualControl(std::chrono::milliseconds setpoint_timeout) : timeout_{setpoint_timeout} {}
  void setpoint(const ManualSetpoint& sp, MonoTime now);
  void link_lost();                  // zero the rates at once
  void release();                    // forget everything (tracking took over)
  [[nodiscard]] ManualOutput output(MonoTime now) const;
  [[nodiscard]] int timeouts() const { return timeouts_; }
  // When the last setpoint arrived (the gimbal law's own watchdog, GMB_MAN_TOUT, ages it too).
  [[nodiscard]] std::optional<MonoTime> last_setpoint_at() const { return last_at_; }
  // Counts a timeout once per stale setpoint; call each frame (or tick).
  void poll(MonoTime now);

 private:
  std::chrono::milliseconds timeout_;
  ManualSetpoint last_;
  std::optional<MonoTime> last_at_;
  bool rates_zeroed_ = true;
  int timeouts_ = 0;
};

}  // namespace skytrack::payload
