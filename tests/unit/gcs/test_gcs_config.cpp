#include <gtest/gtest.h>

#include "skytrack/gcs/client/config.hpp"
#include "skytrack/test/paths.hpp"

namespace skytrack::gcs {
namespace {

std::string text_of(const config::ConfigErrors& e) { return config::to_string(e); }

TEST(GcsConfig, TheRepositoryFileLoadsWithTheDocumentedDefaults) {
  auto c = load_gcs_config(skytrack::test::source_dir() / "config" / "gcs.yaml");
  ASSERT_TRUE(c.has_value()) << text_of(c.error());
  EXPECT_EQ(c->identity.system_id, 255);
  EXPECT_EQ(c->identity.camera_component, 100);
  EXPECT_EQ(c->identity.gimbal_component, 154);
  EXPECT_EQ(c->links.downlink, "udpin:0.0.0.0:14550");
  EXPECT_EQ(c->links.uplink, "udp:127.0.0.1:14555");
  EXPECT_DOUBLE_EQ(c->joystick.pitch.expo, 0.2);
  EXPECT_TRUE(c->joystick.pitch.inverted);
  EXPECT_EQ(c->joystick.buttons.at(2), ButtonAction::centre);
}

TEST(GcsConfig, ErrorsNameTheLineAndField) {
  auto c = parse_gcs_config("links:\n  uplink: \"udp:nowhere\"\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("(text):2: links.uplink: endpoint 'udp:nowhere'"), std::string::npos) << text_of(c.error());
  c = parse_gcs_config("joystick:\n  pitch: {axis: 1, deadband: 2}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("(text):2: joystick.pitch.deadband: 2 not in [0, 0.9]"), std::string::npos) << text_of(c.error());
  c = parse_gcs_config("identity:\n  system_id: 300\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("(text):2: identity.system_id: value 300 out of range [0, 255]"), std::string::npos)
      << text_of(c.error());
  c = parse_gcs_config("linkz: {}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("(text):1: linkz: unknown key"), std::string::npos) << text_of(c.error());
  c = parse_gcs_config("joystick:\n  buttons: {0: fire}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("(text):2: joystick.buttons.0: unknown action 'fire'"), std::string::npos) << text_of(c.error());
  c = parse_gcs_config("commands: {ack_timeout_ms: soon}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("(text):1: commands.ack_timeout_ms: expected an integer, got 'soon'"), std::string::npos)
      << text_of(c.error());
}

TEST(GcsConfig, DownlinkSigningPolicyAndConsoleGraphicsAreRead) {
  auto c = parse_gcs_config("", ".");
  ASSERT_TRUE(c.has_value()) << text_of(c.error());
  EXPECT_TRUE(c->signing.downlink_require_signed);
  EXPECT_EQ(c->console.graphics, ConsoleGraphics::auto_detect);
  c = parse_gcs_config("signing: {downlink_require_signed: false}\nconsole: {graphics: sixel}\n", ".");
  ASSERT_TRUE(c.has_value()) << text_of(c.error());
  EXPECT_FALSE(c->signing.downlink_require_signed);
  EXPECT_EQ(c->console.graphics, ConsoleGraphics::sixel);
  c = parse_gcs_config("console:\n  graphics: kitty\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("(text):2: console.graphics: unknown mode 'kitty' (auto, symbols, sixel)"), std::string::npos)
      << text_of(c.error());
  c = parse_gcs_config("signing: {downlink_require_signed: maybe}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("(text):1: signing.downlink_require_signed: expected true or false, got 'maybe'"),
            std::string::npos)
      << text_of(c.error());
}

TEST(GcsConfig, KeyFileIsRelativeToTheConfigFile) {
  auto c = parse_gcs_config("signing: {key_file: k.key}\n", "/etc/skytrack");
  ASSERT_TRUE(c.has_value()) << text_of(c.error());
  EXPECT_EQ(c->signing.key_file, "/etc/skytrack/k.key");
}

TEST(GcsConfig, VideoSourceIsReadAndBadOnesAreNamed) {
  auto c = parse_gcs_config("", ".");
  ASSERT_TRUE(c.has_value()) << text_of(c.error());
  EXPECT_EQ(c->video.source.kind, VideoSourceKind::automatic);
  c = parse_gcs_config("video: {source: udp:5600, stale_ms: 500}\n", ".");
  ASSERT_TRUE(c.has_value()) << text_of(c.error());
  EXPECT_EQ(c->video.source, (VideoSource{VideoSourceKind::udp, 5600, {}}));
  EXPECT_EQ(c->video.stale_ms, 500);
  c = parse_gcs_config("video: {source: \"rtsp://10.0.0.2:8554/skytrack\"}\n", ".");
  ASSERT_TRUE(c.has_value()) << text_of(c.error());
  EXPECT_EQ(c->video.source.rtsp_url, "rtsp://10.0.0.2:8554/skytrack");
  for (const char* bad : {"udp:0", "udp:5600x", "rtsp://a b", "http://x", "sampled"}) {
    c = parse_gcs_config("\nvideo:\n  source: \"" + std::string{bad} + "\"\n", ".");
    ASSERT_FALSE(c.has_value()) << bad;
    EXPECT_NE(text_of(c.error()).find("(text):3: video.source: video source '" + std::string{bad} + "'"),
              std::string::npos)
        << text_of(c.error());
  }
  c = parse_gcs_config("video: {stale_ms: 10}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("video.stale_ms: not in [200, 60000]"), std::string::npos) << text_of(c.error());
  c = parse_gcs_config("video: {listen_address: \"any\"}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("video.listen_address"), std::string::npos) << text_of(c.error());
  c = parse_gcs_config("video: {accept_from: \"payload.local\"}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("video.accept_from"), std::string::npos) << text_of(c.error());
  c = parse_gcs_config("video: {max_width_px: 100000}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("video.max_width_px"), std::string::npos) << text_of(c.error());
  c = parse_gcs_config("video: {sorce: off}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(text_of(c.error()).find("video.sorce: unknown key"), std::string::npos) << text_of(c.error());
}

}  // namespace
}  // namespace skytrack::gcs
