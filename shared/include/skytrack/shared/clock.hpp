#pragma once
// Time is injected (STYLE.md 3): whatever waits, times out or stamps takes a Clock&.
// Monotonic time drives timers and filters; wall time stamps logs, tlogs and signing.
#include <chrono>
#include <cstdint>
#include <mutex>

namespace skytrack {

using MonoTime = std::chrono::steady_clock::time_point;
using WallTime = std::chrono::system_clock::time_point;

class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual MonoTime now() const = 0;
  [[nodiscard]] virtual WallTime wall_now() const = 0;
};

// The real clocks.
class SystemClock final : public Clock {
 public:
  [[nodiscard]] MonoTime now() const override { return std::chrono::steady_clock::now(); }
  [[nodiscard]] WallTime wall_now() const override { return std::chrono::system_clock::now(); }
};

// A clock that moves only when told to; both time lines advance together. Thread-safe, so a test
// can step it while a component under test reads it from its own thread.
class FakeClock final : public Clock {
 public:
  explicit FakeClock(WallTime wall_start = WallTime{std::chrono::seconds{1767225600}})  // 2026-01-01
      : wall_start_{wall_start} {}
  [[nodiscard]] MonoTime now() const override {
    std::lock_guard lock{mutex_};
    return MonoTime{elapsed_};
  }
  [[nodiscard]] WallTime wall_now() const override {
    std::lock_guard lock{mutex_};
    return wall_start_ + std::chrono::duration_cast<WallTime::duration>(elapsed_);
  }
  void advance(std::chrono::nanoseconds by) {
    std::lock_guard lock{mutex_};
    elapsed_ += by;
  }

 private:
  mutable std::mutex mutex_;
  WallTime wall_start_;
  std::chrono::nanoseconds elapsed_{std::chrono::hours{1}};
};

// Helpers for the units used on the wire.
[[nodiscard]] inline std::uint64_t to_unix_us(WallTime t) {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::microseconds>(t.time_since_epoch()).count());
}
[[nodiscard]] inline double seconds_between(MonoTime from, MonoTime to) {
  return std::chrono::duration<double>(to - from).count();
}

}  // namespace skytrack
