// The console in a real terminal: tmux on a private socket at 100x30, keys sent with send-keys, the
// screen read with capture-pane (polled, never a fixed sleep), against the scripted payload peer.
#include <regex>

#include "gcs_harness.hpp"

namespace skytrack::gcs::test {
namespace {
using namespace std::chrono_literals;

std::optional<std::uint32_t> shown_frame(const std::string& screen) {
  static const std::regex re{R"(frame #(\d+) \d+x\d+)"};
  std::smatch m;
  if (!std::regex_search(screen, m, re)) return std::nullopt;
  return static_cast<std::uint32_t>(std::stoul(m[1]));
}

TEST(Console, ShowsLiveStatusFromThePayload) {
  PeerHarness h;
  auto argv = h.gcs_args();
  argv.insert(argv.end(), {"console", "--no-joystick"});
  Tmux t{argv};
  ASSERT_TRUE(t.wait_for("downlink UP", 30s)) << t.screen();
  ASSERT_TRUE(t.wait_for("uplink UP", 30s)) << t.screen();
  EXPECT_TRUE(t.wait_for("TRACKER IDLE", 10s)) << t.screen();
  EXPECT_TRUE(t.wait_for(" 320x240", 10s)) << t.screen();
  EXPECT_TRUE(t.wait_for("25.0 fps", 10s)) << t.screen();
  EXPECT_TRUE(t.wait_for("rtt ", 10s)) << t.screen();
  t.keys({"q"});
}

TEST(Console, KeyboardSelectionNamesTheShownFrame) {
  PeerHarness h;
  auto argv = h.gcs_args();
  argv.insert(argv.end(), {"console", "--no-joystick"});
  Tmux t{argv};
  for (int i = 0; i < 300 && !shown_frame(t.screen()); ++i) std::this_thread::sleep_for(100ms);
  const auto before = shown_frame(t.screen());
  ASSERT_TRUE(before.has_value()) << t.screen();
  t.keys({"s"});
  ASSERT_TRUE(t.wait_for("select: arrows", 10s)) << t.screen();
  const auto after = shown_frame(t.screen());
  t.keys({"Right", "Right", "L", "Enter"});  // x + 4 + 4 + 16
  ASSERT_TRUE(h.wait_for_log("SELECTION", 20s)) << h.peer_log();
  static const std::regex re{R"(SELECTION request=\d+ frame=(\d+) x=(\d+) y=(\d+) w=(\d+) h=(\d+) fw=320 fh=240)"};
  std::smatch m;
  const std::string log = h.peer_log();
  ASSERT_TRUE(std::regex_search(log, m, re)) << log;
  const auto frame = static_cast<std::uint32_t>(std::stoul(m[1]));
  ASSERT_TRUE(before && after);
  EXPECT_GE(frame, *before);
  EXPECT_LE(frame, *after);
  EXPECT_EQ(std::stoi(m[2]), 160 - 24 + 24);
  EXPECT_EQ(std::stoi(m[3]), 120 - 24);
  EXPECT_EQ(std::stoi(m[4]), 48);
  EXPECT_TRUE(t.wait_for("ACCEPTED", 20s)) << t.screen();
  EXPECT_TRUE(t.wait_for("TRACKER TRACKING", 20s)) << t.screen();
  t.keys({"q"});
}

TEST(Console, TemplateUploadShowsProgressAndCompletes) {
  PeerHarness h;
  auto argv = h.gcs_args();
  argv.insert(argv.end(), {"console", "--no-joystick"});
  Tmux t{argv};
  ASSERT_TRUE(t.wait_for("uplink UP", 30s)) << t.screen();
  const auto tpl = skytrack::test::source_dir() / "config" / "missions" / "templates" / "car.pgm";
  t.keys({"u"});
  ASSERT_TRUE(t.wait_for("template file:", 10s)) << t.screen();
  t.keys({"-l", tpl.string()});
  t.keys({"Enter"});
  EXPECT_TRUE(t.wait_for("UPLOAD", 20s)) << t.screen();
  EXPECT_TRUE(t.wait_for("UPLOAD complete 4/4", 30s)) << t.screen();
  EXPECT_TRUE(t.wait_for("[####################]", 5s)) << t.screen();
  EXPECT_TRUE(h.wait_for_log("TEMPLATE 36x22 bytes=792", 5s)) << h.peer_log();
  t.keys({"q"});
}

TEST(Console, ArrowKeysStreamManualRatesAndStop) {
  PeerHarness h;
  auto argv = h.gcs_args();
  argv.insert(argv.end(), {"console", "--no-joystick"});
  Tmux t{argv};
  ASSERT_TRUE(t.wait_for("uplink UP", 30s)) << t.screen();
  t.keys({"Right"});
  ASSERT_TRUE(h.wait_for_log("MANUAL pitch_rate=0.000000 yaw_rate=0.500000", 10s)) << h.peer_log();
  EXPECT_TRUE(h.wait_for_log("MANUAL pitch_rate=0.000000 yaw_rate=0.000000", 10s)) << h.peer_log();
  t.keys({"p"});
  t.keys({"-l", "TRK_SIGMA=0.5"});
  t.keys({"Enter"});
  EXPECT_TRUE(h.wait_for_log("PARAM_SET TRK_SIGMA=0.500000", 10s)) << h.peer_log();
  EXPECT_TRUE(t.wait_for("TRK_SIGMA = 0.5", 10s)) << t.screen();
  t.keys({"q"});
}

}  // namespace
}  // namespace skytrack::gcs::test
