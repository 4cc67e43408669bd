#include <skytrack/payload/gimbal_roles.hpp>

#include <cmath>
#include <utility>

namespace skytrack::payload {
namespace {

namespace msg = protocol::msg;
using DF = protocol::GimbalDeviceFlags;

bool has(std::uint32_t flags, DF f) { return (flags & static_cast<std::uint32_t>(f)) != 0; }

// One CONFIGURE field: the value to store, or nullopt when it is not a valid choice.
std::optional<std::uint8_t> resolve(float v, std::uint8_t current, std::uint8_t self, bool sender_in_control) {
  if (!std::isfinite(v) || v != std::floor(v)) return std::nullopt;
  if (v == -1.0F) return current;
  if (v == -2.0F) return self;
  if (v == -3.0F) return sender_in_control ? std::uint8_t{0} : current;
  if (v >= 0.0F && v <= 255.0F) return static_cast<std::uint8_t>(v);
  return std::nullopt;
}

}  // namespace

std::string_view to_string(GimbalRole r) { return name_of(kGimbalRoleNames, r); }

bool names_our_device(float id, std::uint8_t gimbal_component) {
  return std::isnan(id) || id == 0.0F || id == static_cast<float>(kSameComponentDeviceId) ||
         id == static_cast<float>(gimbal_component);
}

ControlArbiter::Answer ControlArbiter::configure(const std::array<float, 4>& p, Party sender) {
  const auto pair = [&](float vs, float vc, Party current) -> std::optional<Party> {
    const bool owner = !current.none() && current == sender;
    const auto s = resolve(vs, current.system, sender.system, owner);
    const auto c = resolve(vc, current.component, sender.component, owner);
    if (!s || !c) return std::nullopt;
    return Party{*s, *c};
  };
  const auto primary = pair(p[0], p[1], primary_);
  const auto secondary = pair(p[2], p[3], secondary_);
  if (!primary || !secondary) {
    return {protocol::MavResult::DENIED,
            "system and component ids must be 0..255, -1 (unchanged), -2 (self) or -3 (release)"};
  }
  primary_ = *primary;
  secondary_ = *secondary;
  return {};
}

void ControlArbiter::release(Party holder) {
  if (holder.none()) return;
  if (primary_ == holder) primary_ = {};
  if (secondary_ == holder) secondary_ = {};
}

bool ControlArbiter::allows(Party sender) const {
  if (primary_.none() && secondary_.none()) return true;
  return (!primary_.none() && sender == primary_) || (!secondary_.none() && sender == secondary_);
}

std::optional<PanTilt> pan_tilt_from_quaternion(const std::array<float, 4>& qf) {
  for (const float v : qf) {
    if (!std::isfinite(v)) return std::nullopt;
  }
  const double w = qf[0], x = qf[1], y = qf[2], z = qf[3];
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  if (!(n > 1e-6)) return std::nullopt;  // all zero: no rotation given
  const double sinp = std::clamp(2.0 * (w * y - z * x) / (n * n), -1.0, 1.0);
  return PanTilt{std::atan2(2.0 * (w * z + x * y), (w * w + x * x - y * y - z * z)), std::asin(sinp)};
}

PointingRequest pointing_from_attitude(std::uint32_t flags, const std::array<float, 4>& q, float pitch_rate_rads,
                                       float yaw_rate_rads) {
  PointingRequest r;
  r.retract = has(flags, DF::RETRACT);
  r.neutral = has(flags, DF::NEUTRAL);
  // The frame of yaw (message description): explicit flags first; with neither, YAW_LOCK means earth frame.
  const bool earth = has(flags, DF::YAW_IN_EARTH_FRAME) ||
                     (!has(flags, DF::YAW_IN_VEHICLE_FRAME) && has(flags, DF::YAW_LOCK));
  if (const auto pt = pan_tilt_from_quaternion(q)) {
    r.setpoint.pitch_rad = pt->tilt_rad;
    if (earth) {
      r.yaw_refused = true;
    } else {
      r.setpoint.yaw_rad = pt->pan_rad;
    }
  }
  if (std::isfinite(pitch_rate_rads)) r.setpoint.pitch_rate_rads = pitch_rate_rads;
  if (std::isfinite(yaw_rate_rads)) {
    if (earth) {
      r.yaw_refused = true;
    } else {
      r.setpoint.yaw_rate_rads = yaw_rate_rads;
    }
  }
  return r;
}

PointingRequest pointing_from(const msg::GimbalDeviceSetAttitude& m) {
  return pointing_from_attitude(m.flags, m.q, m.angular_velocity_y, m.angular_velocity_z);
}

PointingRequest pointing_from(const msg::GimbalManagerSetAttitude& m) {
  return pointing_from_attitude(m.flags, m.q, m.angular_velocity_y, m.angular_velocity_z);
}

bool DeviceFilter::accepts(const msg::GimbalDeviceSetAttitude& m, Party sender) const {
  if (!(sender == manager)) return false;  // "the device must act only upon messages from its manager"
  const bool system_ok = m.target_system == system_id || m.target_system == 0;
  const bool component_ok = m.target_component == gimbal_component || m.target_component == 0;
  return system_ok && component_ok;
}

ManagerClient::ManagerClient(Party manager, std::uint8_t gimbal_component)
    : manager_{manager}, gimbal_component_{gimbal_component} {}

msg::CommandLong ManagerClient::configure(float who) const {
  msg::CommandLong c;
  c.target_system = manager_.system;
  c.target_component = manager_.component;
  c.command = std::to_underlying(protocol::MavCmd::DO_GIMBAL_MANAGER_CONFIGURE);
  c.param1 = c.param2 = who;
  c.param3 = c.param4 = -1.0F;  // secondary unchanged
  c.param7 = static_cast<float>(gimbal_component_);
  return c;
}

ManagerClient::Messages ManagerClient::ask(const ManualSetpoint& sp, bool stop, MonoTime now) {
  constexpr float kSelf = -2.0F, kRelease = -3.0F;  // CONFIGURE's "the sender" and "release" (ControlArbiter)
  constexpr auto kAgain = std::chrono::seconds{1};
  Messages out;
  if (last_request_ && now - *last_request_ > kAgain) in_control_ = false;
  if (!stop && !in_control_ && (!last_take_ || now - *last_take_ >= kAgain)) {
    out.take = configure(kSelf);
    last_take_ = now;
  }
  auto& m = out.request;
  m.target_system = manager_.system;
  m.target_component = manager_.component;
  m.gimbal_device_id = gimbal_component_;
  m.flags = static_cast<std::uint32_t>(protocol::GimbalManagerFlags::YAW_IN_VEHICLE_FRAME);
  m.pitch = static_cast<float>(sp.pitch_rad);
  m.yaw = static_cast<float>(sp.yaw_rad);
  m.pitch_rate = static_cast<float>(sp.pitch_rate_rads);
  m.yaw_rate = static_cast<float>(sp.yaw_rate_rads);
  last_request_ = now;
  if (stop) {
    out.release = configure(kRelease);
    last_request_.reset();
    last_take_.reset();  // the release's ACK is not an answer to a take
    in_control_ = false;
  }
  return out;
}

bool ManagerClient::on_ack(const msg::CommandAck& a) {
  if (!last_take_ || a.command != std::to_underlying(protocol::MavCmd::DO_GIMBAL_MANAGER_CONFIGURE)) return false;
  const bool accepted = a.result == std::to_underlying(protocol::MavResult::ACCEPTED);
  return std::exchange(in_control_, accepted) != accepted;
}

}  // namespace skytrack::payload
