#pragma once
// Counter lines printed on a timer (skytrack-link, the payload): one rule for the interval.
#include <cstdio>
#include <string>

#include "skytrack/shared/validation.hpp"

namespace skytrack {

// 0 = off, otherwise at least this, so a tiny interval (1e-9 s wrote 6 MB/s of stderr) cannot fill a
// disk instead of informing anyone.
inline constexpr double kMinStatsIntervalS = 0.1;

// `interval_s` is 0 or in [kMinStatsIntervalS, max_s]; otherwise one error naming the limits.
inline void check_stats_interval(FieldErrors& out, const std::string& field, double interval_s, double max_s) {
  if (interval_s == 0.0 || (interval_s >= kMinStatsIntervalS && interval_s <= max_s)) return;
  char text[96];
  std::snprintf(text, sizeof text, "must be 0 (off) or in [%g, %g] s", kMinStatsIntervalS, max_s);
  out.push_back(FieldError{field, text});
}

}  // namespace skytrack
