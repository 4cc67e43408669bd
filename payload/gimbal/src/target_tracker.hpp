#pragma once
// Turns angle or rate setpoints into the absolute position targets that position-controlled drives
// (FAULHABER LA/M, CiA 402 profile position) take. A rate is integrated into the target each cycle;
// the target may lead the measured angle by at most kLeadS of motion, so a stalled or slow axis
// does not wind the target up.
#include <optional>

#include <skytrack/gimbal/types.hpp>

namespace skytrack::gimbal::detail {

class TargetTracker {
 public:
  static constexpr double kLeadS = 0.25;
  void command(AxisSetpoint sp) { sp_ = sp; }
  // The target angle (rad) for this cycle, or nullopt before any measurement seeds it.
  [[nodiscard]] std::optional<double> update(std::optional<double> measured_rad, MonoTime now, const AxisLimits& lim);
  void reseed() {
    target_.reset();
    last_rate_ = 0.0;
  }  // after a controller came back: start from where it is

 private:
  AxisSetpoint sp_{AxisMode::rate, 0.0};
  std::optional<double> target_;
  std::optional<MonoTime> last_;
  double last_rate_ = 0.0;
};

}  // namespace skytrack::gimbal::detail
