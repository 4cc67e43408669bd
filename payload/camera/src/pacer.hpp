#pragma once
// Frame timing for sources that have no clock of their own (files, folders, the sim): frame n is due
// at start + n / fps on the injected clock.
//  - fast: every index in turn, no waiting.
//  - realtime: the index due now (skipping ones a slow reader missed), waiting until it is due.
//    The wait polls the injected clock in short real sleeps and gives up after timeout_ms of
//    sleeping, so a clock that stands still (a FakeClock nobody steps) yields an error, not a hang.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <optional>
#include <skytrack/camera/camera.hpp>
#include <thread>

namespace skytrack::camera::detail {

class Pacer {
 public:
  Pacer(const Clock& clock, Pacing pacing, double fps, int timeout_ms)
      : clock_{clock},
        pacing_{pacing},
        fps_{fps},
        timeout_ms_{timeout_ms},
        start_{clock.now()},
        start_wall_{clock.wall_now()} {}

  // The next frame index, or nullopt when the wait ran past timeout_ms.
  [[nodiscard]] std::optional<std::uint64_t> next() {
    std::uint64_t n = next_;
    if (pacing_ == Pacing::realtime) {
      const double elapsed_s = std::chrono::duration<double>(clock_.now() - start_).count();
      if (elapsed_s > 0) n = std::max(n, static_cast<std::uint64_t>(std::floor(elapsed_s * fps_ + 1e-9)));
      const MonoTime due = capture_time(n);
      std::chrono::microseconds slept{0};
      for (MonoTime now = clock_.now(); now < due; now = clock_.now()) {
        if (slept >= std::chrono::milliseconds{timeout_ms_}) return std::nullopt;
        const auto step = std::min<std::chrono::microseconds>(
            std::chrono::duration_cast<std::chrono::microseconds>(due - now) + std::chrono::microseconds{1},
            std::chrono::milliseconds{2});
        std::this_thread::sleep_for(step);
        slept += step;
      }
    }
    next_ = n + 1;
    return n;
  }

  [[nodiscard]] MonoTime capture_time(std::uint64_t n) const {
    return start_ + std::chrono::duration_cast<MonoTime::duration>(std::chrono::duration<double>(n / fps_));
  }
  [[nodiscard]] WallTime capture_wall(std::uint64_t n) const {
    return start_wall_ +
           std::chrono::duration_cast<WallTime::duration>(std::chrono::duration<double>(n / fps_));
  }
  [[nodiscard]] double time_s(std::uint64_t n) const { return static_cast<double>(n) / fps_; }
  [[nodiscard]] double fps() const { return fps_; }

 private:
  const Clock& clock_;
  Pacing pacing_;
  double fps_;
  int timeout_ms_;
  MonoTime start_;
  WallTime start_wall_;
  std::uint64_t next_ = 0;
};

}  // namespace skytrack::camera::detail
