#include <skytrack/video/config.hpp>

#include <arpa/inet.h>

#include <cstdio>

namespace skytrack::video {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

bool ipv4(const std::string& s) {
  in_addr a{};
  return inet_pton(AF_INET, s.c_str(), &a) == 1;
}

}  // namespace

std::string_view to_string(Transport t) { return t == Transport::udp ? "udp" : "rtsp"; }

FieldErrors VideoConfig::validate() const {
  FieldErrors p;
  const auto range = [&p](const char* field, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      p.push_back({field, "must be between " + num(lo) + " and " + num(hi) + " (got " + num(v) + ")"});
    }
  };
  if (!ipv4(udp_host)) p.push_back({"udp_host", "must be an IPv4 address (got \"" + udp_host + "\")"});
  range("udp_port", udp_port, 1, 65535);
  if (!ipv4(rtsp_address)) {
    p.push_back({"rtsp_address", "must be an IPv4 address (got \"" + rtsp_address + "\")"});
  }
  range("rtsp_port", rtsp_port, 1, 65535);
  if (rtsp_path.size() < 2 || rtsp_path[0] != '/' ||
      rtsp_path.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789/_-.") !=
          std::string::npos) {
    p.push_back({"rtsp_path", "must start with / and hold only letters, digits, / _ - . (got \"" + rtsp_path +
                                        "\")"});
  }
  range("rtsp_max_clients", rtsp_max_clients, 1, 64);
  for (const auto& [field, v] : {std::pair{"width", width_px}, std::pair{"height", height_px}}) {
    if (v == 0) continue;
    range(field, v, 16, 4096);
    if (v % 2 != 0) p.push_back({field, "must be even (H.264 4:2:0 chroma), got " + std::to_string(v)});
  }
  if ((width_px == 0) != (height_px == 0)) {
    p.push_back({"height", "give both width and height, or neither (the camera's size)"});
  }
  range("fps", fps, 1, 60);
  range("bitrate_kbps", bitrate_kbps, 100, 50000);
  range("keyframe_interval_s", keyframe_interval_s, 0.1, 10);
  return p;
}

std::string VideoConfig::uri() const {
  if (transport == Transport::udp) return "udp://" + udp_host + ":" + std::to_string(udp_port);
  return "rtsp://" + rtsp_address + ":" + std::to_string(rtsp_port) + rtsp_path;
}

}  // namespace skytrack::video
