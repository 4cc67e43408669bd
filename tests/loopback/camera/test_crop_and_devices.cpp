// crop: over real footage (CarChase2) follows the pointing; sim: as a source; v4l2: on this machine
// (no camera: missing devices, FIFOs, files and /dev/null each refused by what they are) and on a real
// one when present.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <skytrack/camera/camera.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/test/paths.hpp>

namespace skytrack::camera {
namespace {

CameraOptions fast() {
  CameraOptions o;
  o.pacing = Pacing::fast;
  o.timeout_ms = 5000;
  return o;
}

TEST(CropCamera, WindowOverCarChase2FollowsThePointing) {
  SKYTRACK_REQUIRE_DATA(img, "sequences/CarChase2/img");
  FakeClock clock;
  Pointing pointing{};
  std::vector<CropWindow> windows;
  CameraOptions o = fast();
  o.on_crop_window = [&](const CropWindow& w) { windows.push_back(w); };
  auto cam = open_camera("crop:images:" + img.string() + "?width=640&height=360", o, clock,
                         [&](skytrack::MonoTime) { return pointing; });
  ASSERT_TRUE(cam) << cam.error().message();
  const auto info = (*cam)->info();
  EXPECT_EQ(info.kind, CameraKind::crop);
  EXPECT_EQ(info.width_px, 640);
  EXPECT_EQ(info.height_px, 360);
  const double f_px = 640.0 / std::tan(30.0 * std::numbers::pi / 180.0);  // 1280 px across 60 deg
  EXPECT_NEAR(info.hfov_deg, 2 * std::atan(320.0 / f_px) * 180 / std::numbers::pi, 1e-9);

  struct Step {
    Pointing p;
    cv::Point expected_tl;
  };
  const int dx = static_cast<int>(std::lround(f_px * std::tan(0.1)));
  const int dy = static_cast<int>(std::lround(f_px * std::tan(0.05)));
  const std::vector<Step> steps{{{0.0, 0.0}, {320, 180}},
                                {{0.1, 0.0}, {320 + dx, 180}},        // pan right: the window moves right
                                {{0.1, 0.05}, {320 + dx, 180 - dy}},  // tilt up: it moves up
                                {{0.6, -0.6}, {640, 360}}};           // beyond the footage: held at its edge
  for (std::size_t i = 0; i < steps.size(); ++i) {
    pointing = steps[i].p;
    const auto f = (*cam)->read();
    ASSERT_TRUE(f) << f.error().message();
    ASSERT_EQ(windows.size(), i + 1);
    const CropWindow& w = windows.back();
    EXPECT_EQ(w.frame_id, f->id);
    EXPECT_EQ(w.source_index, i);
    EXPECT_EQ(w.source_size, cv::Size(1280, 720));
    EXPECT_EQ(w.window_px.tl(), steps[i].expected_tl) << "step " << i;
    // The frame is exactly that window of the source frame on disk.
    const cv::Mat source = cv::imread((img / cv::format("%05zu.jpg", i + 1)).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(source.empty());
    EXPECT_EQ(cv::norm(f->image, source(w.window_px), cv::NORM_INF), 0.0) << "step " << i;
  }
}

TEST(CropCamera, OverAWrittenVideoFile) {
  skytrack::test::TempDir dir;
  const auto path = (dir / "wide.avi").string();
  {
    cv::VideoWriter w(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                      cv::Size{320, 240});
    ASSERT_TRUE(w.isOpened());
    cv::Mat m(240, 320, CV_8UC3);
    cv::randu(m, 0, 255);
    for (int i = 0; i < 3; ++i) w.write(m);
  }
  FakeClock clock;
  auto cam = open_camera("crop:file:" + path + "?width=100&height=80&source_hfov_deg=40", fast(), clock);
  ASSERT_TRUE(cam) << cam.error().message();
  EXPECT_DOUBLE_EQ((*cam)->info().fps, 25.0);
  const auto f = (*cam)->read();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->image.size(), cv::Size(100, 80));
}

TEST(SimSource, DefaultWorldNeedsNoFiles) {
  SystemClock clock;
  CameraOptions o;  // realtime, as the payload runs it
  auto cam = open_camera("sim:", o, clock);
  ASSERT_TRUE(cam) << cam.error().message();
  EXPECT_EQ((*cam)->info().kind, CameraKind::sim);
  std::uint64_t last = 0;
  for (int i = 0; i < 3; ++i) {
    const auto f = (*cam)->read();
    ASSERT_TRUE(f) << f.error().message();
    EXPECT_GT(f->id, last);
    last = f->id;
    EXPECT_EQ(f->image.size(), cv::Size(640, 480));
  }
}

TEST(V4l2Camera, MissingDeviceIsAClearError) {
  const std::string device = "/dev/video0";
  if (std::filesystem::exists(device)) GTEST_SKIP() << "skipped: " << device << " exists here";
  SystemClock clock;
  const auto cam = open_camera("v4l2:" + device, {}, clock);
  ASSERT_FALSE(cam);
  EXPECT_EQ(cam.error().code, CameraErrc::missing_source);
  EXPECT_EQ(cam.error().message(), "camera 'v4l2:/dev/video0': missing source: no device /dev/video0");
}

// What a v4l2: path can be on a machine without a camera, each refused promptly and by what it is:
// a FIFO would block an open() forever, /dev/null is a real character device that V4L2 really tries.
TEST(V4l2Camera, PathsThatAreNotACameraAreRefusedByWhatTheyAre) {
  skytrack::test::TempDir dir;
  const auto fifo = dir / "video-fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto file = dir / "video-file";
  std::ofstream{file} << "not a camera";
  struct Case {
    std::string path;
    CameraErrc code;
    std::string says;
  };
  const std::vector<Case> cases{
      {fifo.string(), CameraErrc::open_failed, fifo.string() + " is a FIFO, not a character device"},
      {file.string(), CameraErrc::open_failed, file.string() + " is a regular file, not a character device"},
      {dir.path().string(), CameraErrc::open_failed, " is a directory, not a character device"},
      {"/dev/null", CameraErrc::open_failed, "V4L2 cannot open /dev/null"},
      {(dir / "gone").string(), CameraErrc::missing_source, "no device " + (dir / "gone").string()},
  };
  SystemClock clock;
  for (const auto& c : cases) {
    const auto started = std::chrono::steady_clock::now();
    const auto cam = open_camera("v4l2:" + c.path, {}, clock);
    ASSERT_FALSE(cam) << c.path;
    EXPECT_EQ(cam.error().code, c.code) << c.path;
    EXPECT_NE(cam.error().message().find(c.says), std::string::npos) << cam.error().message();
    EXPECT_LT(std::chrono::steady_clock::now() - started, std::chrono::seconds{5}) << c.path << " blocked";
  }
}

TEST(V4l2Camera, ADeviceFileThatDisappearsIsMissingNotABlockedOpen) {
  skytrack::test::TempDir dir;
  const auto fifo = dir / "video9";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  SystemClock clock;
  EXPECT_EQ(open_camera("v4l2:" + fifo.string(), {}, clock).error().code, CameraErrc::open_failed);
  std::filesystem::remove(fifo);  // unplugged
  const auto cam = open_camera("v4l2:" + fifo.string(), {}, clock);
  ASSERT_FALSE(cam);
  EXPECT_EQ(cam.error().code, CameraErrc::missing_source);
}

TEST(V4l2Camera, RealDeviceDeliversIncreasingFrames) {
  const std::string device = "/dev/video0";
  if (!std::filesystem::exists(device)) GTEST_SKIP() << "skipped: no " << device << " on this machine";
  SystemClock clock;
  CameraOptions o;
  o.timeout_ms = 5000;
  auto cam = open_camera("v4l2:" + device, o, clock);
  ASSERT_TRUE(cam) << cam.error().message();
  std::uint64_t last = 0;
  skytrack::MonoTime last_time{};
  for (int i = 0; i < 5; ++i) {
    const auto f = (*cam)->read();
    ASSERT_TRUE(f) << f.error().message();
    EXPECT_GT(f->id, last);
    EXPECT_GT(f->capture_time, last_time);
    EXPECT_FALSE(f->image.empty());
    last = f->id;
    last_time = f->capture_time;
  }
}

}  // namespace
}  // namespace skytrack::camera
