// What the payload reports: the streams the MessageScheduler makes due (on the downlink), messages asked
// for with REQUEST_MESSAGE (on the link of the request), the slow uplink's own status, the link counters
// (SKYTRACK_LINK_STATS, from the link's counters through LinkStatsSource), and sampled frames in chunks.
#include <skytrack/payload/station.hpp>

#include <skytrack/transfer/frame_transfer.hpp>

namespace skytrack::payload {

namespace msg = protocol::msg;

void PayloadStation::send_requested(std::uint32_t message_id, const ReplyTo& to) {
  const auto snap = frames_.snapshot();
  const auto role = settings_.gimbal_role;
  const auto device_id = device_id_in_device_messages(role);
  const auto manager_device_id = device_id_in_manager_messages(role, settings_.identity.gimbal_component);
  const auto now_ms = time_boot_ms();
  switch (message_id) {
    case msg::CameraInformation::ID:
      send(to.link, Component::camera,
           make_camera_information(snap, now_ms, settings_.identity.gimbal_component, settings_.video.enabled));
      break;
    case msg::GimbalManagerInformation::ID:
      send(to.link, Component::gimbal, make_manager_information(caps_, now_ms, manager_device_id));
      break;
    case msg::GimbalDeviceInformation::ID:
      send(to.link, Component::gimbal, make_device_information(caps_, now_ms, device_id));
      break;
    case msg::VideoStreamInformation::ID:
      send(to.link, Component::camera, make_video_stream_information(settings_.video));
      break;
    case msg::VideoStreamStatus::ID: send(to.link, Component::camera, make_video_stream_status(settings_.video)); break;
    case msg::Heartbeat::ID:
      send(to.link, Component::camera, make_heartbeat(Component::camera, snap.camera_ok));
      send(to.link, Component::gimbal, make_heartbeat(Component::gimbal, snap.health.usable()));
      break;
    case msg::GimbalDeviceAttitudeStatus::ID:
      send(to.link, Component::gimbal, make_attitude_status(snap, now_ms, device_id));
      break;
    case msg::GimbalManagerStatus::ID: {
      const auto p = arbiter_.primary();
      const auto s = arbiter_.secondary();
      send(to.link, Component::gimbal,
           make_manager_status(now_ms, manager_device_id, {p.system, p.component, s.system, s.component}));
      break;
    }
    case msg::CameraTrackingImageStatus::ID: send(to.link, Component::camera, make_tracking_image_status(snap)); break;
    case msg::SkytrackTrackerStatus::ID: send(to.link, Component::camera, make_tracker_status(snap)); break;
    default: break;  // frames and link stats only as streams
  }
}

void PayloadStation::send_stream(std::uint32_t message_id) {
  if (message_id == msg::SkytrackFrameChunk::ID) return;  // the frame loop samples frames itself
  if (message_id == msg::SkytrackLinkStats::ID) {
    send_link_stats();
    return;
  }
  send_requested(message_id, ReplyTo{LinkId::downlink, 0, 0});
}

void PayloadStation::send_link_stats() {
  if (!link_stats_) return;
  for (LinkId l : {LinkId::uplink, LinkId::downlink}) {
    auto m = link_stats_(l);
    m.time_boot_ms = time_boot_ms();
    m.link = static_cast<std::uint8_t>(l == LinkId::uplink ? protocol::SkytrackLinkId::UPLINK
                                                           : protocol::SkytrackLinkId::DOWNLINK);
    send(LinkId::downlink, Component::camera, m);
  }
}

void PayloadStation::uplink_status() {
  const auto snap = frames_.snapshot();
  send(LinkId::uplink, Component::camera, make_heartbeat(Component::camera, snap.camera_ok), link::Priority::setpoint);
  send(LinkId::uplink, Component::gimbal, make_heartbeat(Component::gimbal, snap.health.usable()),
       link::Priority::setpoint);
  if (settings_.uplink_status_hz > 0) {
    send(LinkId::uplink, Component::camera, make_tracking_image_status(snap), link::Priority::bulk);
  }
}

void PayloadStation::send_sampled_frame(const SampledFrame& e) {
  const transfer::FrameHeader h{e.frame_id, e.capture_time_usec, static_cast<std::uint16_t>(e.width),
                                static_cast<std::uint16_t>(e.height)};
  for (const auto& chunk : transfer::chunk_frame(h, e.jpeg)) send(LinkId::downlink, Component::camera, chunk);
}

}  // namespace skytrack::payload
