// The console's live video in a real terminal (tmux, as test_console_tmux.cpp): the scripted payload peer sends
// sampled 320x240 frames and says its camera is 320x240; a live stream of 160x120 pictures stamped with frame
// ids from 5000 (the payload's own sender, video_feeder.hpp) arrives on the port `console --video udp:PORT`
// names. The frame pane shows the live pictures; a keyboard selection on one names its frame id and is
// scaled to the camera's 320x240; when the stream stops the console goes back to the sampled frames by
// itself and says so.
#include <regex>

#include "../video/video_feeder.hpp"
#include "gcs_harness.hpp"

namespace skytrack::gcs::test {
namespace {
using namespace std::chrono_literals;

TEST(ConsoleLiveVideo, ShowsTheStreamSelectsOnItAndFallsBackToSampledFramesWhenItStops) {
  PeerHarness h;
  const auto video_port = skytrack::test::free_udp_port();
  auto feeder = std::make_unique<skytrack::test::VideoFeeder>(video_port, cv::Size{160, 120}, 5000);
  auto argv = h.gcs_args();
  argv.insert(argv.end(), {"console", "--no-joystick", "--graphics", "symbols", "--video",
                           "udp:" + std::to_string(video_port)});
  Tmux t{argv};
  ASSERT_TRUE(t.wait_for(" 160x120 live", 30s)) << t.screen();
  EXPECT_TRUE(t.wait_for("VIDEO LIVE 160x120", 5s)) << t.screen();
  ASSERT_TRUE(t.wait_for("uplink UP", 30s)) << t.screen();  // the peer has told the camera's size

  t.keys({"s"});
  ASSERT_TRUE(t.wait_for("select: arrows", 10s)) << t.screen();
  t.keys({"Enter"});
  ASSERT_TRUE(h.wait_for_log("SELECTION", 20s)) << h.peer_log() << t.screen();
  static const std::regex re{R"(SELECTION request=\d+ frame=(\d+) x=(\d+) y=(\d+) w=(\d+) h=(\d+) fw=(\d+) fh=(\d+))"};
  std::smatch m;
  const std::string log = h.peer_log();
  ASSERT_TRUE(std::regex_search(log, m, re)) << log;
  const auto frame = std::stoull(m[1]);
  EXPECT_GE(frame, 5000U) << "not a live picture's frame id";
  EXPECT_LE(frame, feeder->last_id());
  EXPECT_EQ(std::stoi(m[2]), (80 - 24) * 2);  // the 48 px box centred on 160x120, in 320x240 pixels
  EXPECT_EQ(std::stoi(m[3]), (60 - 24) * 2);
  EXPECT_EQ(std::stoi(m[4]), 96);
  EXPECT_EQ(std::stoi(m[5]), 96);
  EXPECT_EQ(std::stoi(m[6]), 320);
  EXPECT_EQ(std::stoi(m[7]), 240);

  feeder.reset();  // the stream stops
  EXPECT_TRUE(t.wait_for(" 320x240 sampled", 15s)) << t.screen();
  EXPECT_TRUE(t.wait_for("no picture from udp://0.0.0.0:" + std::to_string(video_port), 5s)) << t.screen();
  EXPECT_TRUE(t.wait_for("VIDEO sampled frames", 5s)) << t.screen();
  t.keys({"q"});
  EXPECT_TRUE(t.wait_exit(10s));
  EXPECT_NE(slurp(h.dir() / "session" / "events.log").find("capture -> drawn median"), std::string::npos);
}

}  // namespace
}  // namespace skytrack::gcs::test
