#include <gtest/gtest.h>

#include "skytrack/gcs/client/config.hpp"
#include "skytrack/test/paths.hpp"

namespace skytrack::gcs {
namespace {

TEST(GcsConfig, TheRepositoryFileLoadsWithTheDocumentedDefaults) {
  auto c = load_gcs_config(skytrack::test::source_dir() / "config" / "gcs.yaml");
  ASSERT_TRUE(c.has_value()) << c.error();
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
  EXPECT_NE(c.error().find("links.uplink"), std::string::npos) << c.error();
  c = parse_gcs_config("joystick:\n  pitch: {axis: 1, deadband: 2}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().find("joystick.pitch.deadband"), std::string::npos) << c.error();
  c = parse_gcs_config("identity:\n  system_id: 300\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().find("line 2"), std::string::npos) << c.error();
  c = parse_gcs_config("linkz: {}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().find("unknown key 'linkz'"), std::string::npos) << c.error();
  c = parse_gcs_config("joystick:\n  buttons: {0: fire}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().find("unknown action 'fire'"), std::string::npos) << c.error();
  c = parse_gcs_config("commands: {ack_timeout_ms: soon}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().find("commands.ack_timeout_ms"), std::string::npos) << c.error();
}

TEST(GcsConfig, DownlinkSigningPolicyAndConsoleGraphicsAreRead) {
  auto c = parse_gcs_config("", ".");
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_TRUE(c->signing.downlink_require_signed);
  EXPECT_EQ(c->console.graphics, ConsoleGraphics::auto_detect);
  c = parse_gcs_config("signing: {downlink_require_signed: false}\nconsole: {graphics: sixel}\n", ".");
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_FALSE(c->signing.downlink_require_signed);
  EXPECT_EQ(c->console.graphics, ConsoleGraphics::sixel);
  c = parse_gcs_config("console:\n  graphics: kitty\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().find("line 2: console.graphics: unknown mode 'kitty' (auto, symbols, sixel)"), std::string::npos)
      << c.error();
  c = parse_gcs_config("signing: {downlink_require_signed: maybe}\n", ".");
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().find("signing.downlink_require_signed"), std::string::npos) << c.error();
}

TEST(GcsConfig, KeyFileIsRelativeToTheConfigFile) {
  auto c = parse_gcs_config("signing: {key_file: k.key}\n", "/etc/skytrack");
  ASSERT_TRUE(c.has_value()) << c.error();
  EXPECT_EQ(c->signing.key_file, "/etc/skytrack/k.key");
}

}  // namespace
}  // namespace skytrack::gcs
