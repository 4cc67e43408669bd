#pragma once
// What ground_station.cpp and ground_station_view.cpp share (private to gcs/client).
#include <chrono>
#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>

#include "skytrack/shared/clock.hpp"

namespace skytrack::gcs::detail {

inline constexpr std::size_t kMaxSamples = 20000;                 // ~30 min of 10 Hz tracker status
inline constexpr auto kLinkTimeout = std::chrono::seconds{3};   // DESIGN.md: a peer is gone after 3 s of silence

// "SKYTRACK_TRACKER_STATE_TRACKING" -> "TRACKING"
inline std::string short_name(std::string_view full, std::string_view prefix) {
  if (full.starts_with(prefix)) full.remove_prefix(prefix.size());
  return std::string{full};
}

inline double rad_to_deg(double r) { return r * 180.0 / std::numbers::pi; }

inline std::int64_t mono_ns(MonoTime t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

}  // namespace skytrack::gcs::detail
