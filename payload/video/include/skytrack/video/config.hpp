#pragma once
// The live video stream's settings (config key `video:` of payload.yaml). Validated here, named by field.
#include <string>
#include <string_view>
#include <vector>

#include <skytrack/shared/enum_names.hpp>
#include <skytrack/shared/validation.hpp>

namespace skytrack::video {

enum class Transport : unsigned char {
  udp,   // RTP/H.264 to one address (QGroundControl: Video Source "UDP h.264 Video Stream", its port)
  rtsp,  // an RTSP server the viewers connect to (QGroundControl: "RTSP Video Stream", the URL)
};
inline constexpr EnumNames<Transport, 2> kTransportNames{{{"udp", Transport::udp}, {"rtsp", Transport::rtsp}}};
[[nodiscard]] std::string_view to_string(Transport t);

struct VideoConfig {
  bool enabled = false;
  Transport transport = Transport::udp;
  std::string udp_host = "127.0.0.1";   // where the RTP datagrams go (the ground station)
  int udp_port = 5600;                  // QGroundControl's default UDP video port
  std::string rtsp_address = "0.0.0.0"; // where the RTSP server listens
  int rtsp_port = 8554;
  std::string rtsp_path = "/skytrack";
  int rtsp_max_clients = 4;             // sessions beyond this are refused
  int width_px = 0;                     // 0 = the camera's; else scaled to this (even numbers)
  int height_px = 0;
  double fps = 15.0;                    // frames offered faster than this are skipped
  int bitrate_kbps = 1500;
  double keyframe_interval_s = 1.0;     // a viewer that joins late waits at most this for a picture
  bool burn_in = true;                  // draw the track box and search window into the picture

  // Every bad field by its key in the video section ("fps", "width"); empty = valid.
  [[nodiscard]] FieldErrors validate() const;
  // Where a viewer finds the stream: udp://HOST:PORT or rtsp://ADDRESS:PORT/PATH.
  [[nodiscard]] std::string uri() const;
};

}  // namespace skytrack::video
