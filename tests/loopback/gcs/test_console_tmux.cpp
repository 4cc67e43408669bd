// The console in a real terminal: tmux on a private socket at 100x30, keys sent with send-keys, the
// screen read with capture-pane (polled, never a fixed sleep), against the real skytrack-payload (its
// simulated camera and gimbal): what the payload did is read from its log and from what the console shows.
#include <cmath>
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

// Polls `text()` until `re` matches; the match, or nullopt.
template <class Text>
std::optional<std::smatch> wait_match(Text text, const std::regex& re, std::chrono::milliseconds timeout,
                                      std::string& last) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  do {
    last = text();
    std::smatch m;
    if (std::regex_search(last, m, re)) return m;
    std::this_thread::sleep_for(100ms);
  } while (std::chrono::steady_clock::now() < end);
  return std::nullopt;
}

// The real payload, and the console in tmux pointed at it; quit with 'q' as the test ends.
class Console : public ::testing::Test {
 protected:
  ~Console() override { t.keys({"q"}); }
  PayloadHarness h;
  Tmux t{console_argv(h)};
};

TEST_F(Console, ShowsLiveStatusFromThePayload) {
  ASSERT_TRUE(t.wait_for("downlink UP", 30s)) << t.screen();
  ASSERT_TRUE(t.wait_for("uplink UP", 30s)) << t.screen();
  EXPECT_TRUE(t.wait_for("TRACKER IDLE", 10s)) << t.screen();
  EXPECT_TRUE(t.wait_for(" 320x240", 10s)) << t.screen();
  std::string screen;
  EXPECT_TRUE(wait_match([&] { return t.screen(); }, std::regex{R"([1-9][0-9]*\.[0-9] fps)"}, 10s, screen)) << screen;
  EXPECT_TRUE(t.wait_for("rtt ", 10s)) << t.screen();
}

TEST_F(Console, KeyboardSelectionNamesTheShownFrame) {
  for (int i = 0; i < 300 && !shown_frame(t.screen()); ++i) std::this_thread::sleep_for(100ms);
  const auto before = shown_frame(t.screen());
  ASSERT_TRUE(before.has_value()) << t.screen();
  t.keys({"s"});
  ASSERT_TRUE(t.wait_for("select: arrows", 10s)) << t.screen();
  const auto after = shown_frame(t.screen());
  t.keys({"Right", "Right", "L", "Enter"});  // x + 4 + 4 + 16
  // The payload logs each selection as it arrived: the frame, and the box in camera pixels (the sim's
  // 640x480; the console drew on the 320x240 frame it was sent, so every coordinate doubles).
  static const std::regex re{R"(selection \d+ from 255/190: frame (\d+), box (\d+),(\d+) (\d+)x(\d+) in 640x480)"};
  std::string log;
  const auto found = wait_match([&] { return h.payload_log(); }, re, 20s, log);
  ASSERT_TRUE(found.has_value()) << log;
  const auto& m = *found;
  const auto frame = static_cast<std::uint32_t>(std::stoul(m[1]));
  ASSERT_TRUE(before && after);
  EXPECT_GE(frame, *before);
  EXPECT_LE(frame, *after);
  EXPECT_EQ(std::stoi(m[2]), 2 * (160 - 24 + 24));
  EXPECT_EQ(std::stoi(m[3]), 2 * (120 - 24));
  EXPECT_EQ(std::stoi(m[4]), 2 * 48);
  EXPECT_TRUE(t.wait_for("ACCEPTED", 20s)) << t.screen();
  EXPECT_TRUE(t.wait_for("TRACKER TRACKING", 20s)) << t.screen();
}

TEST_F(Console, TemplateUploadShowsProgressAndCompletes) {
  ASSERT_TRUE(t.wait_for("uplink UP", 30s)) << t.screen();
  const auto tpl = skytrack::test::source_dir() / "config" / "missions" / "templates" / "car.pgm";
  t.keys({"u"});
  ASSERT_TRUE(t.wait_for("template file:", 10s)) << t.screen();
  t.keys({"-l", tpl.string()});
  t.keys({"Enter"});
  EXPECT_TRUE(t.wait_for("UPLOAD", 20s)) << t.screen();
  EXPECT_TRUE(t.wait_for("UPLOAD complete 4/4", 30s)) << t.screen();
  EXPECT_TRUE(t.wait_for("[####################]", 5s)) << t.screen();
  std::string log;
  EXPECT_TRUE(wait_match([&] { return h.payload_log(); }, std::regex{R"(event: template accepted: 36x22 \(upload\))"}, 10s,
                         log))
      << log;
}

// An arrow key turns the payload's gimbal (its attitude comes back as GIMBAL_DEVICE_ATTITUDE_STATUS), and
// it stops when the key is let go; a parameter typed in is set on the payload and shown as echoed.
TEST_F(Console, ArrowKeysStreamManualRatesAndStop) {
  ASSERT_TRUE(t.wait_for("uplink UP", 30s)) << t.screen();
  std::string screen;
  const std::regex at_rest{R"(rate p -?0\.0 y -?0\.0 deg/s)"};
  ASSERT_TRUE(wait_match([&] { return t.screen(); }, at_rest, 10s, screen)) << screen;
  const std::regex yaw{R"(yaw (-?[0-9]+\.[0-9]) deg)"};
  const auto still = wait_match([&] { return t.screen(); }, yaw, 5s, screen);
  ASSERT_TRUE(still.has_value()) << screen;
  const double yaw_before = std::stod((*still)[1].str());
  t.keys({"Right"});
  EXPECT_TRUE(wait_match([&] { return t.screen(); }, std::regex{R"(rate p -?0\.0 y [1-9][0-9]*\.[0-9] deg/s)"}, 10s, screen))
      << "the gimbal did not turn right: " << screen;
  EXPECT_TRUE(wait_match([&] { return t.screen(); }, at_rest, 10s, screen)) << "and did not stop: " << screen;
  const auto moved = wait_match([&] { return t.screen(); }, yaw, 5s, screen);
  ASSERT_TRUE(moved.has_value()) << screen;
  EXPECT_GT(std::abs(std::stod((*moved)[1].str()) - yaw_before), 1.0) << screen;
  t.keys({"p"});
  t.keys({"-l", "TRK_KF_SIGMA=0.5"});
  t.keys({"Enter"});
  EXPECT_TRUE(t.wait_for("TRK_KF_SIGMA = 0.5", 10s)) << t.screen();
}

}  // namespace
}  // namespace skytrack::gcs::test
