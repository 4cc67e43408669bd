#pragma once
// How the frame loop lives with a camera that fails (unplugged, a file that ran out or vanished, a
// device that stops delivering): it says so once, then retries at growing intervals instead of asking
// the camera again at once, so a camera that fails fast cannot spin the loop. Plain logic on an
// injected time line:
//
//   OK ──read fails──▶ DOWN: report "camera failed: <why>", retry after min_wait
//   ▲                   │ retry fails: wait doubles, up to max_wait (reported once, not per retry)
//   └──a frame comes────┘ report "camera back", the next failure starts again at min_wait
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include <skytrack/payload/mode_logic.hpp>
#include <skytrack/shared/clock.hpp>

namespace skytrack::payload {

struct CameraBackoffSettings {
  std::chrono::milliseconds min_wait{100};   // after the first failure
  std::chrono::milliseconds max_wait{5000};  // the wait doubles per failed retry up to this
};

class CameraBackoff {
 public:
  explicit CameraBackoff(CameraBackoffSettings settings = {}) : settings_{settings} {}

  // Whether the camera may be asked for a frame now (always while it is up).
  [[nodiscard]] bool may_read(MonoTime now) const { return !down_ || now >= retry_at_; }
  // A read failed with `why`: the event to report when the camera was up until now, else nothing.
  [[nodiscard]] std::optional<StatusEvent> failed(const std::string& why, MonoTime now);
  // A frame came: the event to report when the camera was down until now, else nothing.
  [[nodiscard]] std::optional<StatusEvent> succeeded();

  [[nodiscard]] bool down() const { return down_; }
  [[nodiscard]] MonoTime retry_at() const { return retry_at_; }
  [[nodiscard]] std::chrono::milliseconds wait() const { return wait_; }
  [[nodiscard]] const std::string& reason() const { return reason_; }
  [[nodiscard]] std::uint64_t failures() const { return failures_; }  // failed reads, all outages

 private:
  CameraBackoffSettings settings_;
  bool down_ = false;
  std::chrono::milliseconds wait_{0};
  MonoTime retry_at_{};
  std::string reason_;
  std::uint64_t failures_ = 0;
};

}  // namespace skytrack::payload
