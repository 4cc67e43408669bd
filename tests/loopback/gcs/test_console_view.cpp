// `console --view` on a virtual X display: Xvfb, the OpenCV (Qt) window, a mouse drag by xdotool, and the
// selection the scripted payload receives — on a sampled frame, and on the live stream. Screenshots stay in the
// build folder as test artifacts (build/test-artifacts/gcs_view.png, gcs_view_live.png).
#include <unistd.h>

#include <regex>

#include "../video/video_feeder.hpp"
#include "gcs_harness.hpp"

namespace skytrack::gcs::test {
namespace {
using namespace std::chrono_literals;

struct Selection {
  std::uint64_t frame = 0;
  int x = 0, y = 0, w = 0, h = 0, fw = 0, fh = 0;
};

// Runs `console --view` (plus `extra` arguments) against the peer on a fresh Xvfb, drags from image pixel
// (100, 80) to (160, 130) in the window once the console's screen shows `ready`, and returns the selection the
// peer received. `screenshot`: a file name in build/test-artifacts.
std::optional<Selection> drag_in_view(PeerHarness& h, const std::vector<std::string>& extra, const std::string& ready,
                                      const std::string& screenshot) {
  const std::string display = ":" + std::to_string(90 + ::getpid() % 400);
  skytrack::test::Process xvfb{"xvfb", {"/usr/bin/Xvfb", display, "-screen", "0", "800x600x24", "-nolisten", "tcp"},
                               h.dir().path()};
  bool up = false;
  for (int i = 0; i < 100 && !up; ++i) {
    up = skytrack::test::run({"/usr/bin/env", "DISPLAY=" + display, "xdotool", "getdisplaygeometry"}, 10s).exit_code == 0;
    if (!up) std::this_thread::sleep_for(100ms);
  }
  EXPECT_TRUE(up) << "Xvfb did not start on " << display;
  if (!up) return std::nullopt;

  const std::string socket = "skytrack-gcs-view-" + std::to_string(::getpid());
  auto argv = h.gcs_args();
  argv.insert(argv.end(), {"console", "--no-joystick", "--view"});
  argv.insert(argv.end(), extra.begin(), extra.end());
  std::string cmd;
  for (const auto& a : argv) cmd += "'" + a + "' ";
  EXPECT_EQ(skytrack::test::run({"/usr/bin/tmux", "-L", socket, "new-session", "-d", "-x", "100", "-y", "30", "-e",
                                 "DISPLAY=" + display, cmd + " 2>" + (h.dir() / "console.err").string()},
                                20s)
                .exit_code,
            0);
  struct Kill {
    std::string socket;
    ~Kill() { (void)skytrack::test::run({"/usr/bin/tmux", "-L", socket, "kill-server"}, 20s); }
  } kill{socket};

  // The window appears once the first frame is shown; find it and its position on the screen.
  std::string wid;
  for (int i = 0; i < 300 && wid.empty(); ++i) {
    auto r = skytrack::test::run({"/usr/bin/env", "DISPLAY=" + display, "xdotool", "search", "--onlyvisible", "--name",
                                  "skytrack-gcs view"},
                                 10s);
    if (r.exit_code == 0 && !r.out.empty()) wid = r.out.substr(0, r.out.find('\n'));
    if (wid.empty()) std::this_thread::sleep_for(100ms);
  }
  EXPECT_FALSE(wid.empty()) << "no view window; console stderr: " << slurp(h.dir() / "console.err");
  if (wid.empty()) return std::nullopt;
  bool shown = false;
  for (int i = 0; i < 200 && !shown; ++i) {
    shown = skytrack::test::run({"/usr/bin/tmux", "-L", socket, "capture-pane", "-p", "-t", "0"}, 10s).out.find(ready) !=
            std::string::npos;
    if (!shown) std::this_thread::sleep_for(100ms);
  }
  EXPECT_TRUE(shown) << "the console never showed '" << ready << "'";
  std::this_thread::sleep_for(1500ms);  // let the window paint (and resize to the picture)
  auto geo = skytrack::test::run({"/usr/bin/env", "DISPLAY=" + display, "xdotool", "getwindowgeometry", wid}, 10s).out;
  std::smatch m;
  EXPECT_TRUE(std::regex_search(geo, m, std::regex{R"(Position: (-?\d+),(-?\d+))"})) << geo;
  if (m.empty()) return std::nullopt;
  const int wx = std::stoi(m[1]), wy = std::stoi(m[2]);

  auto xdo = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {"/usr/bin/env", "DISPLAY=" + display, "xdotool"});
    return skytrack::test::run(args, 10s).exit_code;
  };
  EXPECT_EQ(xdo({"mousemove", "--sync", std::to_string(wx + 100), std::to_string(wy + 80)}), 0);
  xdo({"mousedown", "1"});
  for (int step = 1; step <= 6; ++step) {
    xdo({"mousemove", "--sync", std::to_string(wx + 100 + 10 * step), std::to_string(wy + 80 + 50 * step / 6)});
    std::this_thread::sleep_for(50ms);
  }
  std::this_thread::sleep_for(200ms);
  const auto artifacts = skytrack::test::bin_dir().parent_path() / "test-artifacts";
  std::filesystem::create_directories(artifacts);
  (void)skytrack::test::run({"/usr/bin/env", "DISPLAY=" + display, "/usr/bin/convert-im6.q16", "x:root",
                             (artifacts / screenshot).string()},
                            30s);
  xdo({"mouseup", "1"});

  EXPECT_TRUE(h.wait_for_log("SELECTION", 20s)) << h.peer_log() << slurp(h.dir() / "console.err");
  (void)skytrack::test::run({"/usr/bin/tmux", "-L", socket, "send-keys", "-t", "0", "q"}, 10s);
  EXPECT_TRUE(std::filesystem::exists(artifacts / screenshot));
  const std::string log = h.peer_log();
  static const std::regex re{R"(SELECTION request=\d+ frame=(\d+) x=(\d+) y=(\d+) w=(\d+) h=(\d+) fw=(\d+) fh=(\d+))"};
  EXPECT_TRUE(std::regex_search(log, m, re)) << log;
  if (m.empty()) return std::nullopt;
  return Selection{std::stoull(m[1]), std::stoi(m[2]), std::stoi(m[3]), std::stoi(m[4]),
                   std::stoi(m[5]), std::stoi(m[6]), std::stoi(m[7])};
}

bool have_x_tools() {
  for (const char* p : {"Xvfb", "xdotool", "tmux"}) {
    if (!skytrack::test::find_on_path(p)) return false;
  }
  return true;
}

TEST(ConsoleView, MouseDragInTheWindowSelectsThatBox) {
  if (!have_x_tools()) GTEST_SKIP() << "skipped: Xvfb, xdotool or tmux not installed";
  PeerHarness h;
  const auto s = drag_in_view(h, {"--video", "off"}, " sampled", "gcs_view.png");
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->x, 100, 2);
  EXPECT_NEAR(s->y, 80, 2);
  EXPECT_NEAR(s->w, 60, 2);
  EXPECT_NEAR(s->h, 50, 2);
}

// The window shows the live stream (pictures stamped from frame 5000, 160x120 of the peer's 320x240 camera):
// the drag names the live picture's frame and goes up in the camera's pixels.
TEST(ConsoleView, MouseDragOnTheLiveStreamSelectsInTheCamerasPixels) {
  if (!have_x_tools()) GTEST_SKIP() << "skipped: Xvfb, xdotool or tmux not installed";
  PeerHarness h;
  const auto video_port = skytrack::test::free_udp_port();
  skytrack::test::VideoFeeder feeder{video_port, {160, 140}, 5000};
  const auto s = drag_in_view(h, {"--video", "udp:" + std::to_string(video_port)}, "160x140 live", "gcs_view_live.png");
  ASSERT_TRUE(s);
  EXPECT_GE(s->frame, 5000U) << "not a live picture's frame id";
  EXPECT_NEAR(s->x, 200, 4);
  EXPECT_NEAR(s->y, 137, 4);  // 80 * 240 / 140
  EXPECT_NEAR(s->w, 120, 4);
  EXPECT_NEAR(s->h, 86, 4);
  EXPECT_EQ(s->fw, 320);
  EXPECT_EQ(s->fh, 240);
}

}  // namespace
}  // namespace skytrack::gcs::test
