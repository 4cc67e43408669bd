#pragma once
// The setpoint streamer: decides when a manual-control setpoint goes out.
//
//   IDLE ──stick off centre──▶ STREAMING (send now, then every 1/rate_hz, latest rates)
//    ▲                             │
//    └──── send one zero ◀─ stick centred or joystick unplugged
//
// A payload that misses the zero still stops: it zeroes rates when setpoints stop arriving (DESIGN.md).
// Pure logic: the caller passes the time and sends what comes back.
#include <optional>

#include "skytrack/gcs/joystick/shaping.hpp"
#include "skytrack/shared/clock.hpp"

namespace skytrack::gcs {

class SetpointStreamer {
 public:
  explicit SetpointStreamer(double rate_hz);

  // Feed the latest rates; returns the setpoint to send now, if one is due.
  [[nodiscard]] std::optional<ManualRates> update(const ManualRates& rates, MonoTime now);
  [[nodiscard]] bool streaming() const { return streaming_; }
  // When update() should next be called so no period is missed (only meaningful while streaming).
  [[nodiscard]] MonoTime next_due() const { return last_sent_ + period_; }
  [[nodiscard]] std::chrono::nanoseconds period() const { return period_; }

 private:
  std::chrono::nanoseconds period_;
  bool streaming_ = false;
  MonoTime last_sent_{};
};

}  // namespace skytrack::gcs
