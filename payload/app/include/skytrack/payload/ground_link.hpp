#pragma once
// The payload's MAVLink side, on the main thread's event loop: reads the uplink (commands, joystick
// setpoints, templates from the pass-through) and the downlink socket (a ground station on UDP 14550
// answers where our telemetry came from), checks signing, answers, and sends telemetry.
//
// Routing:  HEARTBEAT (1 Hz, components 100 and 154) and STATUSTEXT go on both links; the streams of
// the MessageScheduler (attitude, tracking status, tracker status, sampled frames) on the fast
// downlink; a low-rate CAMERA_TRACKING_IMAGE_STATUS on the slow uplink; every answer (COMMAND_ACK,
// PARAM_VALUE, SELECTION_RESULT, TEMPLATE_ACK, requested information) on the link the request came
// from. Uplink sends go through the priority rate limiter (answers first, then status).
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>

#include <spdlog/logger.h>

#include <skytrack/gimbal/types.hpp>
#include <skytrack/payload/commands.hpp>
#include <skytrack/payload/config.hpp>
#include <skytrack/payload/frame_loop.hpp>
#include <skytrack/payload/gimbal_roles.hpp>
#include <skytrack/payload/video_messages.hpp>
#include <skytrack/payload/message_scheduler.hpp>
#include <skytrack/payload/param_table.hpp>
#include <skytrack/payload/telemetry.hpp>
#include <skytrack/payload/watchdogs.hpp>
#include <skytrack/protocol/frame.hpp>
#include <skytrack/protocol/paced_sender.hpp>
#include <skytrack/protocol/peer_parser.hpp>
#include <skytrack/protocol/signing.hpp>
#include <skytrack/shared/event_loop.hpp>
#include <skytrack/shared/transport.hpp>
#include <skytrack/transfer/template_upload.hpp>

namespace skytrack::payload {

// Per-link receive counters, printed at exit and sent as SKYTRACK_LINK_STATS.
struct LinkCounters {
  std::uint64_t rx_bytes = 0;
  std::uint64_t rx_frames = 0;       // whole frames with a good checksum
  std::uint64_t accepted = 0;        // passed the signing policy
  std::uint64_t refused_unsigned = 0;
  std::uint64_t refused_bad_signature = 0;
  std::uint64_t refused_replay = 0;
  std::uint64_t refused_too_old = 0;
  std::uint64_t refused_no_key = 0;  // signing required but no key loaded: everything is refused
  // Datagrams with no frame that passed, from someone other than the peer answers go to (UDP): they
  // change nothing, not even where answers go.
  std::uint64_t rx_from_strangers = 0;
  std::uint64_t tx_bytes = 0;
  std::uint64_t tx_errors = 0;
  [[nodiscard]] std::uint64_t refused() const {
    return refused_unsigned + refused_bad_signature + refused_replay + refused_too_old + refused_no_key;
  }
};

struct GroundLinkSettings {
  Identity identity;
  TelemetrySection telemetry;
  WatchdogSection watchdogs;
  bool signing_required = true;
  double uplink_bits_per_second = 57600.0;
  double uplink_status_hz = 1.0;       // CAMERA_TRACKING_IMAGE_STATUS on the slow link
  std::string template_store_path;     // where SKYTRACK_TEMPLATE_FLAGS_STORE writes (empty = refuse)
  SelectionRules selection;
  GimbalRole gimbal_role = GimbalRole::manager;
  Party gimbal_manager{1, 1};          // device role: the autopilot's manager we obey and report to
  VideoAnnouncement video;             // the live stream, when enabled (VIDEO_STREAM_*, CAMERA_INFORMATION)
};

class GroundLink {
 public:
  // `key` absent: unsigned frames pass only when signing is not required. `uplink_signer` signs what
  // goes back through the pass-through, `downlink_signer` the telemetry and frames (nullptr = unsigned;
  // each link has its own signer, so its own link id and timestamp stream). All references must
  // outlive the GroundLink.
  GroundLink(GroundLinkSettings settings, link::EventLoop& loop, link::Transport& uplink,
             link::Transport& downlink, FrameLoop& frames, ParamTable& params, const gimbal::Capabilities& caps,
             std::optional<protocol::SigningKey> key, protocol::Signer* uplink_signer,
             protocol::Signer* downlink_signer, std::shared_ptr<spdlog::logger> log);
  ~GroundLink();
  GroundLink(const GroundLink&) = delete;
  GroundLink& operator=(const GroundLink&) = delete;

  // Watches both transports and starts the timers.
  [[nodiscard]] expected<void, link::LinkError> start();
  // An event from the frame loop, delivered on the loop thread (through EventLoop::post).
  void on_loop_event(LoopEvent event);

  [[nodiscard]] const LinkCounters& counters(LinkId link) const { return counters_[index(link)]; }
  [[nodiscard]] bool ground_station_up() const { return watchdog_.up(); }
  // The signature checker of a link (nullptr without a key), for keeping its replay state across restarts.
  [[nodiscard]] protocol::Verifier* verifier(LinkId link) { return verifiers_[index(link)].get(); }
  [[nodiscard]] std::string describe_counters() const;
  [[nodiscard]] std::uint64_t refused_setpoints() const { return refused_setpoints_; }

 private:
  static constexpr std::size_t index(LinkId l) { return l == LinkId::uplink ? 0 : 1; }
  void on_readable(LinkId link);
  void handle(const protocol::Frame& frame, LinkId link);
  [[nodiscard]] bool passes_signing(const protocol::Frame& frame, LinkId link);
  void on_command(const CommandLong& c, const ReplyTo& from);
  // Gimbal protocol v2 (ground_link_gimbal.cpp).
  void on_manual(const protocol::msg::GimbalManagerSetManualControl& m, const ReplyTo& from);
  void on_pitchyaw(const protocol::msg::GimbalManagerSetPitchyaw& m, const ReplyTo& from);
  void on_manager_set_attitude(const protocol::msg::GimbalManagerSetAttitude& m, const ReplyTo& from);
  void on_device_set_attitude(const protocol::msg::GimbalDeviceSetAttitude& m, const ReplyTo& from);
  [[nodiscard]] bool may_steer(const ReplyTo& from);  // manager role and the sender may (counts refusals)
  void point(const PointingRequest& r);
  [[nodiscard]] MavResult configure_control(const CommandLong& c, const ReplyTo& from);
  void device_status_to_manager();
  void on_param_request_list(const ReplyTo& to);
  void on_param_request_read(const protocol::msg::ParamRequestRead& m, const ReplyTo& to);
  void on_param_set(const protocol::msg::ParamSet& m, const ReplyTo& to);
  void on_selection(const protocol::msg::SkytrackTrackSelection& m, const ReplyTo& from);
  void on_template_begin(const protocol::msg::SkytrackTemplateBegin& m, const ReplyTo& from);
  void on_template_chunk(const protocol::msg::SkytrackTemplateChunk& m, const ReplyTo& from);
  void finish_template(const ReplyTo& from);
  void on_timesync(const protocol::msg::Timesync& m, const ReplyTo& from);
  void send_requested(std::uint32_t message_id, const ReplyTo& to);
  void send_stream(std::uint32_t message_id);
  void ack(const ReplyTo& to, std::uint8_t from_component, std::uint16_t command, MavResult result);
  void status_text(const StatusEvent& e);
  void tick();
  void uplink_status();
  void link_stats();

  template <class M>
  void send(LinkId link, Component from, const M& message, link::Priority priority = link::Priority::command);
  [[nodiscard]] std::uint32_t time_boot_ms() const;
  [[nodiscard]] std::uint8_t component_id(Component c) const {
    return c == Component::camera ? settings_.identity.camera_component : settings_.identity.gimbal_component;
  }

  GroundLinkSettings settings_;
  link::EventLoop& loop_;
  std::array<link::Transport*, 2> transports_;
  FrameLoop& frames_;
  ParamTable& params_;
  gimbal::Capabilities caps_;
  std::shared_ptr<spdlog::logger> log_;
  MonoTime boot_;

  std::array<protocol::PeerStreamParser, 2> parsers_;
  std::array<std::unique_ptr<protocol::Verifier>, 2> verifiers_;
  bool have_key_ = false;
  protocol::Signer* uplink_signer_;
  protocol::Signer* downlink_signer_;
  // The downlink's encoders per component (camera, gimbal): sequence numbers are per sender and link.
  // Its frames are written at once, so they are signed as they leave.
  std::array<std::unique_ptr<protocol::Encoder>, 2> downlink_encoders_;
  // The uplink's: queued by priority, stamped as they leave.
  std::unique_ptr<protocol::PacedSender> uplink_sender_;
  std::array<LinkCounters, 2> counters_;

  MessageScheduler scheduler_;
  CommandTable commands_;
  LinkWatchdog watchdog_;
  transfer::TemplateReceiver templates_;
  std::optional<ReplyTo> template_from_;
  std::uint8_t gcs_system_ = 0;
  std::uint8_t gcs_component_ = 0;
  struct AnsweredSelection {
    std::uint8_t system;
    std::uint16_t request_id;
    std::optional<SelectionOutcome> outcome;  // unset while the frame loop works on it
  };
  std::deque<AnsweredSelection> selections_;
  link::TimerId tick_timer_{};
  link::TimerId uplink_timer_{};
  link::TimerId device_timer_{};
  bool started_ = false;
  ControlArbiter arbiter_;
  DeviceFilter device_filter_;
  LinkId device_manager_link_ = LinkId::uplink;  // where our manager was last heard
  std::uint64_t refused_setpoints_ = 0;          // from parties not in control / not our manager
  bool yaw_refusal_told_ = false;
};

}  // namespace skytrack::payload
