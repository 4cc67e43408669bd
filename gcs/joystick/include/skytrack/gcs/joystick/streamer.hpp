#pragma once
// The setpoint streamer: decides when a manual-control setpoint goes out, within the joystick's share of
// a slow uplink (issue 12: at 2400 bit/s a 20 Hz signed stream alone would be four times the link).
//
//   IDLE ──stick off centre──▶ STREAMING: the rates go out when they change (by more than min_change on
//    ▲                          an axis) and, unchanged, every keepalive (under the payload's setpoint
//    │                          watchdog, so a held stick keeps the gimbal moving); never two setpoints
//    │                          closer than min_interval (the rate cap), the newest rates always
//    └──── one zero at once ◀── stick centred or joystick unplugged (a stop does not wait for the cap;
//                               the next setpoint after it does)
//
// A payload that misses the zero still stops: it zeroes rates when setpoints stop arriving (DESIGN.md).
// Pure logic: the caller passes the time and sends what comes back.
#include <chrono>
#include <optional>

#include "skytrack/gcs/joystick/shaping.hpp"
#include "skytrack/shared/clock.hpp"

namespace skytrack::gcs {

struct StreamPolicy {
  std::chrono::nanoseconds min_interval{std::chrono::milliseconds{50}};  // 1 / the highest rate
  std::chrono::nanoseconds keepalive{std::chrono::milliseconds{300}};    // unchanged rates are resent this often
  double min_change = 0.01;  // a smaller change on both axes waits for the keepalive
};

class SetpointStreamer {
 public:
  explicit SetpointStreamer(StreamPolicy policy);

  // Feed the latest rates; returns the setpoint to send now, if one is due.
  [[nodiscard]] std::optional<ManualRates> update(const ManualRates& rates, MonoTime now);
  [[nodiscard]] bool streaming() const { return streaming_; }
  // When update() should next be called so no send is missed (only meaningful while streaming).
  [[nodiscard]] MonoTime next_due() const { return last_sent_ + policy_.min_interval; }
  [[nodiscard]] const StreamPolicy& policy() const { return policy_; }

 private:
  [[nodiscard]] bool changed(const ManualRates& rates) const;

  StreamPolicy policy_;
  bool streaming_ = false;
  bool sent_any_ = false;
  MonoTime last_sent_{};
  ManualRates last_rates_;
};

}  // namespace skytrack::gcs
