#pragma once
// The gimbal protocol v2 (reference 2.3; mavlink.io services/gimbal_v2) in the payload's two roles, as pure
// functions and one small state holder: typed message + state in, setpoint / answer out. No I/O — the
// payload station calls them and carries out what they return.
//
//   gimbal.role: manager   (the default; autopilots that only pass bytes through) — component 154 is manager
//                          and device at once, so by the spec both message sets name the device 1
//                          (gimbal_device_id 1..6 "if the manager and the device are the same component").
//                          Ground stations take control with MAV_CMD_DO_GIMBAL_MANAGER_CONFIGURE; setpoints
//                          (SET_ATTITUDE, SET_PITCHYAW, SET_MANUAL_CONTROL, DO_GIMBAL_MANAGER_PITCHYAW) from
//                          anyone else are ignored while someone is in control.
//   gimbal.role: device    (behind ArduPilot AP_Mount "MAVLink gimbal v2" / PX4's gimbal module) — component
//                          154 is only the device: it obeys GIMBAL_DEVICE_SET_ATTITUDE from its manager alone,
//                          streams GIMBAL_DEVICE_ATTITUDE_STATUS and answers GIMBAL_DEVICE_INFORMATION with
//                          gimbal_device_id 0 (the manager addresses it by its component id), and sends no
//                          manager messages. While it tracks, the camera (component 100) is a client of
//                          that manager (ManagerClient): it asks it to point rather than moving the gimbal.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <skytrack/payload/commands.hpp>
#include <skytrack/payload/config.hpp>
#include <skytrack/payload/watchdogs.hpp>
#include <skytrack/protocol/messages.hpp>
#include <skytrack/shared/clock.hpp>

namespace skytrack::payload {

[[nodiscard]] std::string_view to_string(GimbalRole r);

// The id by which the device is named in gimbal messages, per role (see the header comment).
inline constexpr std::uint8_t kSameComponentDeviceId = 1;
[[nodiscard]] constexpr std::uint8_t device_id_in_device_messages(GimbalRole r) {
  return r == GimbalRole::manager ? kSameComponentDeviceId : 0;
}
[[nodiscard]] constexpr std::uint8_t device_id_in_manager_messages(GimbalRole r, std::uint8_t gimbal_component) {
  return r == GimbalRole::manager ? kSameComponentDeviceId : gimbal_component;
}
// Whether a gimbal_device_id in a setpoint or command names our device: 0 = all, 1 (same component), or our
// component id (what skytrack-gcs and QGroundControl put when they address the component).
[[nodiscard]] bool names_our_device(float device_id, std::uint8_t gimbal_component);

struct Party {
  std::uint8_t system = 0;
  std::uint8_t component = 0;
  [[nodiscard]] bool none() const { return system == 0 && component == 0; }
  friend bool operator==(const Party&, const Party&) = default;
};

// Who controls the gimbal (manager role): MAV_CMD_DO_GIMBAL_MANAGER_CONFIGURE p1..p4 =
// primary sysid, primary compid, secondary sysid, secondary compid; each 0..255, or
//   -1 leave unchanged, -2 the sender itself, -3 release if the sender is the one in control.
// Nobody in control (the start, and after every release): anyone's setpoints move the gimbal.
class ControlArbiter {
 public:
  struct Answer {
    protocol::MavResult result = protocol::MavResult::ACCEPTED;
    std::string reason;  // why not accepted
  };
  [[nodiscard]] Answer configure(const std::array<float, 4>& p, Party sender);
  // Whether a setpoint or pointing command from `sender` may move the gimbal now.
  [[nodiscard]] bool allows(Party sender) const;
  // Takes control away from `holder` (primary or secondary), e.g. a ground station that went silent.
  void release(Party holder);
  [[nodiscard]] Party primary() const { return primary_; }
  [[nodiscard]] Party secondary() const { return secondary_; }

 private:
  Party primary_;
  Party secondary_;
};

// What a gimbal setpoint message asks for, in the payload's units (MAVLink pitch = our tilt, positive up;
// yaw = our pan, positive right, vehicle frame). NaN fields: not given.
struct PointingRequest {
  ManualSetpoint setpoint;
  bool retract = false;       // RETRACT flag: stow (tilt down as far as it goes, pan 0)
  bool neutral = false;       // NEUTRAL flag: forward (pan 0, tilt 0)
  bool yaw_refused = false;   // yaw asked in the earth frame, which this device cannot hold (no vehicle heading)
};

// GIMBAL_DEVICE_SET_ATTITUDE (device role) and GIMBAL_MANAGER_SET_ATTITUDE (manager role): a quaternion (NaN =
// no angles) and body rates (NaN = none on that axis), with the frame flags of the message description:
// YAW_IN_VEHICLE_FRAME, YAW_IN_EARTH_FRAME, or neither (then YAW_LOCK means earth frame).
[[nodiscard]] PointingRequest pointing_from_attitude(std::uint32_t flags, const std::array<float, 4>& q,
                                                     float pitch_rate_rads, float yaw_rate_rads);
[[nodiscard]] PointingRequest pointing_from(const protocol::msg::GimbalDeviceSetAttitude& m);
[[nodiscard]] PointingRequest pointing_from(const protocol::msg::GimbalManagerSetAttitude& m);

// Pan/tilt (roll ignored) from a quaternion (w, x, y, z), the inverse of telemetry's pan_tilt_quaternion;
// nullopt when a component is NaN or the quaternion is all zero.
struct PanTilt {
  double pan_rad = 0.0;
  double tilt_rad = 0.0;
};
[[nodiscard]] std::optional<PanTilt> pan_tilt_from_quaternion(const std::array<float, 4>& q);

// Device role: a GIMBAL_DEVICE_SET_ATTITUDE is obeyed only when it comes from our manager and names us.
struct DeviceFilter {
  Party manager;                   // e.g. the autopilot: our system id, component 1
  std::uint8_t system_id = 1;      // ours
  std::uint8_t gimbal_component = 154;
  [[nodiscard]] bool accepts(const protocol::msg::GimbalDeviceSetAttitude& m, Party sender) const;
};

// Device role, tracking: the camera as a gimbal manager client (gimbal protocol v2). It takes primary control
// with DO_GIMBAL_MANAGER_CONFIGURE (-2, -2: itself) — once a second until the manager's COMMAND_ACK accepts it,
// and again after a second without requests (a manager that restarted has forgotten us) — asks for rates or
// angles with GIMBAL_MANAGER_SET_PITCHYAW for our device, and when tracking ends sends zero rates and releases
// control (-3). Time comes in with each call; the station sends what it returns, in this order.
class ManagerClient {
 public:
  struct Messages {
    std::optional<protocol::msg::CommandLong> take;  // before the request
    protocol::msg::GimbalManagerSetPitchyaw request;
    std::optional<protocol::msg::CommandLong> release;  // after it (stop)
  };
  ManagerClient(Party manager, std::uint8_t gimbal_component);
  // One request of the tracking law (NaN fields: not asked); `stop`: tracking ended.
  [[nodiscard]] Messages ask(const ManualSetpoint& setpoint, bool stop, MonoTime now);
  // A COMMAND_ACK from our manager; returns whether it changed our control (a CONFIGURE of ours was open).
  [[nodiscard]] bool on_ack(const protocol::msg::CommandAck& ack);
  [[nodiscard]] bool in_control() const { return in_control_; }

 private:
  [[nodiscard]] protocol::msg::CommandLong configure(float who) const;
  Party manager_;
  std::uint8_t gimbal_component_;
  std::optional<MonoTime> last_request_;
  std::optional<MonoTime> last_take_;  // set while a take of ours may be answered
  bool in_control_ = false;
};

}  // namespace skytrack::payload
