#pragma once
// The messages the payload sends, built from plain values (pure; unit-tested field by field):
// heartbeats of its two components, the gimbal device/manager messages (reference 2.3), the camera
// tracking messages (2.4) and the detailed SKYTRACK_TRACKER_STATUS.
#include <cstdint>
#include <string_view>

#include <skytrack/gimbal/types.hpp>
#include <skytrack/payload/loop_messages.hpp>
#include <skytrack/protocol/messages.hpp>

namespace skytrack::payload {

namespace msg = skytrack::protocol::msg;

enum class Component : std::uint8_t { camera, gimbal };

[[nodiscard]] msg::Heartbeat make_heartbeat(Component c, bool healthy);
// Quaternion (w, x, y, z) of a pan (yaw, + right) then tilt (pitch, + up) rotation, roll 0.
[[nodiscard]] std::array<float, 4> pan_tilt_quaternion(double pan_rad, double tilt_rad);
// `device_id`: what the gimbal messages call the device in this role (gimbal_roles.hpp: 1 when manager and
// device are one component, else 0 in device messages and the device's component id in manager messages).
[[nodiscard]] msg::GimbalDeviceAttitudeStatus make_attitude_status(const LoopSnapshot& s, std::uint32_t time_boot_ms,
                                                                   std::uint8_t device_id);
struct ControlHolders {
  std::uint8_t primary_system = 0, primary_component = 0, secondary_system = 0, secondary_component = 0;
};
[[nodiscard]] msg::GimbalManagerStatus make_manager_status(std::uint32_t time_boot_ms, std::uint8_t device_id,
                                                           const ControlHolders& control);
[[nodiscard]] msg::GimbalManagerInformation make_manager_information(const gimbal::Capabilities& caps,
                                                                     std::uint32_t time_boot_ms,
                                                                     std::uint8_t device_id);
[[nodiscard]] msg::GimbalDeviceInformation make_device_information(const gimbal::Capabilities& caps,
                                                                   std::uint32_t time_boot_ms,
                                                                   std::uint8_t device_id);
// `gimbal_component`: the camera's gimbal (its component id); `has_video`: CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM.
[[nodiscard]] msg::CameraInformation make_camera_information(const LoopSnapshot& s, std::uint32_t time_boot_ms,
                                                             std::uint8_t gimbal_component, bool has_video = false);
[[nodiscard]] msg::CameraTrackingImageStatus make_tracking_image_status(const LoopSnapshot& s);
[[nodiscard]] msg::SkytrackTrackerStatus make_tracker_status(const LoopSnapshot& s);
[[nodiscard]] msg::Statustext make_statustext(const StatusEvent& e);

}  // namespace skytrack::payload
