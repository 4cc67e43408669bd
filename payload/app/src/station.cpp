// PayloadStation's core: which handler a message goes to (after the one addressing rule, in the
// handlers), the ground-station watchdog, the frame loop's events, and the sink.
#include <skytrack/payload/station.hpp>

#include <algorithm>

#include <skytrack/payload/command_int.hpp>
#include <skytrack/shared/overloaded.hpp>

namespace skytrack::payload {
namespace {

namespace msg = protocol::msg;

std::vector<StreamDefault> stream_defaults(const StationSettings& s) {
  const auto& t = s.telemetry;
  std::vector<StreamDefault> d{{msg::Heartbeat::ID, t.heartbeat_hz},
                               {msg::GimbalDeviceAttitudeStatus::ID, t.attitude_hz},
                               {msg::CameraTrackingImageStatus::ID, t.tracking_status_hz},
                               {msg::SkytrackTrackerStatus::ID, t.tracker_status_hz},
                               {msg::SkytrackFrameChunk::ID, t.frames_hz},
                               {msg::SkytrackLinkStats::ID, 1.0}};
  if (s.gimbal_role == GimbalRole::manager) d.push_back({msg::GimbalManagerStatus::ID, t.manager_status_hz});
  return d;
}

CommandTable::Capabilities capabilities(const StationSettings& s) {
  CommandTable::Capabilities c;
  c.requestable = {msg::CameraInformation::ID, msg::GimbalDeviceInformation::ID};
  if (s.gimbal_role == GimbalRole::manager) c.requestable.push_back(msg::GimbalManagerInformation::ID);
  if (s.video.enabled) {
    c.requestable.push_back(msg::VideoStreamInformation::ID);
    c.requestable.push_back(msg::VideoStreamStatus::ID);
  }
  c.gimbal_manager = s.gimbal_role == GimbalRole::manager;
  for (const auto& d : stream_defaults(s)) c.streamable.push_back(d.message_id);
  return c;
}

}  // namespace

PayloadStation::PayloadStation(StationSettings settings, const Clock& clock, FrameLoop& frames, ParamTable& params,
                               const gimbal::Capabilities& caps, std::shared_ptr<spdlog::logger> log)
    : settings_{std::move(settings)},
      clock_{clock},
      frames_{frames},
      params_{params},
      caps_{caps},
      log_{std::move(log)},
      boot_{clock.now()},
      scheduler_{stream_defaults(settings_)},
      commands_{settings_.identity, capabilities(settings_)},
      watchdog_{std::chrono::milliseconds{settings_.watchdogs.gcs_timeout_ms}},
      templates_{transfer::ReceiverConfig{.own_system = settings_.identity.system_id,
                                          .own_component = settings_.identity.camera_component}},
      next_uplink_status_{boot_},
      next_device_status_{boot_},
      device_filter_{settings_.gimbal_manager, settings_.identity.system_id, settings_.identity.gimbal_component},
      manager_client_{settings_.gimbal_manager, settings_.identity.gimbal_component} {}

std::uint32_t PayloadStation::time_boot_ms() const {
  return static_cast<std::uint32_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(clock_.now() - boot_).count());
}

void PayloadStation::on_message(const protocol::Message& message, const ReplyTo& from) {
  const auto& id = settings_.identity;
  if (from.system == id.system_id && (from.component == id.camera_component || from.component == id.gimbal_component)) {
    return;  // our own traffic echoed back
  }
  std::visit(Overloaded{
                 [&](const msg::Heartbeat& m) { on_heartbeat(m, from); },
                 [&](const msg::CommandLong& m) { on_command(to_command_long(m, from.system, from.component), from); },
                 [&](const msg::CommandInt& m) { on_command(to_command_long(m, from.system, from.component), from); },
                 [&](const msg::GimbalManagerSetManualControl& m) { on_manual(m, from); },
                 [&](const msg::GimbalManagerSetPitchyaw& m) { on_pitchyaw(m, from); },
                 [&](const msg::GimbalManagerSetAttitude& m) { on_manager_set_attitude(m, from); },
                 [&](const msg::GimbalDeviceSetAttitude& m) { on_device_set_attitude(m, from); },
                 [&](const msg::CommandAck& m) { on_command_ack(m, from); },
                 [&](const msg::ParamRequestList& m) { on_param_request_list(m, from); },
                 [&](const msg::ParamRequestRead& m) { on_param_request_read(m, from); },
                 [&](const msg::ParamSet& m) { on_param_set(m, from); },
                 [&](const msg::SkytrackTrackSelection& m) { on_selection(m, from); },
                 [&](const msg::SkytrackTemplateBegin& m) { on_template_begin(m, from); },
                 [&](const msg::SkytrackTemplateChunk& m) { on_template_chunk(m, from); },
                 [&](const msg::Timesync& m) { on_timesync(m, from); },
                 [](const auto&) {},
             },
             message);
}

void PayloadStation::on_heartbeat(const msg::Heartbeat& m, const ReplyTo& from) {
  if (m.type != static_cast<std::uint8_t>(protocol::MavType::GCS)) return;
  gcs_ = Party{from.system, from.component};
  const auto ev = watchdog_.heartbeat(clock_.now());
  if (ev == LinkEvent::connected) {
    status_text(make_event(EventKind::link_connected));
  } else if (ev == LinkEvent::back) {
    status_text(make_event(EventKind::link_back));
    frames_.push(LinkStateRequest{true});
  }
}

void PayloadStation::on_timesync(const msg::Timesync& m, const ReplyTo& from) {
  if (m.tc1 != 0) return;  // an answer to someone else
  msg::Timesync r;
  r.tc1 = std::chrono::duration_cast<std::chrono::nanoseconds>(clock_.now().time_since_epoch()).count();
  r.ts1 = m.ts1;
  r.target_system = from.system;
  r.target_component = from.component;
  send(from.link, Component::camera, r);
}

void PayloadStation::tick() {
  const MonoTime now = clock_.now();
  for (const auto id : scheduler_.due(now)) send_stream(id);
  if (watchdog_.poll(now) == LinkEvent::lost) {
    status_text(make_event(EventKind::link_lost));
    frames_.push(LinkStateRequest{false});
    arbiter_.release(gcs_);  // a vanished station does not lock the others out
  }
  if (auto a = templates_.poll(now); a && template_from_) send(template_from_->link, Component::camera, *a);
  if (now >= next_uplink_status_) {
    const double hz = std::max(0.1, settings_.telemetry.heartbeat_hz);
    next_uplink_status_ = now + std::chrono::nanoseconds{static_cast<std::int64_t>(1e9 / hz)};
    uplink_status();
  }
  if (settings_.gimbal_role == GimbalRole::device && settings_.telemetry.attitude_hz > 0 && now >= next_device_status_) {
    next_device_status_ = now + std::chrono::nanoseconds{static_cast<std::int64_t>(1e9 / settings_.telemetry.attitude_hz)};
    device_status_to_manager();
  }
}

void PayloadStation::on_loop_event(LoopEvent event) {
  std::visit(Overloaded{
                 [&](const SelectionDone& e) { on_selection_done(e); },
                 [&](const CommandDone& e) {
                   commands_.record_result(e.command, e.result, clock_.now());
                   ack(e.reply, settings_.identity.camera_component, e.command.command, e.result);
                 },
                 [&](const StatusDone& e) { status_text(e.event); },
                 [&](const SampledFrame& e) { send_sampled_frame(e); },
                 [&](const ManagerPointing& e) { ask_manager(e); },
             },
             event);
}

void PayloadStation::send(LinkId link, Component from, const protocol::Message& message, link::Priority priority) {
  if (sink_) sink_(link == LinkId::local ? LinkId::uplink : link, from, message, priority);
}

void PayloadStation::status_text(const StatusEvent& e) {
  log_->info("event: {}", e.text);
  const auto m = make_statustext(e);
  send(LinkId::uplink, Component::camera, m);
  send(LinkId::downlink, Component::camera, m);
}

}  // namespace skytrack::payload
