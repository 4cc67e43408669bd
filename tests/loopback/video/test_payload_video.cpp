// The real skytrack-payload process streaming live video (sim camera), played by Debian's stock GStreamer:
// gst-launch-1.0 (what a QGroundControl-like viewer runs) decodes it into pictures of the configured size, and
// the project's receiver sees the payload's frame stamps at the configured rate.
#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <thread>

#include <opencv2/imgcodecs.hpp>

#include <skytrack/videolink/receiver.hpp>

#include "../payload/payload_process.hpp"

namespace skytrack::test {
namespace {

using namespace std::chrono_literals;

std::string video_yaml(std::uint16_t port, double fps) {
  return "video: { enabled: true, udp_port: " + std::to_string(port) + ", fps: " + std::to_string(fps) +
         ", width: 320, height: 240, bitrate_kbps: 600 }\n";
}

std::size_t count_files(const std::filesystem::path& dir) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator{dir}) n += e.is_regular_file() ? 1 : 0;
  return n;
}

TEST(PayloadVideo, GstLaunchDecodesTheStreamIntoPicturesOfTheConfiguredSize) {
  const std::filesystem::path gst{"/usr/bin/gst-launch-1.0"};
  if (!std::filesystem::exists(gst)) GTEST_SKIP() << "skipped: gst-launch-1.0 not installed (gstreamer1.0-tools)";
  const auto video_port = free_udp_port();
  PayloadRun run{video_yaml(video_port, 10)};
  const auto out = run.dir / "frames";
  std::filesystem::create_directories(out);
  Process viewer{"gst-launch",
                 {gst.string(), "-e", "udpsrc", "port=" + std::to_string(video_port),
                  "caps=application/x-rtp,media=video,clock-rate=90000,encoding-name=H264,payload=96", "!",
                  "rtph264depay", "!", "avdec_h264", "!", "videoconvert", "!", "jpegenc", "!", "multifilesink",
                  "location=" + (out / "%05d.jpg").string()},
                 run.dir.path()};
  ASSERT_TRUE(run.ready());
  for (int i = 0; i < 300 && count_files(out) < 12; ++i) std::this_thread::sleep_for(100ms);
  viewer.signal(SIGINT);  // -e: end of stream, the last file is complete
  (void)viewer.wait(5s);
  const auto n = count_files(out);
  ASSERT_GE(n, 12U) << "gst-launch decoded " << n << " pictures\n" << viewer.stderr_text() << "\npayload:\n"
                    << run.process->stderr_text();
  const cv::Mat first = cv::imread((out / "00002.jpg").string());
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first.size(), cv::Size(320, 240));
  cv::Scalar mean, stddev;
  cv::meanStdDev(first, mean, stddev);
  EXPECT_GT(stddev[0], 5.0) << "the sim's ground, not a flat picture";
}

TEST(PayloadVideo, StampsNameThePayloadsFramesAtTheConfiguredRate) {
  SystemClock clock;
  const auto video_port = free_udp_port();
  constexpr double fps = 10;
  auto rx = videolink::VideoReceiver::open({"udp://127.0.0.1:" + std::to_string(video_port)}, clock);
  ASSERT_TRUE(rx) << rx.error();
  PayloadRun run{video_yaml(video_port, fps)};
  ASSERT_TRUE(run.ready());
  std::vector<videolink::FrameStamp> stamps;
  for (int idle = 0; stamps.size() < 30 && idle < 100;) {
    auto f = (*rx)->next(100ms);
    if (!f) {
      ++idle;
      continue;
    }
    ASSERT_TRUE(f->stamp.has_value()) << "a picture without the payload's frame stamp";
    EXPECT_EQ(f->image.size(), cv::Size(320, 240));
    stamps.push_back(*f->stamp);
  }
  ASSERT_GE(stamps.size(), 30U) << (*rx)->error() << "\n" << run.process->stderr_text();
  std::vector<double> gaps_s;
  for (std::size_t i = 1; i < stamps.size(); ++i) {
    ASSERT_GT(stamps[i].frame_id, stamps[i - 1].frame_id);
    gaps_s.push_back(static_cast<double>(stamps[i].capture_unix_us - stamps[i - 1].capture_unix_us) / 1e6);
  }
  // The stream's rate in the payload's capture time (not this machine's speed): the median gap between the
  // frames streamed is one period of the configured rate (the sim camera runs at 30 fps: every third frame).
  std::nth_element(gaps_s.begin(), gaps_s.begin() + static_cast<std::ptrdiff_t>(gaps_s.size() / 2), gaps_s.end());
  EXPECT_NEAR(gaps_s[gaps_s.size() / 2], 1.0 / fps, 0.25 / fps);
}

}  // namespace
}  // namespace skytrack::test
