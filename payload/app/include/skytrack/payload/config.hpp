#pragma once
// The payload's typed configuration (STYLE.md 8): plain structs, a validate() that names every bad
// field, and a YAML loader that fills them and reports file:line: field: problem for what it cannot read.
//
// Layout of config/payload*.yaml (every key optional; the defaults are the issue's):
//   system_id: 1                      camera_component: 100     gimbal_component: 154
//   camera:    { uri: "sim:", fov_h_deg: 0, capture_timeout_ms: 1000 }
//   gimbal:    { backend: sim, role: manager | device, manager: { system: 0, component: 1 },
//                encoder_rad_per_count, pan: {min_rad, max_rad, max_rate_rads,
//                max_accel_rads2}, tilt: {...}, sim: {...}, faulhaber: {...}, canopen: {...},
//                control: { GMB_KP: 3.0, ... } }   (gimbal::GimbalConfig / ControlParams fields)
//   tracker:   { preset: defaults | paper, match_threshold: 0.9, ... }  (tracking::Params fields)
//   mode:      { template: FILE, autostart: false, generate_template_from_sim: false }
//   links:     { downlink: "udp:127.0.0.1:14550", uplink: "udpin:0.0.0.0:14555", uplink_bps: 57600 }
//   signing:   { required: true, key_file: FILE, state_file: FILE }
//   telemetry: { heartbeat_hz: 1, attitude_hz: 10, tracking_status_hz: 10, tracker_status_hz: 10,
//                frames_hz: 1, frame_jpeg_quality: 60, frame_max_width: 320 }
//   watchdogs: { gcs_timeout_ms: 3000, setpoint_timeout_ms: 500 }
//   frame_buffer: { keep_s: 30, recent_s: 1, max_mib: 64, max_target_speed_px_s: 150, min_window_px: 32 }
//   stats:     { print_interval_s: 5 }
//   video:     { enabled: false, transport: udp | rtsp, udp_host, udp_port: 5600, rtsp_address, rtsp_port: 8554,
//                rtsp_path: /skytrack, rtsp_max_clients: 4, width: 0, height: 0, fps: 15, bitrate_kbps: 1500,
//                keyframe_interval_s: 1, burn_in: true }   (video::VideoConfig)
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <skytrack/gimbal/config.hpp>
#include <skytrack/gimbal/control_law.hpp>
#include <skytrack/shared/config.hpp>
#include <skytrack/shared/enum_names.hpp>
#include <skytrack/shared/expected.hpp>
#include <skytrack/shared/validation.hpp>
#include <skytrack/tracking/tracker.hpp>
#include <skytrack/video/config.hpp>

namespace skytrack::payload {

struct CameraSection {
  std::string uri = "sim:";         // v4l2:/dev/videoN, file:PATH, images:DIR, sim:CONFIG, crop:SOURCE
  double fov_h_deg = 0.0;           // horizontal field of view; 0 = what the camera reports
  int capture_timeout_ms = 1000;    // a camera silent this long is reported failed
};

struct ModeSection {
  std::string template_file;        // stored template (image); empty = wait for an operator
  bool autostart = false;           // search for the stored template from the first frame
  bool generate_template_from_sim = false;  // sim: camera only: write the template file when absent
};

struct LinksSection {
  std::string downlink = "udp:127.0.0.1:14550";  // telemetry + sampled frames (where GCSs listen)
  std::string uplink = "udpin:0.0.0.0:14555";    // commands, setpoints, templates (or serial:DEV:BAUD)
  double uplink_bps = 57600.0;                   // what the uplink sender keeps to (the pass-through's rate)
};

struct SigningSection {
  bool required = true;             // refuse unsigned / badly signed / replayed uplink frames
  std::string key_file;             // from `skytrack-gcs keygen`; empty or missing = refuse everything
  std::string state_file;           // last signing timestamps, kept across restarts (+ .uplink-streams,
                                    // .downlink-streams: the replay state of what we receive)
};

struct TelemetrySection {
  double heartbeat_hz = 1.0;
  double attitude_hz = 10.0;        // GIMBAL_DEVICE_ATTITUDE_STATUS
  double manager_status_hz = 5.0;   // GIMBAL_MANAGER_STATUS
  double tracking_status_hz = 10.0; // CAMERA_TRACKING_IMAGE_STATUS
  double tracker_status_hz = 10.0;  // SKYTRACK_TRACKER_STATUS
  double frames_hz = 1.0;           // sampled JPEG frames
  int frame_jpeg_quality = 60;      // 1..100
  int frame_max_width = 320;        // sampled frames are scaled down to at most this width (px)
};

struct WatchdogSection {
  int gcs_timeout_ms = 3000;        // no GCS heartbeat this long = link lost
  int setpoint_timeout_ms = 500;    // a joystick setpoint older than this = zero rate
};

// The full-resolution frames kept for selections by frame id (FrameRing): by time, within a byte bound.
struct FrameBufferSection {
  double keep_s = 30.0;             // frames sent to the ground (what an operator draws on) are kept this long
  double recent_s = 1.0;            // every frame is kept this long
  double max_mib = 64.0;            // all the images together never exceed this (MiB); a camera whose one
                                    // frame does not fit is refused at start-up
  double max_target_speed_px_s = 150.0;  // how fast the search window grows with the selection's age
  int min_window_px = 32;           // margin around the selection even when it is fresh
};

struct StatsSection {
  double print_interval_s = 5.0;    // 0 = only at exit
};

// gimbal.role (gimbal_roles.hpp): manager = we are our own gimbal manager (autopilots that pass bytes through);
// device = a gimbal device behind an autopilot's manager (ArduPilot AP_Mount MAVLink gimbal v2, PX4 gimbal).
enum class GimbalRole : std::uint8_t { manager, device };
inline constexpr EnumNames<GimbalRole, 2> kGimbalRoleNames{{{"manager", GimbalRole::manager}, {"device", GimbalRole::device}}};

struct GimbalRoleSection {
  GimbalRole role = GimbalRole::manager;
  int manager_system = 0;           // device role: whose GIMBAL_DEVICE_SET_ATTITUDE we obey; 0 = our system id
  int manager_component = 1;        // MAV_COMP_ID_AUTOPILOT1
};

struct TrackerSection {
  std::string preset = "defaults";  // defaults | paper: the starting point the other keys modify
  tracking::Params params = tracking::Params::defaults();
};

struct PayloadConfig {
  std::filesystem::path source;     // the file it came from (for messages); empty when built in code
  int system_id = 1;
  int camera_component = 100;
  int gimbal_component = 154;
  CameraSection camera;
  ModeSection mode;
  LinksSection links;
  SigningSection signing;
  TelemetrySection telemetry;
  WatchdogSection watchdogs;
  FrameBufferSection frame_buffer;
  StatsSection stats;
  gimbal::GimbalConfig gimbal;
  GimbalRoleSection gimbal_role;    // gimbal.role, gimbal.manager: { system, component }
  gimbal::ControlParams control;    // gimbal.control: the control law's tunables (GMB_* parameters)
  TrackerSection tracker;
  video::VideoConfig video;         // the live H.264 stream (off by default)

  // Every bad field, by its dotted path in the YAML ("telemetry.frames_hz"). Empty = valid.
  [[nodiscard]] FieldErrors validate() const;
};

// Reads and validates a YAML file through the one config reader (skytrack/shared/config.hpp): unknown
// keys, wrong types and every field validate() refuses come back as "file:line: field: problem". Relative
// paths in the file (template, key and state files) are kept as written: they are relative to the
// working directory, which for the example configs is the repository root.
[[nodiscard]] expected<PayloadConfig, config::ConfigErrors> load_config(const std::filesystem::path& file);
// The same from YAML text (tests); `origin` names it in messages.
[[nodiscard]] expected<PayloadConfig, config::ConfigErrors> parse_config(const std::string& yaml_text,
                                                                        const std::string& origin = "(text)");

}  // namespace skytrack::payload
