#include <skytrack/payload/commands.hpp>

#include <skytrack/payload/addressing.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace skytrack::payload {

using protocol::MavCmd;
using protocol::MavResult;

namespace {

constexpr auto retry_memory = std::chrono::seconds{10};  // > a GCS's 3 tries × 3 s
constexpr std::size_t max_answered = 32;

bool in_unit(double v) { return std::isfinite(v) && v >= 0.0 && v <= 1.0; }
double deg_to_rad(float deg) { return static_cast<double>(deg) * std::numbers::pi / 180.0; }
bool contains(const std::vector<std::uint32_t>& v, std::uint32_t x) {
  return std::find(v.begin(), v.end(), x) != v.end();
}
bool same_command(const CommandLong& a, const CommandLong& b) {
  return a.command == b.command && a.source_system == b.source_system &&
         a.source_component == b.source_component && a.target_component == b.target_component &&
         std::equal(a.param.begin(), a.param.end(), b.param.begin(), [](float x, float y) {
           return x == y || (std::isnan(x) && std::isnan(y));
         });
}
// Camera-side target id (p4/p5/p1 of the tracking commands): 0 = all cameras, else our compid.
bool camera_id_matches(float p, std::uint8_t camera_component) {
  return p == 0.0F || p == static_cast<float>(camera_component) || std::isnan(p);
}

using Params = std::array<float, 7>;

CommandDecision deny(CommandDecision d, MavResult r, std::string why) {
  d.result = r;
  d.reason = std::move(why);
  return d;
}
CommandDecision accept(CommandDecision d, CommandAction a) {
  d.result = MavResult::ACCEPTED;
  d.action = std::move(a);
  return d;
}
// Not for us after all (another camera's id): no answer.
CommandDecision silent(CommandDecision d) {
  d.answer = false;
  return d;
}

// Sets which of our components answers; a refusal when the command went to the other one (or, for the
// manager commands, when we are only a gimbal device).
std::optional<CommandDecision> route(const CommandLong& c, const Identity& id, bool gimbal_manager,
                                     CommandDecision& d) {
  const bool to_camera = c.target_component == id.camera_component;
  const bool to_gimbal = c.target_component == id.gimbal_component;
  switch (static_cast<MavCmd>(c.command)) {
    case MavCmd::CAMERA_TRACK_POINT:
    case MavCmd::CAMERA_TRACK_RECTANGLE:
    case MavCmd::CAMERA_STOP_TRACKING:
      d.from_component = id.camera_component;
      if (to_gimbal) return deny(d, MavResult::UNSUPPORTED, "tracking commands go to the camera");
      return std::nullopt;
    case MavCmd::DO_GIMBAL_MANAGER_PITCHYAW:
    case MavCmd::DO_GIMBAL_MANAGER_CONFIGURE:
      d.from_component = id.gimbal_component;
      if (to_camera) return deny(d, MavResult::UNSUPPORTED, "gimbal commands go to the gimbal");
      if (!gimbal_manager) return deny(d, MavResult::UNSUPPORTED, "a gimbal device: the manager is the autopilot");
      return std::nullopt;
    default:
      // Broadcast commands we do not know are answered by the camera component.
      d.from_component = to_gimbal ? id.gimbal_component : id.camera_component;
      return std::nullopt;
  }
}

CommandDecision track_point(const Params& p, const Identity& id, CommandDecision d) {
  if (!camera_id_matches(p[3], id.camera_component)) return silent(d);
  const double r = std::isfinite(p[2]) ? p[2] : 0.0;
  if (!in_unit(p[0]) || !in_unit(p[1]) || r < 0.0 || r > 0.5) {
    return deny(d, MavResult::DENIED, "point outside the image or radius not in 0..0.5");
  }
  return accept(d, TrackPoint{p[0], p[1], r});
}

CommandDecision track_rectangle(const Params& p, const Identity& id, CommandDecision d) {
  if (!camera_id_matches(p[4], id.camera_component)) return silent(d);
  if (!in_unit(p[0]) || !in_unit(p[1]) || !in_unit(p[2]) || !in_unit(p[3]) || !(p[2] > p[0]) || !(p[3] > p[1])) {
    return deny(d, MavResult::DENIED, "rectangle not inside 0..1 with top-left before bottom-right");
  }
  return accept(d, TrackRectangle{p[0], p[1], p[2], p[3]});
}

CommandDecision gimbal_pitch_yaw(const Params& p, const Identity& id, CommandDecision d) {
  // p7: gimbal device id; 0 = all, else our compid (1..6 would be non-MAVLink gimbals: not ours).
  if (!(p[6] == 0.0F || std::isnan(p[6]) || p[6] == static_cast<float>(id.gimbal_component))) {
    return deny(d, MavResult::DENIED, "no such gimbal device");
  }
  const auto opt = [](float deg) { return std::isnan(deg) ? std::nan("") : deg_to_rad(deg); };
  const double pitch = opt(p[0]);
  const double yaw = opt(p[1]);
  const double pitch_rate = opt(p[2]);
  const double yaw_rate = opt(p[3]);
  for (double v : {pitch, yaw, pitch_rate, yaw_rate}) {
    if (std::isinf(v)) return deny(d, MavResult::DENIED, "infinite angle or rate");
  }
  if (std::isnan(pitch) && std::isnan(yaw) && std::isnan(pitch_rate) && std::isnan(yaw_rate)) {
    return deny(d, MavResult::DENIED, "no angle and no rate given");
  }
  const auto flags = std::isfinite(p[4]) && p[4] >= 0 ? static_cast<std::uint32_t>(p[4]) : 0U;
  return accept(d, GimbalPitchYaw{pitch, yaw, pitch_rate, yaw_rate, flags});
}

CommandDecision request_message(const Params& p, const CommandTable::Capabilities& caps, CommandDecision d) {
  if (!std::isfinite(p[0]) || p[0] < 0) return deny(d, MavResult::DENIED, "bad message id");
  const auto id = static_cast<std::uint32_t>(p[0]);
  if (!contains(caps.requestable, id) && !contains(caps.streamable, id)) {
    return deny(d, MavResult::UNSUPPORTED, "message " + std::to_string(id) + " not available");
  }
  return accept(d, RequestMessage{id, p[1]});
}

CommandDecision set_message_interval(const Params& p, const CommandTable::Capabilities& caps, CommandDecision d) {
  if (!std::isfinite(p[0]) || p[0] < 0) return deny(d, MavResult::DENIED, "bad message id");
  const auto id = static_cast<std::uint32_t>(p[0]);
  if (!contains(caps.streamable, id)) {
    return deny(d, MavResult::UNSUPPORTED, "message " + std::to_string(id) + " is not streamed");
  }
  const double us = p[1];
  if (!(us == -1.0 || us >= 0.0) || !std::isfinite(us)) {
    return deny(d, MavResult::DENIED, "interval must be -1, 0 or > 0 microseconds");
  }
  return accept(d, SetMessageInterval{id, us});
}

}  // namespace

CommandTable::CommandTable(Identity id, Capabilities caps) : id_{id}, caps_{std::move(caps)} {}

std::span<const MavCmd> CommandTable::handled() {
  static constexpr std::array list{MavCmd::REQUEST_MESSAGE,           MavCmd::SET_MESSAGE_INTERVAL,
                                   MavCmd::DO_GIMBAL_MANAGER_PITCHYAW, MavCmd::DO_GIMBAL_MANAGER_CONFIGURE,
                                   MavCmd::CAMERA_TRACK_POINT,         MavCmd::CAMERA_TRACK_RECTANGLE,
                                   MavCmd::CAMERA_STOP_TRACKING};
  return list;
}

CommandDecision CommandTable::classify(const CommandLong& c) const {
  CommandDecision d;
  if (!addressed_to_us(c.target_system, c.target_component, id_, Addressee::camera_or_gimbal)) {
    d.answer = false;
    d.reason = for_our_system(c.target_system, id_) ? "for another component" : "for another system";
    return d;
  }
  if (auto refused = route(c, id_, caps_.gimbal_manager, d)) return *refused;
  const auto& p = c.param;
  switch (static_cast<MavCmd>(c.command)) {
    case MavCmd::CAMERA_TRACK_POINT: return track_point(p, id_, d);
    case MavCmd::CAMERA_TRACK_RECTANGLE: return track_rectangle(p, id_, d);
    case MavCmd::CAMERA_STOP_TRACKING:
      return camera_id_matches(p[0], id_.camera_component) ? accept(d, StopTracking{}) : silent(d);
    case MavCmd::DO_GIMBAL_MANAGER_PITCHYAW: return gimbal_pitch_yaw(p, id_, d);
    case MavCmd::DO_GIMBAL_MANAGER_CONFIGURE: return accept(d, GimbalConfigure{});
    case MavCmd::REQUEST_MESSAGE: return request_message(p, caps_, d);
    case MavCmd::SET_MESSAGE_INTERVAL: return set_message_interval(p, caps_, d);
    default: break;  // the dialect's other commands (the gcs's, the link's USER_n) and all the rest
  }
  return deny(d, MavResult::UNSUPPORTED, "command " + std::to_string(c.command) + " not supported");
}

std::optional<CommandTable::Answered> CommandTable::find_answered(const CommandLong& cmd,
                                                                  MonoTime now) const {
  for (auto it = answered_.rbegin(); it != answered_.rend(); ++it) {
    if (now - it->at <= retry_memory && same_command(it->cmd, cmd)) return *it;
  }
  return std::nullopt;
}

CommandDecision CommandTable::decide(const CommandLong& cmd, MonoTime now) {
  CommandDecision d = classify(cmd);
  if (!d.answer) return d;
  if (cmd.confirmation > 0) {
    if (auto prev = find_answered(cmd, now)) {
      d.result = prev->result;
      d.action.reset();
      d.duplicate = true;
      return d;
    }
  }
  record_result(cmd, d.result, now);
  return d;
}

void CommandTable::record_result(const CommandLong& cmd, MavResult result, MonoTime now) {
  for (auto& a : answered_) {
    if (same_command(a.cmd, cmd) && now - a.at <= retry_memory) {
      a.result = result;
      a.at = now;
      return;
    }
  }
  answered_.push_back(Answered{cmd, result, now});
  if (answered_.size() > max_answered) answered_.erase(answered_.begin());
}

}  // namespace skytrack::payload
