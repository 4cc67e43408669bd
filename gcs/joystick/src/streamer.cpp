#include "skytrack/gcs/joystick/streamer.hpp"

#include <algorithm>
#include <cmath>

namespace skytrack::gcs {

SetpointStreamer::SetpointStreamer(StreamPolicy policy) : policy_{policy} {
  policy_.min_interval = std::max(policy_.min_interval, std::chrono::nanoseconds{std::chrono::milliseconds{1}});
  policy_.keepalive = std::max(policy_.keepalive, policy_.min_interval);
}

bool SetpointStreamer::changed(const ManualRates& rates) const {
  return std::abs(rates.pitch - last_rates_.pitch) > policy_.min_change ||
         std::abs(rates.yaw - last_rates_.yaw) > policy_.min_change;
}

std::optional<ManualRates> SetpointStreamer::update(const ManualRates& rates, MonoTime now) {
  if (rates.centred()) {
    if (!streaming_) return std::nullopt;
    streaming_ = false;
    last_sent_ = now;
    last_rates_ = {};
    return ManualRates{};
  }
  const auto since = now - last_sent_;
  if (sent_any_ && since < policy_.min_interval) return std::nullopt;
  if (streaming_ && !changed(rates) && since < policy_.keepalive) return std::nullopt;
  streaming_ = true;
  sent_any_ = true;
  last_sent_ = now;
  last_rates_ = rates;
  return rates;
}

}  // namespace skytrack::gcs
