#include "skytrack/gcs/session/telemetry_row.hpp"

#include <algorithm>
#include <cstdio>

namespace skytrack::gcs {

std::string TelemetryRow::csv_header() {
  return "time_unix_us,frame_id,state,score,target_x_px,target_y_px,error_px,window_x,window_y,window_w,"
         "window_h,rotation_deg,gimbal_pitch_deg,gimbal_yaw_deg,gimbal_pitch_rate_degs,gimbal_yaw_rate_degs,"
         "payload_fps,latency_ms,rtt_ms,rx_signed,rx_unsigned,rx_refused_unsigned,rx_refused_bad_signature,"
         "rx_refused_replay,rx_refused_too_old\n";
}

std::string TelemetryRow::to_csv() const {
  char buf[768];
  const int n = std::snprintf(buf, sizeof buf,
                              "%llu,%u,%s,%.4f,%.2f,%.2f,%.2f,%d,%d,%d,%d,%.2f,%.3f,%.3f,%.3f,%.3f,%.2f,%.2f,%.2f,"
                              "%llu,%llu,%llu,%llu,%llu,%llu\n",
                              static_cast<unsigned long long>(time_unix_us), frame_id, state.c_str(), score,
                              target_x_px, target_y_px, error_px, window_x, window_y, window_w, window_h,
                              rotation_deg, gimbal_pitch_deg, gimbal_yaw_deg, gimbal_pitch_rate_degs,
                              gimbal_yaw_rate_degs, payload_fps, latency_ms, rtt_ms,
                              static_cast<unsigned long long>(rx_signed), static_cast<unsigned long long>(rx_unsigned),
                              static_cast<unsigned long long>(rx_refused_unsigned),
                              static_cast<unsigned long long>(rx_refused_bad_signature),
                              static_cast<unsigned long long>(rx_refused_replay),
                              static_cast<unsigned long long>(rx_refused_too_old));
  return std::string(buf, n > 0 ? static_cast<std::size_t>(std::min<int>(n, sizeof buf - 1)) : 0);
}

}  // namespace skytrack::gcs
