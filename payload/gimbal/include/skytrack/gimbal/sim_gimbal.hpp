#pragma once
// The simulated gimbal backend: per-axis dynamics with rate and acceleration limits, hard
// mechanical stops, encoder quantisation, a command delay (a setpoint acts command_delay_s after its
// stamp) and a measurement delay (attitude() reports the state measurement_delay_s old). Stepped
// only by poll(now)/step(now) with injected time; the simulated and crop cameras read where it
// points through attitude() (what the encoders say) or true_attitude() (ground truth).
#include <deque>
#include <optional>
#include <string>

#include <skytrack/gimbal/config.hpp>
#include <skytrack/gimbal/driver.hpp>

namespace skytrack::gimbal {

class SimGimbal final : public GimbalDriver {
 public:
  SimGimbal(const GimbalConfig& config, MonoTime start);

  [[nodiscard]] expected<void, DriverError> command(const Setpoint& setpoint) override;
  void poll(MonoTime now) override { step(now); }
  [[nodiscard]] Attitude attitude() const override;
  [[nodiscard]] Health health() const override;
  [[nodiscard]] const Capabilities& capabilities() const override { return caps_; }

  // Advances the dynamics to `now` (no-op if now is not later than the last step).
  void step(MonoTime now);
  // The exact, unquantised, undelayed state: ground truth for tests and the simulator.
  [[nodiscard]] Attitude true_attitude() const;
  // Failure injection: a lost sim refuses commands and coasts to a stop.
  void set_lost(bool lost, std::string reason = "simulated controller failure");

 private:
  struct AxisState {
    double angle_rad = 0.0;
    double rate_rads = 0.0;
    AxisSetpoint target{AxisMode::rate, 0.0};
  };
  struct Sample {
    MonoTime t;
    double pan_rad, tilt_rad, pan_rate_rads, tilt_rate_rads;
  };
  struct Pending {
    MonoTime effective;
    Setpoint setpoint;
  };
  void integrate(double dt_s);
  [[nodiscard]] double quantise(double rad) const;

  Capabilities caps_;
  SimConfig sim_;
  std::array<AxisState, kAxisCount> axes_{};
  std::deque<Pending> pending_;
  std::deque<Sample> history_;
  MonoTime now_;
  bool lost_ = false;
  std::string lost_reason_;
};

}  // namespace skytrack::gimbal
