// The console in a real sixel terminal: xterm emulating a VT340 on a virtual X display (Xvfb), against
// the scripted payload, in auto mode — so xterm's answer to the device-attributes query is what turns
// sixels on. A screenshot of each run stays in the build folder as a test artifact
// (build/test-artifacts/gcs_console_xterm_{symbols,sixel}.png). The pixels tell the modes apart: the
// payload's frame is a dark green-to-teal gradient, which a sixel image reproduces and xterm's 16
// text colours cannot; the image must sit in the frame pane, below the title line, and leave the
// status column alone. Skipped, saying why, where xterm or Xvfb is not installed.
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "gcs_harness.hpp"

namespace skytrack::gcs::test {
namespace {
using namespace std::chrono_literals;

struct Shot {
  std::size_t frame_pixels = 0;  // pixels with the colours of the payload's frame
  cv::Rect box;                  // where they are
  int cell_w = 0, cell_h = 0;    // xterm's character cell
};

// The peer draws its frames as rows of BGR (60 + y/4, 90, 60): R 60..120, G 90, B 60.
bool frame_colour(const cv::Vec3b& bgr) {
  return std::abs(bgr[1] - 90) <= 14 && std::abs(bgr[2] - 60) <= 14 && bgr[0] >= 48 && bgr[0] <= 132;
}

class XtermRun {
 public:
  XtermRun(const std::string& display, const std::vector<std::string>& console_argv, const skytrack::test::TempDir& dir,
           const std::string& name)
      : display_{display}, name_{name} {
    std::vector<std::string> argv{"/usr/bin/env", "DISPLAY=" + display, "xterm", "-ti", "vt340", "-xrm",
                                  "XTerm*decTerminalID: vt340", "-xrm", "XTerm*numColorRegisters: 256", "-tn", "xterm-256color", "-geometry",
                                  "100x30+0+0", "-title", "skytrack-" + name, "-e"};
    argv.insert(argv.end(), console_argv.begin(), console_argv.end());
    xterm_ = std::make_unique<skytrack::test::Process>("xterm-" + name, argv, dir.path());
  }
  // Screenshot of the whole display, kept as an artifact, read back.
  Shot shoot() {
    const auto artifacts = skytrack::test::bin_dir().parent_path() / "test-artifacts";
    std::filesystem::create_directories(artifacts);
    const auto png = artifacts / ("gcs_console_xterm_" + name_ + ".png");
    auto r = skytrack::test::run({"/usr/bin/env", "DISPLAY=" + display_, "/usr/bin/convert-im6.q16", "x:root", png.string()},
                                 30s);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    Shot s;
    const cv::Mat img = cv::imread(png.string(), cv::IMREAD_COLOR);
    EXPECT_FALSE(img.empty()) << png;
    int x0 = img.cols, y0 = img.rows, x1 = -1, y1 = -1;
    for (int y = 0; y < img.rows; ++y) {
      for (int x = 0; x < img.cols; ++x) {
        if (!frame_colour(img.at<cv::Vec3b>(y, x))) continue;
        ++s.frame_pixels;
        x0 = std::min(x0, x);
        y0 = std::min(y0, y);
        x1 = std::max(x1, x);
        y1 = std::max(y1, y);
      }
    }
    if (x1 >= 0) s.box = cv::Rect{x0, y0, x1 - x0 + 1, y1 - y0 + 1};
    const auto geo = skytrack::test::run({"/usr/bin/env", "DISPLAY=" + display_, "xdotool", "search", "--sync",
                                          "--name", "skytrack-" + name_, "getwindowgeometry"},
                                         20s)
                         .out;
    std::smatch m;
    if (std::regex_search(geo, m, std::regex{R"(Geometry: (\d+)x(\d+))"})) {
      s.cell_w = std::stoi(m[1]) / 100;
      s.cell_h = std::stoi(m[2]) / 30;
    }
    return s;
  }

 private:
  std::string display_;
  std::string name_;
  std::unique_ptr<skytrack::test::Process> xterm_;
};

TEST(ConsoleXterm, AVt340XtermGetsTheFrameAsASixelImageInThePane) {
  for (const char* p : {"Xvfb", "xterm", "xdotool", "convert-im6.q16"}) {
    if (!skytrack::test::find_on_path(p)) GTEST_SKIP() << "skipped: " << p << " not installed (apt-get install xvfb xterm xdotool imagemagick)";
  }
  skytrack::test::TempDir xdir{"skytrack-gcs-xterm"};
  const std::string display = ":" + std::to_string(500 + ::getpid() % 400);
  skytrack::test::Process xvfb{"xvfb", {"/usr/bin/Xvfb", display, "-screen", "0", "800x600x24", "-nolisten", "tcp"},
                               xdir.path()};
  bool up = false;
  for (int i = 0; i < 100 && !up; ++i) {
    up = skytrack::test::run({"/usr/bin/env", "DISPLAY=" + display, "xdotool", "getdisplaygeometry"}, 10s).exit_code == 0;
    if (!up) std::this_thread::sleep_for(100ms);
  }
  ASSERT_TRUE(up) << "Xvfb did not start on " << display;

  auto run = [&](const std::string& name, const std::string& graphics, const std::string& expect_event) {
    PeerHarness h;
    auto argv = h.gcs_args();
    argv.insert(argv.end(), {"console", "--no-joystick", "--graphics", graphics});
    XtermRun x{display, argv, xdir, name};
    const auto events = h.dir() / "session" / "events.log";
    for (int i = 0; i < 300 && jpegs_in(h.dir() / "session" / "frames") < 3; ++i) std::this_thread::sleep_for(100ms);
    EXPECT_GE(jpegs_in(h.dir() / "session" / "frames"), 3u) << slurp(events);
    EXPECT_NE(slurp(events).find(expect_event), std::string::npos) << slurp(events);
    std::this_thread::sleep_for(1s);  // the next frame paints
    return x.shoot();
  };

  // The control: the same console, told to draw symbols — in xterm's 16 colours, which have nothing of
  // the frame's gradient.
  const Shot symbols = run("symbols", "symbols", "console graphics: symbols");
  EXPECT_LT(symbols.frame_pixels, 2000u) << "the colour test cannot tell symbols from an image";

  const Shot sixel = run("sixel", "auto", "console graphics: sixel: the terminal lists sixel graphics (4)");
  ASSERT_GT(sixel.cell_w, 0);
  ASSERT_GT(sixel.cell_h, 0);
  std::cout << "xterm cell " << sixel.cell_w << "x" << sixel.cell_h << ", frame pixels " << sixel.frame_pixels
            << " in " << sixel.box.width << "x" << sixel.box.height << " at " << sixel.box.x << "," << sixel.box.y
            << " (symbols: " << symbols.frame_pixels << ")\n";
  // The pane: 61x21 cells from row 1; a 4:3 frame fills its height (whole six-pixel bands).
  const int pane_w = 61 * sixel.cell_w, pane_h = 21 * sixel.cell_h;
  EXPECT_GT(sixel.frame_pixels, static_cast<std::size_t>(pane_h * pane_h) / 2) << "no image in the pane";
  EXPECT_GE(sixel.box.y, sixel.cell_h) << "over the title line";
  EXPECT_LE(sixel.box.x, 4);
  EXPECT_LE(sixel.box.x + sixel.box.width, pane_w + 4) << "into the status column";
  EXPECT_LE(sixel.box.y + sixel.box.height, sixel.cell_h + pane_h + 4) << "below the frame pane";
  EXPECT_GE(sixel.box.height, pane_h - 12);
}

}  // namespace
}  // namespace skytrack::gcs::test
