#include <skytrack/payload/message_scheduler.hpp>

#include <algorithm>
#include <cmath>

namespace skytrack::payload {
namespace {
std::int64_t to_interval_us(double rate_hz) {
  if (!(rate_hz > 0.0)) return -1;
  return std::max<std::int64_t>(MessageScheduler::min_interval_us,
                                static_cast<std::int64_t>(std::llround(1e6 / rate_hz)));
}
}  // namespace

MessageScheduler::MessageScheduler(std::vector<StreamDefault> defaults) {
  for (const auto& d : defaults) {
    const auto us = to_interval_us(d.rate_hz);
    streams_.push_back(Stream{d.message_id, us, us, std::nullopt});
  }
}

IntervalResult MessageScheduler::set_interval(std::uint32_t message_id, double interval_us, MonoTime now) {
  auto it = std::find_if(streams_.begin(), streams_.end(),
                         [message_id](const Stream& s) { return s.id == message_id; });
  if (it == streams_.end()) return IntervalResult::unsupported;
  if (!std::isfinite(interval_us)) return IntervalResult::denied;
  if (interval_us == 0.0) {
    it->current_us = it->default_us;
  } else if (interval_us == -1.0) {
    it->current_us = -1;
  } else if (interval_us > 0.0 && interval_us <= 1e10) {
    it->current_us = std::max<std::int64_t>(min_interval_us, static_cast<std::int64_t>(interval_us));
  } else {
    return IntervalResult::denied;
  }
  // The new rate starts now: the first message goes out at once.
  it->next = it->current_us > 0 ? std::optional<MonoTime>{now} : std::nullopt;
  return IntervalResult::accepted;
}

std::optional<std::int64_t> MessageScheduler::interval_us(std::uint32_t message_id) const {
  for (const auto& s : streams_) {
    if (s.id == message_id) return s.current_us;
  }
  return std::nullopt;
}

std::vector<std::uint32_t> MessageScheduler::due(MonoTime now) {
  std::vector<std::uint32_t> out;
  for (auto& s : streams_) {
    if (s.current_us <= 0) continue;
    const auto period = std::chrono::microseconds{s.current_us};
    if (!s.next) s.next = now;
    if (now >= *s.next) {
      out.push_back(s.id);
      *s.next += period;
      if (*s.next <= now) *s.next = now + period;  // fell behind: no burst
    }
  }
  return out;
}

std::optional<MonoTime> MessageScheduler::next_due() const {
  std::optional<MonoTime> best;
  for (const auto& s : streams_) {
    if (s.current_us <= 0) continue;
    if (!s.next) return MonoTime::min();
    if (!best || *s.next < *best) best = s.next;
  }
  return best;
}

}  // namespace skytrack::payload
