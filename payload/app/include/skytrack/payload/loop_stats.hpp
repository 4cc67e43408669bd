#pragma once
// The payload's own counters (issue 4 "Figures"): frame-to-command latency (capture timestamp →
// the gimbal command for that frame) as median and 99th percentile, and the frame rate sustained,
// over a sliding window and since start. Thread-safe: the frame loop records, main prints.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <skytrack/shared/clock.hpp>

namespace skytrack::payload {

struct StatsSummary {
  std::uint64_t frames = 0;           // frames processed in the window
  std::uint64_t commands = 0;         // gimbal commands in the window (latency samples)
  double fps = 0.0;                   // frames per second over the window
  double latency_median_ms = 0.0;
  double latency_p99_ms = 0.0;
  double latency_max_ms = 0.0;
  double window_s = 0.0;
};
[[nodiscard]] std::string to_string(const StatsSummary& s);

class LoopStats {
 public:
  explicit LoopStats(std::size_t max_samples = 4096) : max_samples_{max_samples} {}
  void frame_done(MonoTime now);
  void command_sent(MonoTime capture_time, MonoTime sent_time);
  // Since the last `window()` call (which restarts the window) ...
  [[nodiscard]] StatsSummary window(MonoTime now);
  // ... and since the first frame.
  [[nodiscard]] StatsSummary total(MonoTime now) const;

 private:
  struct Acc {
    std::optional<MonoTime> start;
    bool opened_by_frame = true;        // the first frame opened it: n frames span n-1 intervals
    std::uint64_t frames = 0;
    std::vector<double> latencies_ms;  // a reservoir: every k-th sample once full
    std::uint64_t commands = 0;
  };
  void add_latency(Acc& a, double ms) const;
  [[nodiscard]] static StatsSummary summarise(const Acc& a, MonoTime now);
  std::size_t max_samples_;
  mutable std::mutex mutex_;
  Acc window_;
  Acc total_;
};

}  // namespace skytrack::payload
