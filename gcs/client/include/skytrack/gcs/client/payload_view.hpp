#pragma once
// Everything the ground station knows about the payload, as plain values: what the console draws,
// what the mission runner checks, what goes into telemetry.csv. Filled by GroundStation only.
#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "skytrack/gcs/session/overlay.hpp"
#include "skytrack/protocol/signing.hpp"
#include "skytrack/shared/clock.hpp"

namespace skytrack::gcs {

struct TrackerView {
  // IDLE ACQUIRING TRACKING COASTING LOST from the detailed status (fast link); from the slow-link
  // summary alone (downlink out): IDLE TRACKING COASTING SEARCHING (= acquiring or lost)
  std::string state = "IDLE";
  std::string mode = "?";      // IDLE MANUAL AUTONOMOUS OPERATOR
  std::string template_source = "?";
  std::uint32_t frame_id = 0;
  std::uint64_t time_usec = 0;
  double x_px = 0, y_px = 0;   // NaN when unknown
  double box_w_px = 0, box_h_px = 0;
  double score = 0, rotation_deg = 0, scale = 1;
  PixelRect window;
  int frame_w = 0, frame_h = 0;
  double fps = 0, latency_ms = 0, process_ms = 0;
  [[nodiscard]] double error_px() const;  // distance of the target from the image centre, NaN if unknown
};

struct GimbalView {
  double pitch_deg = 0, yaw_deg = 0, roll_deg = 0;
  double pitch_rate_degs = 0, yaw_rate_degs = 0;
  std::uint32_t failure_flags = 0;
};

struct LinkView {
  bool downlink_up = false;          // payload heartbeats arriving
  bool uplink_up = false;            // the payload answers what we send up (acks, timesync, its uplink stats)
  std::optional<double> rtt_ms;      // TIMESYNC round trip
  std::uint64_t rx_frames = 0, rx_lost = 0, rx_bad = 0;   // MAVLink frames on our side
  std::uint64_t images_received = 0, images_dropped = 0;  // sampled JPEG frames
  std::uint64_t images_refused = 0;  // complete but not decoded: not a JPEG, or its header over kFrameImageLimit
  bool signing = false;              // our uplink is signed
  bool rx_verified = false;          // a key is loaded: what the payload sends is verified (ReceiveCheck)
  bool rx_require_signed = true;     // ... and unsigned frames are refused
  protocol::VerifierStats rx_signing;  // accepted/refused frames from the payload, both receive paths
  std::uint32_t payload_rx_rejected = 0;  // the payload's count of refused uplink frames (unsigned, replay…)
  std::uint32_t payload_rx_lost = 0;
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_dropped = 0;
  double uplink_budget_bps = 0;                   // the pass-through's rate we keep to
  std::array<double, 4> uplink_class_bps{};       // what safety, selection, joystick, rest sent (last 5 s)
};

struct UploadView {
  bool active = false;
  std::string state;  // transfer::to_string(UploadState): "in progress" "complete" "rejected" "timed out"
  int chunks_total = 0, chunks_acked = 0;
  std::uint32_t retransmissions = 0;
  std::string detail;
};

struct ParamEntry {
  float value = 0;
  std::uint8_t type = 0;
  int index = -1;
};

// The payload's live stream as its VIDEO_STREAM_INFORMATION describes it.
struct AnnouncedStream {
  std::uint8_t type = 0;      // VIDEO_STREAM_TYPE (RTSP 0, RTPUDP 1, ...)
  std::uint8_t encoding = 0;  // VIDEO_STREAM_ENCODING (H264 1); 0 = not said
  bool running = false;       // VIDEO_STREAM_STATUS_FLAGS_RUNNING
  std::string uri;            // RTP/UDP: the port the ground station listens on; RTSP: the URL
  int width_px = 0, height_px = 0;
  double fps = 0;
  friend bool operator==(const AnnouncedStream&, const AnnouncedStream&) = default;
};

struct PayloadView {
  std::optional<MonoTime> last_heartbeat;
  bool camera_information = false;  // CAMERA_INFORMATION received (discovery complete)
  std::uint32_t camera_flags = 0;
  int camera_width_px = 0, camera_height_px = 0;  // CAMERA_INFORMATION resolution_h/v: what selections are cut from
  std::optional<AnnouncedStream> video;           // VIDEO_STREAM_INFORMATION, when the payload has a live stream
  TrackerView tracker;
  std::optional<MonoTime> last_tracker_status;   // SKYTRACK_TRACKER_STATUS (fast link)
  std::optional<MonoTime> last_tracker_summary;  // CAMERA_TRACKING_IMAGE_STATUS used (slow link)
  GimbalView gimbal;
  LinkView link;
  UploadView upload;
  std::map<std::string, ParamEntry> params;
  int param_count = 0;
  std::deque<std::string> events;  // newest last, bounded
};

}  // namespace skytrack::gcs
