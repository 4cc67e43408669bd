#pragma once
// The ground station's configuration (config/gcs.yaml), every field with its unit:
//
//   identity: {system_id: 255, component_id: 190, payload_system: 1, camera_component: 100,
//              gimbal_component: 154}
//   links:    {downlink: "udpin:0.0.0.0:14550", uplink: "udp:127.0.0.1:14555",
//              uplink_bits_per_second: 57600}
//   uplink_budget: {bits_per_byte: 10, max_queue_s: 0.5,
//                   shares: {selection: 0.3, joystick: 0.4, rest: 0.25}}   (uplink_budget.hpp)
//   signing:  {key_file: "", sign_uplink: true, downlink_require_signed: true, state_file: ""}
//   commands: {ack_timeout_ms: 1000, default_timeout_s: 10}
//   discovery_interval_ms: 1000
//   session:  {root: sessions, write_frames: true, write_overlays: true}
//   joystick: {enabled: true, device: "", stream_rate_hz: 20, keepalive_ms: 300, min_change: 0.01,
//              yaw: {axis: 0, deadband: 0.05, expo: 0.0, invert: false},
//              pitch: {axis: 1, deadband: 0.05, expo: 0.0, invert: true},
//              buttons: {0: track, 1: stop, 2: centre, 3: select}}
//   console:  {select_box_px: 48, jog_rate: 0.5, jog_hold_ms: 250, graphics: auto}
//   video:    {source: auto, listen_address: "0.0.0.0", stale_ms: 2000}
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "skytrack/gcs/joystick/shaping.hpp"
#include "skytrack/shared/config.hpp"
#include "skytrack/shared/enum_names.hpp"
#include "skytrack/shared/expected.hpp"
#include "skytrack/shared/validation.hpp"

namespace skytrack::gcs {

struct Identity {
  std::uint8_t system_id = 255;       // ground station (DESIGN.md)
  std::uint8_t component_id = 190;    // MAV_COMP_ID_MISSIONPLANNER
  std::uint8_t payload_system = 1;
  std::uint8_t camera_component = 100;
  std::uint8_t gimbal_component = 154;
};

struct LinkSection {
  std::string downlink = "udpin:0.0.0.0:14550";  // telemetry and sampled frames arrive here
  std::string uplink = "udp:127.0.0.1:14555";    // commands, setpoints, templates (or serial:DEV:BAUD)
  double uplink_bits_per_second = 57600.0;        // the pass-through's budget; our sender never exceeds it
};

// How the uplink's bit rate is divided (uplink_budget.hpp): safety commands first, then these shares.
struct UplinkBudgetSection {
  int bits_per_byte = 10;        // the pass-through is a UART on the aircraft (8N1), whatever carries it there
  double max_queue_s = 0.5;      // our sender never holds more than this much of the rate, nor cuts a template
                                 // chunk whose frame holds the line longer
  double selection_share = 0.3;  // selections and template chunks
  double joystick_share = 0.4;   // manual-control setpoints (their rate is capped by it)
  double rest_share = 0.25;      // heartbeats, time sync, discovery, parameters, other commands
};

struct SigningSection {
  std::string key_file;     // 32-byte key from `skytrack-gcs keygen`; empty = no signing, nothing verified
  bool sign_uplink = true;  // sign when a key is configured
  // With a key, what the payload sends is verified (bad signatures and replays are always refused).
  // true: unsigned frames are refused too (the payload signs everything once it has a key); false: they
  // are accepted, counted and shown as "downlink unsigned" (a camera that does not sign).
  bool downlink_require_signed = true;
  // Signing timestamps and replay state across restarts: our uplink signer's last timestamp in this file,
  // what we received per stream in <state_file>.downlink-streams / .return-streams. "" = <key_file>.gcs-state.
  std::string state_file;
};

struct CommandSection {
  int ack_timeout_ms = 1000;       // resend (confirmation + 1) after this without COMMAND_ACK
  double default_timeout_s = 10.0; // give up on a command after this
};

struct SessionSection {
  std::filesystem::path root = "sessions";
  bool write_frames = true;
  bool write_overlays = true;
};

// How the console draws the frame: libchafa symbols in coloured cells (every terminal), or a sixel
// image (DEC terminal graphics: xterm -ti vt340, mlterm, foot, WezTerm, ...). auto_detect: sixels when
// the terminal says it has them (its environment as chafa's term database reads it, else its answer to
// Primary Device Attributes), symbols otherwise and always inside tmux/screen.
enum class ConsoleGraphics : std::uint8_t { auto_detect, symbols, sixel };
inline constexpr EnumNames<ConsoleGraphics, 3> kConsoleGraphicsNames{
    {{"auto", ConsoleGraphics::auto_detect}, {"symbols", ConsoleGraphics::symbols}, {"sixel", ConsoleGraphics::sixel}}};
[[nodiscard]] std::string_view to_string(ConsoleGraphics g);  // "auto" "symbols" "sixel"
[[nodiscard]] std::optional<ConsoleGraphics> console_graphics_from_string(std::string_view s);

struct ConsoleSection {
  int select_box_px = 48;  // initial side of the keyboard selection box
  double jog_rate = 0.5;   // normalised rate an arrow key commands, [0, 1]
  int jog_hold_ms = 250;   // how long one key press keeps the rate up (keys auto-repeat)
  ConsoleGraphics graphics = ConsoleGraphics::auto_detect;
};

// Where the console's live video comes from (video.source in gcs.yaml, or `console --video`):
//   auto                  the stream the payload announces (VIDEO_STREAM_INFORMATION, asked for once its
//                         CAMERA_INFORMATION says CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM)
//   off                   sampled frames only (a thin link)
//   udp:PORT              RTP/H.264 arriving on PORT, whatever the payload announces
//   rtsp://HOST:PORT/PATH that RTSP server
// Whatever the source, the console shows the sampled frames whenever no live picture has arrived for stale_ms.
enum class VideoSourceKind : std::uint8_t { automatic, off, udp, rtsp };
struct VideoSource {
  VideoSourceKind kind = VideoSourceKind::automatic;
  int udp_port = 0;      // udp
  std::string rtsp_url;  // rtsp
  friend bool operator==(const VideoSource&, const VideoSource&) = default;
};
// "auto" "off" "udp:5600" "rtsp://10.0.0.2:8554/skytrack"; the error says what was expected.
[[nodiscard]] expected<VideoSource, std::string> parse_video_source(std::string_view text);
[[nodiscard]] std::string to_string(const VideoSource& s);
// An RTSP URL safe to hand to GStreamer: rtsp://, at most 159 characters (VIDEO_STREAM_INFORMATION.uri),
// only the characters a URL needs (no spaces, quotes or '!': it is placed in a pipeline description).
[[nodiscard]] bool plausible_rtsp_url(std::string_view url);

struct VideoSection {
  VideoSource source;
  std::string listen_address = "0.0.0.0";  // where RTP/UDP video is received (an IPv4 address)
  std::string accept_from;                  // RTP/UDP only from this IPv4 address (the payload's); "" = anyone
  int stale_ms = 2000;                      // no live picture for this long: back to the sampled frames
  int max_width_px = 4096;                  // decoded pictures beyond this are dropped, never shown
  int max_height_px = 4096;
};

struct GcsConfig {
  Identity identity;
  LinkSection links;
  UplinkBudgetSection uplink_budget;
  SigningSection signing;
  CommandSection commands;
  int discovery_interval_ms = 1000;
  SessionSection session;
  JoystickConfig joystick;
  ConsoleSection console;
  VideoSection video;

  // Every bad field by its dotted path ("links.uplink"). Empty = valid.
  [[nodiscard]] FieldErrors validate() const;
};

// Loads and validates through the one config reader; paths in the file are relative to the file's folder.
// Errors are "file:line: field: problem", one per bad field or unknown key.
[[nodiscard]] expected<GcsConfig, config::ConfigErrors> load_gcs_config(const std::filesystem::path& file);
// The same from text; `origin` names it in messages.
[[nodiscard]] expected<GcsConfig, config::ConfigErrors> parse_gcs_config(const std::string& yaml_text,
                                                                         const std::filesystem::path& base_dir,
                                                                         const std::string& origin = "(text)");

}  // namespace skytrack::gcs
