// `console --view` on a virtual X display: Xvfb, the OpenCV (Qt) window, a mouse drag by xdotool, and the
// selection the scripted payload receives. A screenshot stays in the build folder as a test artifact
// (build/test-artifacts/gcs_view.png).
#include <unistd.h>

#include <regex>

#include "gcs_harness.hpp"

namespace skytrack::gcs::test {
namespace {
using namespace std::chrono_literals;

bool have(const std::string& program) {
  return skytrack::test::run({"/bin/sh", "-c", "command -v " + program}, 10s).exit_code == 0;
}

TEST(ConsoleView, MouseDragInTheWindowSelectsThatBox) {
  for (const char* p : {"Xvfb", "xdotool", "tmux"}) {
    if (!have(p)) GTEST_SKIP() << "skipped: " << p << " not installed";
  }
  PeerHarness h;
  const std::string display = ":" + std::to_string(90 + ::getpid() % 400);
  skytrack::test::Process xvfb{"xvfb", {"/usr/bin/Xvfb", display, "-screen", "0", "800x600x24", "-nolisten", "tcp"},
                               h.dir().path()};
  const std::vector<std::string> env{"DISPLAY=" + display};
  bool up = false;
  for (int i = 0; i < 100 && !up; ++i) {
    up = skytrack::test::run({"/usr/bin/env", "DISPLAY=" + display, "xdotool", "getdisplaygeometry"}, 10s).exit_code == 0;
    if (!up) std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(up) << "Xvfb did not start on " << display;

  const std::string socket = "skytrack-gcs-view-" + std::to_string(::getpid());
  auto argv = h.gcs_args();
  argv.insert(argv.end(), {"console", "--no-joystick", "--view"});
  std::string cmd;
  for (const auto& a : argv) cmd += "'" + a + "' ";
  ASSERT_EQ(skytrack::test::run({"/usr/bin/tmux", "-L", socket, "new-session", "-d", "-x", "100", "-y", "30", "-e",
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
  ASSERT_FALSE(wid.empty()) << "no view window; console stderr: " << slurp(h.dir() / "console.err");
  std::this_thread::sleep_for(1500ms);  // let the first frames paint
  auto geo = skytrack::test::run({"/usr/bin/env", "DISPLAY=" + display, "xdotool", "getwindowgeometry", wid}, 10s).out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(geo, m, std::regex{R"(Position: (-?\d+),(-?\d+))"})) << geo;
  const int wx = std::stoi(m[1]), wy = std::stoi(m[2]);

  auto xdo = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {"/usr/bin/env", "DISPLAY=" + display, "xdotool"});
    return skytrack::test::run(args, 10s).exit_code;
  };
  // Drag from image pixel (100, 80) to (160, 130).
  ASSERT_EQ(xdo({"mousemove", "--sync", std::to_string(wx + 100), std::to_string(wy + 80)}), 0);
  xdo({"mousedown", "1"});
  for (int step = 1; step <= 6; ++step) {
    xdo({"mousemove", "--sync", std::to_string(wx + 100 + 10 * step), std::to_string(wy + 80 + 50 * step / 6)});
    std::this_thread::sleep_for(50ms);
  }
  std::this_thread::sleep_for(200ms);
  const auto artifacts = skytrack::test::bin_dir().parent_path() / "test-artifacts";
  std::filesystem::create_directories(artifacts);
  (void)skytrack::test::run({"/usr/bin/env", "DISPLAY=" + display, "/usr/bin/convert-im6.q16", "x:root",
                             (artifacts / "gcs_view.png").string()},
                            30s);
  xdo({"mouseup", "1"});

  ASSERT_TRUE(h.wait_for_log("SELECTION", 20s)) << h.peer_log() << slurp(h.dir() / "console.err");
  const std::string log = h.peer_log();
  ASSERT_TRUE(std::regex_search(log, m, std::regex{R"(SELECTION request=\d+ frame=\d+ x=(\d+) y=(\d+) w=(\d+) h=(\d+))"}))
      << log;
  EXPECT_NEAR(std::stoi(m[1]), 100, 2);
  EXPECT_NEAR(std::stoi(m[2]), 80, 2);
  EXPECT_NEAR(std::stoi(m[3]), 60, 2);
  EXPECT_NEAR(std::stoi(m[4]), 50, 2);
  EXPECT_TRUE(std::filesystem::exists(artifacts / "gcs_view.png"));
  (void)skytrack::test::run({"/usr/bin/tmux", "-L", socket, "send-keys", "-t", "0", "q"}, 10s);
}

}  // namespace
}  // namespace skytrack::gcs::test
