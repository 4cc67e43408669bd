#include <skytrack/video/config.hpp>

#include <arpa/inet.h>

namespace skytrack::video {
namespace {

bool ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

}  // namespace

std::string_view to_string(Transport t) { return name_of(kTransportNames, t); }

FieldErrors VideoConfig::validate() const {
  FieldErrors p;
  if (!ipv4(udp_host)) p.push_back({"udp_host", "must be an IPv4 address (got \"" + udp_host + "\")"});
  check_range(p, "udp_port", udp_port, 1, 65535);
  if (!ipv4(rtsp_address)) {
    p.push_back({"rtsp_address", "must be an IPv4 address (got \"" + rtsp_address + "\")"});
  }
  check_range(p, "rtsp_port", rtsp_port, 1, 65535);
  if (rtsp_path.size() < 2 || rtsp_path[0] != '/' ||
      rtsp_path.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789/_-.") !=
          std::string::npos) {
    p.push_back({"rtsp_path", "must start with / and hold only letters, digits, / _ - . (got \"" + rtsp_path +
                                        "\")"});
  }
  check_range(p, "rtsp_max_clients", rtsp_max_clients, 1, 64);
  for (const auto& [field, v] : {std::pair{"width", width_px}, std::pair{"height", height_px}}) {
    if (v == 0) continue;
    check_range(p, field, v, 16, 4096);
    if (v % 2 != 0) p.push_back({field, "must be even (H.264 4:2:0 chroma), got " + std::to_string(v)});
  }
  if ((width_px == 0) != (height_px == 0)) {
    p.push_back({"height", "give both width and height, or neither (the camera's size)"});
  }
  check_range(p, "fps", fps, 1, 60);
  check_range(p, "bitrate_kbps", bitrate_kbps, 100, 50000);
  check_range(p, "keyframe_interval_s", keyframe_interval_s, 0.1, 10);
  return p;
}

std::string VideoConfig::uri() const {
  if (transport == Transport::udp) return "udp://" + udp_host + ":" + std::to_string(udp_port);
  return "rtsp://" + rtsp_address + ":" + std::to_string(rtsp_port) + rtsp_path;
}

}  // namespace skytrack::video
