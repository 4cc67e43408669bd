#pragma once
// Which streamed messages are due when (MAV_CMD_SET_MESSAGE_INTERVAL, reference 2.2/2.4): each
// stream has a default interval from the config, the ground can change it (µs > 0), restore the
// default (0) or turn it off (−1). A late tick sends once, never a burst of catch-up messages.
#include <chrono>
#include <cstdint>
#include <optional>
#include <vector>

#include <skytrack/shared/clock.hpp>

namespace skytrack::payload {

struct StreamDefault {
  std::uint32_t message_id = 0;
  double rate_hz = 0.0;   // 0 = off by default (but still streamable on request)
};

enum class IntervalResult { accepted, unsupported, denied };

class MessageScheduler {
 public:
  // Fastest interval honoured; faster requests are clamped to it (the links are slow).
  static constexpr std::int64_t min_interval_us = 10'000;

  explicit MessageScheduler(std::vector<StreamDefault> defaults);

  // interval_us from COMMAND_LONG param2: > 0 interval, 0 default, −1 off; anything else is denied.
  // Message ids that are not streams here are unsupported.
  [[nodiscard]] IntervalResult set_interval(std::uint32_t message_id, double interval_us, MonoTime now);
  // Current interval, −1 when off, nullopt when not a stream here (the answer to GET_MESSAGE_INTERVAL).
  [[nodiscard]] std::optional<std::int64_t> interval_us(std::uint32_t message_id) const;
  // The streams due at `now`, each at most once; advances their next due time.
  [[nodiscard]] std::vector<std::uint32_t> due(MonoTime now);
  // When the next stream is due (for the event loop's timer), nullopt if all are off.
  [[nodiscard]] std::optional<MonoTime> next_due() const;

 private:
  struct Stream {
    std::uint32_t id;
    std::int64_t default_us;  // −1 = off
    std::int64_t current_us;
    std::optional<MonoTime> next;  // unset until the first due() after it was switched on
  };
  std::vector<Stream> streams_;
};

}  // namespace skytrack::payload
