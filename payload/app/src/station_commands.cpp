// COMMAND_LONG and COMMAND_INT (both arrive as a CommandLong): CommandTable decides whether a command is
// ours, a retry or refused; this acts on it — through the frame loop (tracking, answered when the loop has
// tried), the gimbal handlers, or at once (requests, intervals).
#include <skytrack/payload/station.hpp>

#include <skytrack/shared/overloaded.hpp>

namespace skytrack::payload {

namespace msg = protocol::msg;
using protocol::MavResult;

void PayloadStation::on_command(const CommandLong& c, const ReplyTo& from) {
  auto d = commands_.decide(c, clock_.now());
  if (!d.answer) return;
  if (d.duplicate || !d.action) {
    if (!d.reason.empty() && !d.duplicate) {
      log_->info("command {} from {}/{}: {} ({})", c.command, from.system, from.component, to_string(d.result),
                 d.reason);
    }
    ack(from, d.from_component, c.command, d.result);
    return;
  }
  act(c, d, from);
}

void PayloadStation::act(const CommandLong& c, const CommandDecision& d, const ReplyTo& from) {
  const MonoTime now = clock_.now();
  const auto answer = [&](MavResult r) {
    commands_.record_result(c, r, now);
    ack(from, d.from_component, c.command, r);
  };
  const auto track = [&](const std::variant<TrackPoint, TrackRectangle>& what) {
    const auto snap = frames_.snapshot();
    if (!snap.have_frame || !snap.camera_ok) return answer(MavResult::TEMPORARILY_REJECTED);
    frames_.push(TrackCommandRequest{from, c, what});  // answered when the frame loop has tried
  };
  std::visit(
      Overloaded{
          [&](const TrackPoint& a) { track(a); },
          [&](const TrackRectangle& a) { track(a); },
          [&](const StopTracking&) { frames_.push(StopRequest{from, c}); },
          [&](const GimbalPitchYaw& a) {
            if (!may_steer(from)) return answer(MavResult::NOT_IN_CONTROL);  // DO_GIMBAL_MANAGER_CONFIGURE
            PointingRequest r;
            r.setpoint = ManualSetpoint{a.pitch_rad, a.yaw_rad, a.pitch_rate_rads, a.yaw_rate_rads};
            r.retract = (a.flags & static_cast<std::uint32_t>(protocol::GimbalManagerFlags::RETRACT)) != 0;
            r.neutral = (a.flags & static_cast<std::uint32_t>(protocol::GimbalManagerFlags::NEUTRAL)) != 0;
            point(r);
            ack(from, d.from_component, c.command, MavResult::ACCEPTED);
          },
          [&](const RequestMessage& a) {
            const bool video = a.message_id == msg::VideoStreamInformation::ID || a.message_id == msg::VideoStreamStatus::ID;
            if (video && !names_our_stream(a.param2)) return answer(MavResult::DENIED);  // no such stream
            ack(from, d.from_component, c.command, MavResult::ACCEPTED);
            send_requested(a.message_id, from);
          },
          [&](const SetMessageInterval& a) {
            const auto r = scheduler_.set_interval(a.message_id, a.interval_us, now);
            if (r == IntervalResult::accepted && a.message_id == msg::SkytrackFrameChunk::ID) {
              frames_.set_frame_interval_us(*scheduler_.interval_us(msg::SkytrackFrameChunk::ID));
            }
            answer(r == IntervalResult::accepted      ? MavResult::ACCEPTED
                   : r == IntervalResult::unsupported ? MavResult::UNSUPPORTED
                                                      : MavResult::DENIED);
          },
          [&](const GimbalConfigure&) { answer(configure_control(c, from)); },
      },
      *d.action);
}

void PayloadStation::ack(const ReplyTo& to, std::uint8_t from_component, std::uint16_t command, MavResult result) {
  msg::CommandAck a;
  a.command = command;
  a.result = static_cast<std::uint8_t>(result);
  a.progress = result == MavResult::IN_PROGRESS ? 0 : 255;
  a.target_system = to.system;
  a.target_component = to.component;
  send(to.link, from_component == settings_.identity.gimbal_component ? Component::gimbal : Component::camera, a);
}

}  // namespace skytrack::payload
