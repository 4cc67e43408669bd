#include "skytrack/gcs/joystick/streamer.hpp"

#include <algorithm>

namespace skytrack::gcs {

SetpointStreamer::SetpointStreamer(double rate_hz)
    : period_{std::chrono::nanoseconds{static_cast<std::int64_t>(1e9 / std::clamp(rate_hz, 0.1, 1000.0))}} {}

std::optional<ManualRates> SetpointStreamer::update(const ManualRates& rates, MonoTime now) {
  if (rates.centred()) {
    if (!streaming_) return std::nullopt;
    streaming_ = false;
    last_sent_ = now;
    return ManualRates{};
  }
  if (!streaming_ || now - last_sent_ >= period_) {
    // Keep the cadence fixed: advance by whole periods unless we fell more than one behind.
    if (streaming_ && now - last_sent_ < 2 * period_) {
      last_sent_ += period_;
    } else {
      last_sent_ = now;
    }
    streaming_ = true;
    return rates;
  }
  return std::nullopt;
}

}  // namespace skytrack::gcs
