#include <gtest/gtest.h>

#include "skytrack/gcs/client/config.hpp"
#include "skytrack/test/config_errors.hpp"
#include "skytrack/test/paths.hpp"

namespace skytrack::gcs {
namespace {

std::string text_of(const config::ConfigErrors& e) { return config::to_string(e); }

// `yaml` is refused with an error whose text holds `error` (the line, the field and why).
::testing::AssertionResult refused_naming(const std::string& yaml, const std::string& error) {
  return skytrack::test::refused_naming(parse_gcs_config(yaml, "."), {error}) << "\nfor:\n" << yaml;
}

struct Refusal {
  std::string yaml;
  std::string error;
};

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
  for (const auto& [yaml, error] : {
           Refusal{"links:\n  uplink: \"udp:nowhere\"\n", "(text):2: links.uplink: endpoint 'udp:nowhere'"},
           Refusal{"joystick:\n  pitch: {axis: 1, deadband: 2}\n", "(text):2: joystick.pitch.deadband: 2 not in [0, 0.9]"},
           Refusal{"identity:\n  system_id: 300\n", "(text):2: identity.system_id: value 300 out of range [0, 255]"},
           Refusal{"linkz: {}\n", "(text):1: linkz: unknown key"},
           Refusal{"joystick:\n  buttons: {0: fire}\n", "(text):2: joystick.buttons.0: unknown action 'fire'"},
           Refusal{"commands: {ack_timeout_ms: soon}\n", "(text):1: commands.ack_timeout_ms: expected an integer, got 'soon'"},
       }) {
    EXPECT_TRUE(refused_naming(yaml, error));
  }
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
  EXPECT_TRUE(refused_naming("console:\n  graphics: kitty\n",
                             "(text):2: console.graphics: unknown mode 'kitty' (auto, symbols, sixel)"));
  EXPECT_TRUE(refused_naming("signing: {downlink_require_signed: maybe}\n",
                             "(text):1: signing.downlink_require_signed: expected true or false, got 'maybe'"));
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
  for (const std::string bad : {"udp:0", "udp:5600x", "rtsp://a b", "http://x", "sampled"}) {
    EXPECT_TRUE(refused_naming("\nvideo:\n  source: \"" + bad + "\"\n", "(text):3: video.source: video source '" + bad + "'"));
  }
  for (const auto& [yaml, error] : {
           Refusal{"video: {stale_ms: 10}\n", "video.stale_ms: not in [200, 60000]"},
           Refusal{"video: {listen_address: \"any\"}\n", "video.listen_address"},
           Refusal{"video: {accept_from: \"payload.local\"}\n", "video.accept_from"},
           Refusal{"video: {max_width_px: 100000}\n", "video.max_width_px"},
           Refusal{"video: {sorce: off}\n", "video.sorce: unknown key"},
       }) {
    EXPECT_TRUE(refused_naming(yaml, error));
  }
}

}  // namespace
}  // namespace skytrack::gcs
