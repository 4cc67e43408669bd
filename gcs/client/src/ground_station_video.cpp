// What the ground station learns about the payload's camera and live stream: CAMERA_INFORMATION (discovery,
// the camera's size that selections are scaled to) and VIDEO_STREAM_INFORMATION, asked for once the camera
// says it has a stream (camera protocol, mavlink.io services/camera "Video Streaming").
#include <fmt/format.h>

#include "ground_station_detail.hpp"
#include "skytrack/gcs/client/ground_station.hpp"

namespace skytrack::gcs {

namespace msg = protocol::msg;

namespace {
constexpr int kVideoRequestTries = 20;  // then the sampled frames are all there is (said once)

bool has_video_stream(std::uint32_t camera_flags) {
  return (camera_flags & static_cast<std::uint32_t>(protocol::CameraCapFlags::HAS_VIDEO_STREAM)) != 0;
}
}  // namespace

void GroundStation::handle(const msg::CameraInformation& m) {
  if (!view_.camera_information) {
    event(fmt::format("payload discovered (CAMERA_INFORMATION: {}x{}{})", m.resolution_h, m.resolution_v,
                      has_video_stream(m.flags) ? ", live video" : ""));
  }
  view_.camera_information = true;
  view_.camera_flags = m.flags;
  view_.camera_width_px = m.resolution_h;
  view_.camera_height_px = m.resolution_v;
}

void GroundStation::handle(const msg::VideoStreamInformation& m, std::uint8_t compid) {
  if (compid != config_.identity.camera_component) return;
  AnnouncedStream a;
  a.type = m.type;
  a.encoding = m.encoding;
  a.running = (m.flags & static_cast<std::uint16_t>(protocol::VideoStreamStatusFlags::RUNNING)) != 0;
  a.uri = std::string{protocol::wire::text(m.uri)};
  a.width_px = m.resolution_h;
  a.height_px = m.resolution_v;
  a.fps = m.framerate;
  uplink_heard();
  if (view_.video == a) return;
  view_.video = a;
  const auto type = detail::short_name(protocol::to_string(static_cast<protocol::VideoStreamType>(a.type)),
                                       "VIDEO_STREAM_TYPE_");
  event(fmt::format("payload announces live video: {} \"{}\" {}x{} at {:.1f} fps{}", type, a.uri, a.width_px,
                    a.height_px, a.fps, a.running ? "" : " (not running)"));
}

void GroundStation::request_video_stream(MonoTime now) {
  if (config_.video.source.kind != VideoSourceKind::automatic || !view_.camera_information ||
      !has_video_stream(view_.camera_flags) || view_.video || video_requests_ > kVideoRequestTries) {
    return;
  }
  if (now - last_video_request_ < std::chrono::milliseconds{config_.discovery_interval_ms}) return;
  last_video_request_ = now;
  if (++video_requests_ > kVideoRequestTries) {
    event(fmt::format("no VIDEO_STREAM_INFORMATION after {} requests: sampled frames only", kVideoRequestTries));
    return;
  }
  msg::CommandLong c;
  c.target_system = config_.identity.payload_system;
  c.target_component = config_.identity.camera_component;
  c.command = static_cast<std::uint16_t>(protocol::MavCmd::REQUEST_MESSAGE);
  c.param1 = static_cast<float>(msg::VideoStreamInformation::ID);
  c.param2 = 0;  // every stream (the payload has one)
  send(c, UplinkClass::rest);
}

}  // namespace skytrack::gcs
