#pragma once
// The payload's side of the protocol with no sockets — the counterpart of gcs/client/ground_station.hpp:
// typed messages in (on_message: frames that already passed the link's signing check, with the link
// they came on), typed messages out (the sink: link, which of our components speaks, priority), time
// passed in (the clock; tick() at >= 50 Hz). GroundLink puts it on the real links; tests drive it
// directly with a FakeClock and a real FrameLoop.
//
// Routing: HEARTBEAT and STATUSTEXT go on both links; the MessageScheduler's streams (attitude, tracking
// status, tracker status, link stats) on the fast downlink; a low-rate heartbeat and tracking summary on
// the slow uplink; every answer (COMMAND_ACK, PARAM_VALUE, SELECTION_RESULT, TEMPLATE_ACK, requested
// information) on the link the request came from.
//
// Its duties, file by file:
//   station.cpp             addressing and dispatch, the ground-station watchdog, frame-loop events, timesync
//   station_commands.cpp    COMMAND_LONG / COMMAND_INT (CommandTable decides, this acts)
//   station_params.cpp      PARAM_REQUEST_LIST / PARAM_REQUEST_READ / PARAM_SET
//   station_templates.cpp   SKYTRACK_TEMPLATE_BEGIN / _CHUNK → a TemplateRequest for the frame loop
//   station_selections.cpp  SKYTRACK_TRACK_SELECTION → a SelectRequest, answered once per request id
//   station_telemetry.cpp   streams, requested messages, the uplink's status, SKYTRACK_LINK_STATS
//   station_gimbal.cpp      gimbal protocol v2: setpoints, control arbitration, the device role (and its
//                           requests to the autopilot's gimbal manager while tracking)
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <spdlog/logger.h>

#include <skytrack/gimbal/types.hpp>
#include <skytrack/payload/addressing.hpp>
#include <skytrack/payload/commands.hpp>
#include <skytrack/payload/config.hpp>
#include <skytrack/payload/frame_loop.hpp>
#include <skytrack/payload/gimbal_roles.hpp>
#include <skytrack/payload/message_scheduler.hpp>
#include <skytrack/payload/param_table.hpp>
#include <skytrack/payload/telemetry.hpp>
#include <skytrack/payload/video_messages.hpp>
#include <skytrack/payload/watchdogs.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/shared/rate_limiter.hpp>
#include <skytrack/transfer/template_upload.hpp>

namespace skytrack::payload {

struct StationSettings {
  Identity identity;
  TelemetrySection telemetry;
  WatchdogSection watchdogs;
  double uplink_status_hz = 1.0;       // CAMERA_TRACKING_IMAGE_STATUS on the slow link (0 = none)
  std::string template_store_path;     // where SKYTRACK_TEMPLATE_FLAGS_STORE writes (empty = refuse)
  SelectionRules selection;
  GimbalRole gimbal_role = GimbalRole::manager;
  Party gimbal_manager{1, 1};          // device role: the autopilot's manager we obey and report to
  VideoAnnouncement video;             // the live stream, when enabled (VIDEO_STREAM_*, CAMERA_INFORMATION)
};

class PayloadStation {
 public:
  // Where a message goes, which of our components sends it, and its class on the rate-limited uplink.
  using Sink = std::function<void(LinkId link, Component from, const protocol::Message& message, link::Priority)>;
  // One link's counters for SKYTRACK_LINK_STATS (the station fills time and link id).
  using LinkStatsSource = std::function<protocol::msg::SkytrackLinkStats(LinkId link)>;

  // The references must outlive the station. `frames` is stepped by its own thread (or a test).
  PayloadStation(StationSettings settings, const Clock& clock, FrameLoop& frames, ParamTable& params,
                 const gimbal::Capabilities& caps, std::shared_ptr<spdlog::logger> log);

  void set_sink(Sink sink) { sink_ = std::move(sink); }
  void set_link_stats(LinkStatsSource source) { link_stats_ = std::move(source); }

  // A message that passed the signing check on `from.link`, from from.system/from.component.
  void on_message(const protocol::Message& message, const ReplyTo& from);
  // Streams, the uplink status, the watchdog, template timeouts; call every 10-20 ms.
  void tick();
  // An event from the frame loop, on the station's thread (main posts it through the event loop).
  void on_loop_event(LoopEvent event);

  [[nodiscard]] bool ground_station_up() const { return watchdog_.up(); }
  // Gimbal setpoints refused: from parties not in control, or not our manager (device role).
  [[nodiscard]] std::uint64_t refused_setpoints() const { return refused_setpoints_; }
  [[nodiscard]] const StationSettings& settings() const { return settings_; }

 private:
  // station.cpp
  void on_heartbeat(const protocol::msg::Heartbeat& m, const ReplyTo& from);
  void on_timesync(const protocol::msg::Timesync& m, const ReplyTo& from);
  void send(LinkId link, Component from, const protocol::Message& message,
            link::Priority priority = link::Priority::command);
  void status_text(const StatusEvent& e);
  [[nodiscard]] std::uint32_t time_boot_ms() const;
  // station_commands.cpp
  void on_command(const CommandLong& c, const ReplyTo& from);
  void act(const CommandLong& c, const CommandDecision& d, const ReplyTo& from);
  void ack(const ReplyTo& to, std::uint8_t from_component, std::uint16_t command, protocol::MavResult result);
  // station_params.cpp
  void on_param_request_list(const protocol::msg::ParamRequestList& m, const ReplyTo& to);
  void on_param_request_read(const protocol::msg::ParamRequestRead& m, const ReplyTo& to);
  void on_param_set(const protocol::msg::ParamSet& m, const ReplyTo& to);
  // station_templates.cpp
  void on_template_begin(const protocol::msg::SkytrackTemplateBegin& m, const ReplyTo& from);
  void on_template_chunk(const protocol::msg::SkytrackTemplateChunk& m, const ReplyTo& from);
  void finish_template(const ReplyTo& from);
  // station_selections.cpp
  void on_selection(const protocol::msg::SkytrackTrackSelection& m, const ReplyTo& from);
  void on_selection_done(const SelectionDone& e);
  // station_telemetry.cpp
  void send_requested(std::uint32_t message_id, const ReplyTo& to);
  void send_stream(std::uint32_t message_id);
  void send_link_stats();
  void uplink_status();
  void send_sampled_frame(const SampledFrame& f);
  // station_gimbal.cpp
  void on_manual(const protocol::msg::GimbalManagerSetManualControl& m, const ReplyTo& from);
  void on_pitchyaw(const protocol::msg::GimbalManagerSetPitchyaw& m, const ReplyTo& from);
  void on_manager_set_attitude(const protocol::msg::GimbalManagerSetAttitude& m, const ReplyTo& from);
  void on_device_set_attitude(const protocol::msg::GimbalDeviceSetAttitude& m, const ReplyTo& from);
  [[nodiscard]] bool may_steer(const ReplyTo& from);  // manager role and the sender may (counts refusals)
  void point(const PointingRequest& r);
  [[nodiscard]] protocol::MavResult configure_control(const CommandLong& c, const ReplyTo& from);
  void device_status_to_manager();
  void ask_manager(const ManagerPointing& p);
  void on_command_ack(const protocol::msg::CommandAck& m, const ReplyTo& from);

  StationSettings settings_;
  const Clock& clock_;
  FrameLoop& frames_;
  ParamTable& params_;
  gimbal::Capabilities caps_;
  std::shared_ptr<spdlog::logger> log_;
  MonoTime boot_;
  Sink sink_;
  LinkStatsSource link_stats_;

  MessageScheduler scheduler_;
  CommandTable commands_;
  LinkWatchdog watchdog_;
  transfer::TemplateReceiver templates_;
  std::optional<ReplyTo> template_from_;
  Party gcs_{0, 0};  // the ground station last heard (its heartbeat)
  struct AnsweredSelection {
    std::uint8_t system;
    std::uint16_t request_id;
    std::optional<protocol::SkytrackSelectionStatus> outcome;  // unset while the frame loop works on it
  };
  std::deque<AnsweredSelection> selections_;
  MonoTime next_uplink_status_;
  MonoTime next_device_status_;
  ControlArbiter arbiter_;
  DeviceFilter device_filter_;
  LinkId device_manager_link_ = LinkId::uplink;  // where our manager was last heard
  std::uint64_t refused_setpoints_ = 0;
  bool yaw_refusal_told_ = false;
  ManagerClient manager_client_;  // device role: tracking asks our manager to point
};

}  // namespace skytrack::payload
