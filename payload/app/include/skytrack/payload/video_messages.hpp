#pragma once
// How the payload announces its live video (camera protocol, mavlink.io services/camera "Video Streaming"):
// CAMERA_INFORMATION carries CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM; VIDEO_STREAM_INFORMATION (stream 1 of 1) says
// where to find it — for RTP/UDP the port the ground station listens on (the spec's form, which
// QGroundControl turns into udp://0.0.0.0:PORT), for RTSP the URL; VIDEO_STREAM_STATUS what it runs at.
// Both on MAV_CMD_REQUEST_MESSAGE (param2 = stream id: 0 all, 1 ours). Pure.
#include <cstdint>
#include <string>

#include <skytrack/protocol/messages.hpp>
#include <skytrack/video/config.hpp>

namespace skytrack::payload {

struct VideoAnnouncement {
  bool enabled = false;
  video::Transport transport = video::Transport::udp;
  std::string uri;                // what a viewer opens (udp://HOST:PORT or rtsp://HOST:PORT/PATH)
  int udp_port = 0;
  int width_px = 0;
  int height_px = 0;
  double fps = 0.0;
  int bitrate_kbps = 0;
  double hfov_deg = 0.0;
};
// The announcement for a configuration; `camera_width/height` when the stream keeps the camera's size.
// `rtsp_host` replaces a wildcard listening address (0.0.0.0) in the RTSP URL with one a viewer can reach.
[[nodiscard]] VideoAnnouncement announce(const video::VideoConfig& config, int camera_width_px, int camera_height_px,
                                         double hfov_deg, const std::string& rtsp_host);

inline constexpr std::uint8_t kVideoStreamId = 1;
[[nodiscard]] protocol::msg::VideoStreamInformation make_video_stream_information(const VideoAnnouncement& a);
[[nodiscard]] protocol::msg::VideoStreamStatus make_video_stream_status(const VideoAnnouncement& a);
// REQUEST_MESSAGE param2 for the video messages: 0 (all) or our stream id.
[[nodiscard]] bool names_our_stream(float param2);

}  // namespace skytrack::payload
