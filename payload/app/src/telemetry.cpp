#include <skytrack/payload/telemetry.hpp>

#include <algorithm>
#include <cmath>

#include <skytrack/protocol/wire.hpp>

namespace skytrack::payload {
namespace {

template <class E>
constexpr auto bits(E e) {
  return static_cast<std::underlying_type_t<E>>(e);
}

float clamp01(double v) { return std::isfinite(v) ? static_cast<float>(std::clamp(v, 0.0, 1.0)) : std::nanf(""); }
std::uint16_t u16(double v) { return static_cast<std::uint16_t>(std::clamp(v, 0.0, 65535.0)); }

template <std::size_t N>
void set_bytes(std::array<std::uint8_t, N>& field, std::string_view text) {
  field.fill(0);
  std::copy_n(text.begin(), std::min(N, text.size()), field.begin());
}

std::uint8_t tracker_state(const LoopSnapshot& s) {
  using St = protocol::SkytrackTrackerState;
  switch (s.phase) {
    case TrackPhase::idle: return bits(St::IDLE);
    case TrackPhase::acquiring: return bits(St::ACQUIRING);
    case TrackPhase::tracking: return bits(St::TRACKING);
    case TrackPhase::coasting: return bits(St::COASTING);
    case TrackPhase::lost: return bits(St::LOST);
  }
  return bits(St::IDLE);
}

// What GIMBAL_MANAGER_INFORMATION and GIMBAL_DEVICE_INFORMATION both say of our pan-tilt gimbal: its time,
// which device it is, its two axes (no roll) and their ranges. `F` is the message's own capability enum.
template <class F, class Message>
void set_gimbal_information(Message& m, const gimbal::Capabilities& caps, std::uint32_t time_boot_ms,
                            std::uint8_t device_id) {
  m.time_boot_ms = time_boot_ms;
  m.gimbal_device_id = device_id;
  m.cap_flags = bits(F::HAS_PITCH_AXIS) | bits(F::HAS_YAW_AXIS) | bits(F::HAS_PITCH_LOCK) | bits(F::HAS_YAW_LOCK);
  m.roll_min = 0.0F;
  m.roll_max = 0.0F;
  m.pitch_min = static_cast<float>(caps.limit(gimbal::Axis::tilt).min_rad);
  m.pitch_max = static_cast<float>(caps.limit(gimbal::Axis::tilt).max_rad);
  m.yaw_min = static_cast<float>(caps.limit(gimbal::Axis::pan).min_rad);
  m.yaw_max = static_cast<float>(caps.limit(gimbal::Axis::pan).max_rad);
}

}  // namespace

msg::Heartbeat make_heartbeat(Component c, bool healthy) {
  msg::Heartbeat h;
  h.type = bits(c == Component::camera ? protocol::MavType::CAMERA : protocol::MavType::GIMBAL);
  h.autopilot = bits(protocol::MavAutopilot::INVALID);
  h.base_mode = 0;
  h.custom_mode = 0;
  h.system_status = bits(healthy ? protocol::MavState::ACTIVE : protocol::MavState::CRITICAL);
  h.mavlink_version = 3;
  return h;
}

std::array<float, 4> pan_tilt_quaternion(double pan_rad, double tilt_rad) {
  // q = q_z(yaw) * q_y(pitch): yaw about the vertical, then pitch about the new y axis.
  const double cy = std::cos(pan_rad / 2), sy = std::sin(pan_rad / 2);
  const double cp = std::cos(tilt_rad / 2), sp = std::sin(tilt_rad / 2);
  return {static_cast<float>(cy * cp), static_cast<float>(-sy * sp), static_cast<float>(cy * sp),
          static_cast<float>(sy * cp)};
}

msg::GimbalDeviceAttitudeStatus make_attitude_status(const LoopSnapshot& s, std::uint32_t time_boot_ms,
                                                     std::uint8_t device_id) {
  msg::GimbalDeviceAttitudeStatus m;
  m.time_boot_ms = time_boot_ms;
  m.q = pan_tilt_quaternion(s.attitude.pan_rad, s.attitude.tilt_rad);
  m.angular_velocity_x = 0.0F;
  m.angular_velocity_y = static_cast<float>(s.attitude.tilt_rate_rads);
  m.angular_velocity_z = static_cast<float>(s.attitude.pan_rate_rads);
  m.flags = bits(protocol::GimbalDeviceFlags::YAW_IN_VEHICLE_FRAME);
  std::uint32_t failures = 0;
  if (!s.health.usable()) failures |= bits(protocol::GimbalDeviceErrorFlags::COMMS_ERROR);
  if (!s.attitude.valid) failures |= bits(protocol::GimbalDeviceErrorFlags::ENCODER_ERROR);
  m.failure_flags = failures;
  m.delta_yaw = std::nanf("");
  m.delta_yaw_velocity = std::nanf("");
  m.gimbal_device_id = device_id;
  return m;
}

msg::GimbalManagerStatus make_manager_status(std::uint32_t time_boot_ms, std::uint8_t device_id,
                                             const ControlHolders& control) {
  msg::GimbalManagerStatus m;
  m.time_boot_ms = time_boot_ms;
  m.flags = bits(protocol::GimbalManagerFlags::YAW_IN_VEHICLE_FRAME);
  m.gimbal_device_id = device_id;
  m.primary_control_sysid = control.primary_system;
  m.primary_control_compid = control.primary_component;
  m.secondary_control_sysid = control.secondary_system;
  m.secondary_control_compid = control.secondary_component;
  return m;
}

msg::GimbalManagerInformation make_manager_information(const gimbal::Capabilities& caps, std::uint32_t time_boot_ms,
                                                       std::uint8_t device_id) {
  msg::GimbalManagerInformation m;
  set_gimbal_information<protocol::GimbalManagerCapFlags>(m, caps, time_boot_ms, device_id);
  return m;
}

msg::GimbalDeviceInformation make_device_information(const gimbal::Capabilities& caps, std::uint32_t time_boot_ms,
                                                     std::uint8_t device_id) {
  msg::GimbalDeviceInformation m;
  set_gimbal_information<protocol::GimbalDeviceCapFlags>(m, caps, time_boot_ms, device_id);
  protocol::wire::set_text(m.vendor_name, "skytrack");
  protocol::wire::set_text(m.model_name, caps.backend);
  protocol::wire::set_text(m.custom_name, "pan-tilt");
  m.cap_flags2 = m.cap_flags;
  return m;
}

msg::CameraInformation make_camera_information(const LoopSnapshot& s, std::uint32_t time_boot_ms,
                                               std::uint8_t gimbal_component, bool has_video) {
  using F = protocol::CameraCapFlags;
  msg::CameraInformation m;
  m.time_boot_ms = time_boot_ms;
  set_bytes(m.vendor_name, "skytrack");
  set_bytes(m.model_name, "on-board tracker");
  m.flags = bits(F::CAPTURE_VIDEO) | bits(F::HAS_TRACKING_POINT) | bits(F::HAS_TRACKING_RECTANGLE) |
            (has_video ? bits(F::HAS_VIDEO_STREAM) : 0U);
  m.resolution_h = u16(s.width);
  m.resolution_v = u16(s.height);
  m.focal_length = std::nanf("");
  m.sensor_size_h = std::nanf("");
  m.sensor_size_v = std::nanf("");
  m.gimbal_device_id = gimbal_component;
  return m;
}

msg::CameraTrackingImageStatus make_tracking_image_status(const LoopSnapshot& s) {
  using St = protocol::CameraTrackingStatusFlags;
  msg::CameraTrackingImageStatus m;
  const bool active = s.phase == TrackPhase::tracking || s.phase == TrackPhase::coasting;
  if (s.phase == TrackPhase::idle) {
    m.tracking_status = bits(St::IDLE);
  } else if (s.phase == TrackPhase::coasting) {
    m.tracking_status = bits(St::ACTIVE) | bits(St::COASTING);
  } else if (s.phase == TrackPhase::tracking) {
    m.tracking_status = bits(St::ACTIVE);
  } else {
    m.tracking_status = bits(St::ERROR);  // acquiring or lost: a target is set but not seen
  }
  m.tracking_mode = bits(s.phase == TrackPhase::idle ? protocol::CameraTrackingMode::NONE
                                                     : protocol::CameraTrackingMode::RECTANGLE);
  m.target_data = bits(protocol::CameraTrackingTargetData::IN_STATUS);
  const double w = s.width > 0 ? s.width : 1;
  const double h = s.height > 0 ? s.height : 1;
  if (active && std::isfinite(s.position.x)) {
    m.point_x = clamp01(s.position.x / w);
    m.point_y = clamp01(s.position.y / h);
    m.radius = clamp01(std::max(s.box.width, s.box.height) / 2.0 / w);
    m.rec_top_x = clamp01(s.box.x / w);
    m.rec_top_y = clamp01(s.box.y / h);
    m.rec_bottom_x = clamp01((s.box.x + s.box.width) / w);
    m.rec_bottom_y = clamp01((s.box.y + s.box.height) / h);
  } else {
    m.point_x = m.point_y = m.radius = std::nanf("");
    m.rec_top_x = m.rec_top_y = m.rec_bottom_x = m.rec_bottom_y = std::nanf("");
  }
  return m;
}

msg::SkytrackTrackerStatus make_tracker_status(const LoopSnapshot& s) {
  msg::SkytrackTrackerStatus m;
  m.time_usec = s.have_frame ? to_unix_us(s.capture_wall) : 0;
  m.frame_id = static_cast<std::uint32_t>(s.frame_id);
  m.state = tracker_state(s);
  const bool known = s.phase != TrackPhase::idle && std::isfinite(s.position.x);
  m.x = known ? static_cast<float>(s.position.x) : std::nanf("");
  m.y = known ? static_cast<float>(s.position.y) : std::nanf("");
  m.box_width = static_cast<float>(s.box.width);
  m.box_height = static_cast<float>(s.box.height);
  m.score = static_cast<float>(s.score);
  m.rotation_deg = static_cast<float>(s.rotation_deg);
  m.scale = static_cast<float>(s.scale);
  m.window_x = u16(s.window.x);
  m.window_y = u16(s.window.y);
  m.window_width = u16(s.window.width);
  m.window_height = u16(s.window.height);
  m.velocity_x = static_cast<float>(s.vx_pxs);
  m.velocity_y = static_cast<float>(s.vy_pxs);
  m.sigma_x = static_cast<float>(s.sigma_x_px);
  m.sigma_y = static_cast<float>(s.sigma_y_px);
  m.frame_width = u16(s.width);
  m.frame_height = u16(s.height);
  m.process_ms = static_cast<float>(s.process_ms);
  m.fps = static_cast<float>(s.fps);
  m.latency_ms = static_cast<float>(s.latency_ms);
  using Mode = protocol::SkytrackMode;
  switch (s.control) {
    case ControlSource::manual: m.mode = bits(Mode::MANUAL); break;
    case ControlSource::tracker:
      m.mode = bits(s.source == TemplateSource::stored ? Mode::AUTONOMOUS : Mode::OPERATOR);
      break;
    case ControlSource::hold: m.mode = bits(Mode::IDLE); break;
  }
  using Src = protocol::SkytrackTemplateSource;
  m.template_source = bits(Src::NONE);
  if (s.source) {
    switch (*s.source) {
      case TemplateSource::stored: m.template_source = bits(Src::STORED); break;
      case TemplateSource::selection: m.template_source = bits(Src::SELECTION); break;
      case TemplateSource::upload: m.template_source = bits(Src::UPLOAD); break;
      case TemplateSource::track_command: m.template_source = bits(Src::COMMAND); break;
    }
  }
  return m;
}

msg::Statustext make_statustext(const StatusEvent& e) {
  msg::Statustext m;
  m.severity = static_cast<std::uint8_t>(e.severity);
  protocol::wire::set_text(m.text, e.text);
  m.id = 0;
  m.chunk_seq = 0;
  return m;
}

}  // namespace skytrack::payload
