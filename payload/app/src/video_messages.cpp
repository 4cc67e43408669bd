#include <skytrack/payload/video_messages.hpp>

#include <algorithm>
#include <cmath>

#include <skytrack/protocol/wire.hpp>

namespace skytrack::payload {
namespace {

std::uint16_t u16(double v) { return static_cast<std::uint16_t>(std::clamp(std::lround(v), 0L, 65535L)); }

std::uint16_t running_flags(const VideoAnnouncement& a) {
  return a.enabled ? static_cast<std::uint16_t>(protocol::VideoStreamStatusFlags::RUNNING) : 0;
}

// The fields VIDEO_STREAM_STATUS shares with VIDEO_STREAM_INFORMATION: both describe the stream as it runs.
template <class Message>
void set_stream_state(Message& m, const VideoAnnouncement& a) {
  m.stream_id = kVideoStreamId;
  m.flags = running_flags(a);
  m.framerate = static_cast<float>(a.fps);
  m.resolution_h = u16(a.width_px);
  m.resolution_v = u16(a.height_px);
  m.bitrate = static_cast<std::uint32_t>(std::max(0, a.bitrate_kbps)) * 1000U;
  m.rotation = 0;
  m.hfov = u16(a.hfov_deg);
  m.camera_device_id = 0;  // a MAVLink camera with its own component id
}

}  // namespace

VideoAnnouncement announce(const video::VideoConfig& c, int camera_width_px, int camera_height_px, double hfov_deg,
                           const std::string& rtsp_host) {
  VideoAnnouncement a;
  a.enabled = c.enabled;
  a.transport = c.transport;
  a.udp_port = c.udp_port;
  a.width_px = c.width_px > 0 ? c.width_px : (camera_width_px & ~1);
  a.height_px = c.height_px > 0 ? c.height_px : (camera_height_px & ~1);
  a.fps = c.fps;
  a.bitrate_kbps = c.bitrate_kbps;
  a.hfov_deg = hfov_deg;
  a.uri = c.uri();
  if (c.transport == video::Transport::rtsp && c.rtsp_address == "0.0.0.0" && !rtsp_host.empty()) {
    a.uri = "rtsp://" + rtsp_host + ":" + std::to_string(c.rtsp_port) + c.rtsp_path;
  }
  return a;
}

protocol::msg::VideoStreamInformation make_video_stream_information(const VideoAnnouncement& a) {
  protocol::msg::VideoStreamInformation m;
  set_stream_state(m, a);
  m.count = 1;
  m.type = static_cast<std::uint8_t>(a.transport == video::Transport::udp ? protocol::VideoStreamType::RTPUDP
                                                                          : protocol::VideoStreamType::RTSP);
  protocol::wire::set_text(m.name, "skytrack live");
  // RTP/UDP: the port the ground station listens on (the spec's form); RTSP: the URL it connects to.
  protocol::wire::set_text(m.uri, a.transport == video::Transport::udp ? std::to_string(a.udp_port) : a.uri);
  m.encoding = static_cast<std::uint8_t>(protocol::VideoStreamEncoding::H264);
  return m;
}

protocol::msg::VideoStreamStatus make_video_stream_status(const VideoAnnouncement& a) {
  protocol::msg::VideoStreamStatus m;
  set_stream_state(m, a);
  return m;
}

bool names_our_stream(float p) { return std::isnan(p) || p == 0.0F || p == static_cast<float>(kVideoStreamId); }

}  // namespace skytrack::payload
