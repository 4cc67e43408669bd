// video::VideoConfig::validate(): each bad field named (by its key in the video section), the defaults valid.
#include <gtest/gtest.h>

#include <skytrack/video/config.hpp>

namespace skytrack::video {
namespace {

bool names(const VideoConfig& c, const std::string& field) {
  for (const auto& p : c.validate()) {
    if (p.field == field) return true;
  }
  return false;
}

TEST(VideoConfig, DefaultsAreValid) { EXPECT_TRUE(VideoConfig{}.validate().empty()); }

TEST(VideoConfig, EachBadFieldIsNamed) {
  // The defaults with `change` made.
  const auto bad = [](auto change) {
    VideoConfig c;
    change(c);
    return c;
  };
  EXPECT_TRUE(names(bad([](VideoConfig& c) { c.udp_host = "ground.local"; }), "udp_host"));
  EXPECT_TRUE(names(bad([](VideoConfig& c) { c.udp_port = 0; }), "udp_port"));
  EXPECT_TRUE(names(bad([](VideoConfig& c) { c.rtsp_path = "skytrack"; }), "rtsp_path"));
  EXPECT_TRUE(names(bad([](VideoConfig& c) { c.rtsp_path = "/a b"; }), "rtsp_path"));
  EXPECT_TRUE(names(bad([](VideoConfig& c) { c.width_px = 641; c.height_px = 480; }), "width"));
  EXPECT_TRUE(names(bad([](VideoConfig& c) { c.width_px = 640; }), "height"));
  EXPECT_TRUE(names(bad([](VideoConfig& c) { c.fps = 0; }), "fps"));
  EXPECT_TRUE(names(bad([](VideoConfig& c) { c.bitrate_kbps = 10; }), "bitrate_kbps"));
  EXPECT_TRUE(names(bad([](VideoConfig& c) { c.rtsp_max_clients = 0; }), "rtsp_max_clients"));
}

TEST(VideoConfig, UriSaysWhereViewersLook) {
  VideoConfig c;
  c.udp_host = "10.0.0.2";
  c.udp_port = 5601;
  EXPECT_EQ(c.uri(), "udp://10.0.0.2:5601");
  c.transport = Transport::rtsp;
  c.rtsp_address = "192.168.1.5";
  EXPECT_EQ(c.uri(), "rtsp://192.168.1.5:8554/skytrack");
}

}  // namespace
}  // namespace skytrack::video
