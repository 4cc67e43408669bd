#include <skytrack/payload/loop_stats.hpp>

#include <algorithm>
#include <cstdio>

namespace skytrack::payload {
namespace {
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}
}  // namespace

std::string to_string(const StatsSummary& s) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "frames %llu in %.1f s (%.1f fps), frame-to-command latency median %.2f ms p99 %.2f ms "
                "max %.2f ms (%llu commands)",
                static_cast<unsigned long long>(s.frames), s.window_s, s.fps, s.latency_median_ms,
                s.latency_p99_ms, s.latency_max_ms, static_cast<unsigned long long>(s.commands));
  return buf;
}

void LoopStats::add_latency(Acc& a, double ms) const {
  ++a.commands;
  if (a.latencies_ms.size() < max_samples_) {
    a.latencies_ms.push_back(ms);
  } else {
    // Keep a spread over the whole run: overwrite a slot chosen by the sample count.
    a.latencies_ms[a.commands % max_samples_] = ms;
  }
}

void LoopStats::frame_done(MonoTime now) {
  std::lock_guard lock{mutex_};
  for (Acc* a : {&window_, &total_}) {
    if (!a->start) a->start = now;
    ++a->frames;
  }
}

void LoopStats::command_sent(MonoTime capture_time, MonoTime sent_time) {
  const double ms = std::max(0.0, seconds_between(capture_time, sent_time) * 1e3);
  std::lock_guard lock{mutex_};
  add_latency(window_, ms);
  add_latency(total_, ms);
}

StatsSummary LoopStats::summarise(const Acc& a, MonoTime now) {
  StatsSummary s;
  s.frames = a.frames;
  s.commands = a.commands;
  if (a.start) s.window_s = std::max(0.0, seconds_between(*a.start, now));
  const auto intervals = a.opened_by_frame ? (a.frames > 0 ? a.frames - 1 : 0) : a.frames;
  if (s.window_s > 0) s.fps = static_cast<double>(intervals) / s.window_s;
  s.latency_median_ms = percentile(a.latencies_ms, 0.5);
  s.latency_p99_ms = percentile(a.latencies_ms, 0.99);
  if (!a.latencies_ms.empty()) {
    s.latency_max_ms = *std::max_element(a.latencies_ms.begin(), a.latencies_ms.end());
  }
  return s;
}

StatsSummary LoopStats::window(MonoTime now) {
  std::lock_guard lock{mutex_};
  const auto s = summarise(window_, now);
  window_ = Acc{};
  window_.start = now;
  window_.opened_by_frame = false;
  return s;
}

StatsSummary LoopStats::total(MonoTime now) const {
  std::lock_guard lock{mutex_};
  return summarise(total_, now);
}

}  // namespace skytrack::payload
