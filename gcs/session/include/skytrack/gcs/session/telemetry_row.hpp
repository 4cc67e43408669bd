#pragma once
// One line of telemetry.csv: the ground station's view of the payload at one tracker status.
#include <cstdint>
#include <string>

namespace skytrack::gcs {

struct TelemetryRow {
  std::uint64_t time_unix_us = 0;
  std::uint32_t frame_id = 0;
  std::string state;           // IDLE ACQUIRING TRACKING COASTING LOST
  double score = 0.0;          // ZNCC of the detection, [-1, 1]
  double target_x_px = 0.0, target_y_px = 0.0;
  double error_px = 0.0;       // distance of the target from the image centre
  int window_x = 0, window_y = 0, window_w = 0, window_h = 0;
  double rotation_deg = 0.0;
  double gimbal_pitch_deg = 0.0, gimbal_yaw_deg = 0.0;
  double gimbal_pitch_rate_degs = 0.0, gimbal_yaw_rate_degs = 0.0;
  double payload_fps = 0.0, latency_ms = 0.0, rtt_ms = 0.0;
  // Frames from the payload so far, as the signing check saw them (all 0 with no key, and in a replay).
  std::uint64_t rx_signed = 0, rx_unsigned = 0;  // accepted
  std::uint64_t rx_refused_unsigned = 0, rx_refused_bad_signature = 0, rx_refused_replay = 0,
                rx_refused_too_old = 0;  // too old also counts a full stream table

  [[nodiscard]] static std::string csv_header();
  [[nodiscard]] std::string to_csv() const;
};

}  // namespace skytrack::gcs
