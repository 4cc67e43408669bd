// Camera sources on real files: a video from Debian's opencv-doc, a video and an image sequence we
// write, a real frame folder (Car4) and a temporary one; their ends, loops and broken inputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <skytrack/camera/camera.hpp>
#include <skytrack/shared/clock.hpp>
#include <skytrack/test/paths.hpp>

namespace skytrack::camera {
namespace {

const char* const kVtest = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

CameraOptions fast() {
  CameraOptions o;
  o.pacing = Pacing::fast;
  o.timeout_ms = 5000;  // generous: the build machine is shared
  return o;
}

// Frame i is a flat colour that encodes i, so order and looping can be read back.
cv::Mat numbered(int i, cv::Size size = {64, 48}) {
  return {size, CV_8UC3, cv::Scalar(40.0 * i, 255 - 40.0 * i, 100)};
}
int number_of(const cv::Mat& m) { return cvRound(cv::mean(m)[0] / 40.0); }

TEST(FileCamera, ReadsDebiansSampleVideo) {
  if (!std::filesystem::exists(kVtest))
    GTEST_SKIP() << "skipped: " << kVtest << " absent (Debian package opencv-doc)";
  FakeClock clock;
  auto cam = open_camera(std::string{"file:"} + kVtest, fast(), clock);
  ASSERT_TRUE(cam) << cam.error().message();
  const auto info = (*cam)->info();
  EXPECT_EQ(info.kind, CameraKind::file);
  EXPECT_EQ(info.width_px, 768);
  EXPECT_EQ(info.height_px, 576);
  EXPECT_GT(info.fps, 0.0);
  skytrack::MonoTime last{};
  for (std::uint64_t i = 1; i <= 10; ++i) {
    const auto f = (*cam)->read();
    ASSERT_TRUE(f) << f.error().message();
    EXPECT_EQ(f->id, i);
    EXPECT_EQ(f->image.size(), cv::Size(768, 576));
    EXPECT_EQ(f->image.type(), CV_8UC3);
    if (i > 1) {
      EXPECT_NEAR(skytrack::seconds_between(last, f->capture_time), 1.0 / info.fps, 1e-6);
    }
    last = f->capture_time;
  }
}

TEST(FileCamera, WrittenVideoEndsThenLoops) {
  skytrack::test::TempDir dir;
  const auto path = (dir / "five.avi").string();
  {
    cv::VideoWriter w(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0,
                      cv::Size{64, 48});
    ASSERT_TRUE(w.isOpened()) << "cannot write a test video with FFmpeg";
    for (int i = 0; i < 5; ++i) w.write(numbered(i));
  }
  FakeClock clock;
  auto once = open_camera("file:" + path, fast(), clock);
  ASSERT_TRUE(once) << once.error().message();
  EXPECT_DOUBLE_EQ((*once)->info().fps, 10.0);
  for (int i = 0; i < 5; ++i) {
    const auto f = (*once)->read();
    ASSERT_TRUE(f) << f.error().message();
    EXPECT_EQ(number_of(f->image), i);
  }
  const auto end = (*once)->read();
  ASSERT_FALSE(end);
  EXPECT_EQ(end.error().code, CameraErrc::end_of_stream);
  EXPECT_NE(end.error().message().find(path), std::string::npos);

  auto looped = open_camera("file:" + path + "?loop=1", fast(), clock);
  ASSERT_TRUE(looped);
  for (int i = 0; i < 12; ++i) {
    const auto f = (*looped)->read();
    ASSERT_TRUE(f) << f.error().message();
    EXPECT_EQ(f->id, static_cast<std::uint64_t>(i + 1));
    EXPECT_EQ(number_of(f->image), i % 5) << "frame " << i;
  }
}

TEST(FileCamera, ImageSequencePattern) {
  skytrack::test::TempDir dir;
  for (int i = 0; i < 4; ++i) cv::imwrite((dir / cv::format("%03d.png", i)).string(), numbered(i));
  FakeClock clock;
  auto cam = open_camera("file:" + (dir / "%03d.png").string(), fast(), clock);
  ASSERT_TRUE(cam) << cam.error().message();
  for (int i = 0; i < 4; ++i) {
    const auto f = (*cam)->read();
    ASSERT_TRUE(f) << f.error().message();
    EXPECT_EQ(number_of(f->image), i);
  }
  EXPECT_FALSE((*cam)->read());
}

TEST(FileCamera, RealtimeWithAStoppedClockTimesOutInsteadOfHanging) {
  if (!std::filesystem::exists(kVtest))
    GTEST_SKIP() << "skipped: " << kVtest << " absent (Debian package opencv-doc)";
  FakeClock clock;
  CameraOptions o;
  o.timeout_ms = 1500;  // also FFmpeg's read timeout: generous on a loaded machine
  auto cam = open_camera(std::string{"file:"} + kVtest, o, clock);
  ASSERT_TRUE(cam);
  ASSERT_TRUE((*cam)->read());
  const auto f = (*cam)->read();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, CameraErrc::timeout);
  clock.advance(std::chrono::seconds{1});  // 1 s on: the frame due now, skipping the rest
  const auto later = (*cam)->read();
  ASSERT_TRUE(later) << later.error().message();
  EXPECT_EQ(later->id, static_cast<std::uint64_t>(std::floor((*cam)->info().fps)) + 1);
}

TEST(ImagesCamera, ReadsCar4InNameOrder) {
  SKYTRACK_REQUIRE_DATA(car4, "sequences/Car4/img");
  FakeClock clock;
  auto cam = open_camera("images:" + car4.string(), fast(), clock);
  ASSERT_TRUE(cam) << cam.error().message();
  EXPECT_EQ((*cam)->info().width_px, 360);
  EXPECT_EQ((*cam)->info().height_px, 240);
  EXPECT_DOUBLE_EQ((*cam)->info().fps, 30.0);
  const cv::Mat first_on_disk = cv::imread((car4 / "0001.jpg").string(), cv::IMREAD_COLOR);
  for (std::uint64_t i = 1; i <= 5; ++i) {
    const auto f = (*cam)->read();
    ASSERT_TRUE(f) << f.error().message();
    EXPECT_EQ(f->id, i);
    if (i == 1 && !first_on_disk.empty()) {
      EXPECT_EQ(cv::norm(f->image, first_on_disk, cv::NORM_INF), 0.0);
    }
  }
}

TEST(ImagesCamera, TemporaryFolderOrderEndLoopAndGrey) {
  skytrack::test::TempDir dir;
  // Written out of order, with a file that is not a frame.
  for (int i : {2, 0, 1}) cv::imwrite((dir / cv::format("frame_%02d.png", i)).string(), numbered(i));
  std::ofstream{dir / "notes.txt"} << "not a frame";
  FakeClock clock;
  auto cam = open_camera("images:" + dir.path().string() + "?fps=12", fast(), clock);
  ASSERT_TRUE(cam) << cam.error().message();
  EXPECT_DOUBLE_EQ((*cam)->info().fps, 12.0);
  for (int i = 0; i < 3; ++i) {
    const auto f = (*cam)->read();
    ASSERT_TRUE(f);
    EXPECT_EQ(number_of(f->image), i);
  }
  const auto end = (*cam)->read();
  ASSERT_FALSE(end);
  EXPECT_EQ(end.error().code, CameraErrc::end_of_stream);

  auto looped = open_camera("images:" + dir.path().string() + "?loop=1&grey=1", fast(), clock);
  ASSERT_TRUE(looped);
  for (int i = 0; i < 7; ++i) {
    const auto f = (*looped)->read();
    ASSERT_TRUE(f);
    EXPECT_EQ(f->image.type(), CV_8UC1);
    EXPECT_EQ(f->id, static_cast<std::uint64_t>(i + 1));
  }
}

TEST(ImagesCamera, BrokenFrameIsAReadErrorNamingTheFile) {
  skytrack::test::TempDir dir;
  cv::imwrite((dir / "a.png").string(), numbered(0));
  std::ofstream{dir / "b.jpg"} << "garbage, not a JPEG";
  FakeClock clock;
  auto cam = open_camera("images:" + dir.path().string(), fast(), clock);
  ASSERT_TRUE(cam);
  ASSERT_TRUE((*cam)->read());
  const auto f = (*cam)->read();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, CameraErrc::read_failed);
  EXPECT_NE(f.error().detail.find("b.jpg"), std::string::npos);
}

// A 33-byte PNG that claims 30000 x 30000 px: only its header, which is all a size check may read.
void write_png_header(const std::filesystem::path& path, std::uint32_t w, std::uint32_t h) {
  std::string b{"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR", 16};
  for (std::uint32_t v : {w, h})
    for (int i = 3; i >= 0; --i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  b.append("\x08\x02\0\0\0\0\0\0\0", 9);
  std::ofstream{path, std::ios::binary} << b;
}

// Each frame file is checked from its header before it is decoded: one claiming 30000 x 30000 px (2.7 GB
// in BGR) is refused naming the limit, first or later, and a later frame of another size is refused too
// (the tracker and the ring take one frame size for the camera's life).
TEST(ImagesCamera, AFrameFileOverTheLimitOrOfAnotherSizeIsRefusedFromItsHeader) {
  skytrack::test::TempDir dir;
  cv::imwrite((dir / "a.png").string(), numbered(0));
  cv::imwrite((dir / "b.png").string(), numbered(1, {32, 24}));
  write_png_header(dir / "c.png", 30000, 30000);
  FakeClock clock;
  auto cam = open_camera("images:" + dir.path().string(), fast(), clock);
  ASSERT_TRUE(cam) << cam.error().message();
  ASSERT_TRUE((*cam)->read());
  auto f = (*cam)->read();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, CameraErrc::read_failed);
  EXPECT_NE(f.error().detail.find("b.png: 32 x 24 px, the folder's first frame is 64 x 48"), std::string::npos)
      << f.error().detail;
  f = (*cam)->read();
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().detail.find("c.png: 30000 x 30000 px (PNG header): more than the limit of 4096 x 4096 px"),
            std::string::npos)
      << f.error().detail;

  skytrack::test::TempDir huge;
  write_png_header(huge / "a.png", 30000, 30000);
  auto refused = open_camera("images:" + huge.path().string(), fast(), clock);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, CameraErrc::open_failed);
  EXPECT_NE(refused.error().detail.find("30000 x 30000 px"), std::string::npos) << refused.error().detail;
}

TEST(CameraErrors, MissingEmptyOrUnreadableSourcesAreClearErrors) {
  skytrack::test::TempDir dir;
  std::ofstream{dir / "text.avi"} << "this is not a video";
  std::filesystem::create_directory(dir / "empty");
  FakeClock clock;
  struct Case {
    std::string uri;
    CameraErrc code;
    std::string names;
  };
  for (const Case& c :
       {Case{"file:/nonexistent/video.avi", CameraErrc::missing_source, "/nonexistent/video.avi"},
        Case{"file:" + (dir / "text.avi").string(), CameraErrc::open_failed, "text.avi"},
        Case{"file:" + dir.path().string(), CameraErrc::open_failed, "not a regular file"},
        Case{"file:/nonexistent/%04d.jpg", CameraErrc::missing_source, "/nonexistent"},
        Case{"images:/nonexistent/img", CameraErrc::missing_source, "/nonexistent/img"},
        Case{"images:" + (dir / "empty").string(), CameraErrc::no_frames, "no .jpg"},
        Case{"images:" + (dir / "text.avi").string(), CameraErrc::open_failed, "not a folder"},
        Case{"crop:images:/nonexistent/img", CameraErrc::missing_source, "/nonexistent/img"},
        Case{"gopro:1", CameraErrc::unknown_scheme, "gopro"}}) {
    const auto cam = open_camera(c.uri, fast(), clock);
    ASSERT_FALSE(cam) << c.uri << " opened";
    EXPECT_EQ(cam.error().code, c.code) << cam.error().message();
    EXPECT_EQ(cam.error().uri, c.uri);
    EXPECT_NE(cam.error().message().find(c.names), std::string::npos) << cam.error().message();
  }
}

}  // namespace
}  // namespace skytrack::camera
