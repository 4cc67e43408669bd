#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "skytrack/gcs/session/session_writer.hpp"
#include "skytrack/test/paths.hpp"

namespace skytrack::gcs {
namespace {

using skytrack::test::slurp;

// HEARTBEAT sys=1 comp=154 (mavlink-and-gcs.md 1.3), unsigned and signed.
const std::vector<std::uint8_t> kHeartbeat{0xfd, 0x09, 0x00, 0x00, 0x00, 0x01, 0x9a, 0x00, 0x00, 0x00, 0x00,
                                           0x00, 0x00, 0x00, 0x1a, 0x08, 0x00, 0x04, 0x03, 0x1a, 0xcf};
const std::vector<std::uint8_t> kSignedHeartbeat{
    0xfd, 0x09, 0x01, 0x00, 0x00, 0x01, 0x9a, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1a, 0x08, 0x00,
    0x04, 0x03, 0xfd, 0x37, 0x01, 0x00, 0xb0, 0x07, 0x95, 0xb4, 0x1c, 0x82, 0x53, 0x81, 0xd0, 0x71, 0xc5};

std::vector<std::uint8_t> jpeg_of(int w, int h) {
  cv::Mat img(h, w, CV_8UC3, cv::Scalar{40, 90, 140});
  std::vector<std::uint8_t> out;
  EXPECT_TRUE(cv::imencode(".jpg", img, out));
  return out;
}

TEST(SessionWriter, WritesTheFourKindsOfFile) {
  skytrack::test::TempDir dir;
  const WallTime t{std::chrono::microseconds{1765690801123456}};
  {
    SessionWriter s{dir / "s1"};
    s.record_mavlink(kHeartbeat, t);
    s.record_event("link up", t);
    TelemetryRow row;
    row.time_unix_us = 42;
    row.frame_id = 7;
    row.state = "TRACKING";
    s.record_telemetry(row);
    FrameOverlay o;
    o.track_box = PixelRect{10, 10, 20, 20};
    o.search_window = PixelRect{0, 0, 60, 50};
    s.record_image(7, jpeg_of(80, 60), o);
    EXPECT_FALSE(s.take_error().has_value());
    EXPECT_EQ(s.tlog_records(), 1u);
  }
  const std::string tlog = slurp(dir / "s1" / "session.tlog");
  ASSERT_EQ(tlog.size(), 8 + kHeartbeat.size());
  std::uint64_t us = 0;
  for (int i = 0; i < 8; ++i) us = (us << 8) | static_cast<std::uint8_t>(tlog[static_cast<std::size_t>(i)]);
  EXPECT_EQ(us, 1765690801123456u);  // big-endian µs
  EXPECT_EQ(std::memcmp(tlog.data() + 8, kHeartbeat.data(), kHeartbeat.size()), 0);

  const std::string csv = slurp(dir / "s1" / "telemetry.csv");
  EXPECT_EQ(csv.rfind(TelemetryRow::csv_header(), 0), 0u);
  EXPECT_NE(csv.find("42,7,TRACKING,"), std::string::npos);
  EXPECT_NE(slurp(dir / "s1" / "events.log").find("Z link up\n"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "s1" / "frames" / "00000007.jpg"));
  const cv::Mat png = cv::imread((dir / "s1" / "frames" / "00000007.png").string());
  ASSERT_FALSE(png.empty());
  EXPECT_EQ(png.at<cv::Vec3b>(10, 15), (cv::Vec3b{0, 0, 255}));  // red track box edge
}

TEST(SessionWriter, StripsSignaturesFromTheLog) {
  skytrack::test::TempDir dir;
  {
    SessionWriter s{dir / "s"};
    s.record_mavlink(kSignedHeartbeat, WallTime{});
  }
  const std::string tlog = slurp(dir / "s" / "session.tlog");
  ASSERT_EQ(tlog.size(), 8 + kSignedHeartbeat.size() - 13);
  EXPECT_EQ(tlog[8 + 2], 0) << "signed flag must be cleared";
}

TEST(SessionWriter, UnwritableFolderIsReportedOnceAndNothingThrows) {
  skytrack::test::TempDir dir;
  std::ofstream{dir / "plain-file"} << "x";
  SessionWriter s{dir / "plain-file" / "session"};  // a folder under a regular file cannot exist
  for (int i = 0; i < 50; ++i) {
    s.record_mavlink(kHeartbeat, WallTime{});
    s.record_event("x", WallTime{});
  }
  auto err = s.take_error();
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->find("plain-file"), std::string::npos) << *err;
  EXPECT_FALSE(s.take_error().has_value()) << "reported twice";
  EXPECT_GE(s.failed_writes(), 50u);
}

TEST(SessionWriter, FullDiskIsReportedOnce) {
  skytrack::test::TempDir dir;
  std::filesystem::create_directories(dir / "s");
  std::filesystem::create_symlink("/dev/full", dir / "s" / "session.tlog");
  SessionWriter s{dir / "s"};
  for (int i = 0; i < 20; ++i) s.record_mavlink(kHeartbeat, WallTime{});
  s.record_event("still logging events", WallTime{});
  auto err = s.take_error();
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->find("No space left"), std::string::npos) << *err;
  EXPECT_FALSE(s.take_error().has_value());
  EXPECT_NE(slurp(dir / "s" / "events.log").find("still logging events"), std::string::npos);
}

TEST(SessionWriter, UndecodableImageIsAnErrorNotACrash) {
  skytrack::test::TempDir dir;
  SessionWriter s{dir / "s"};
  const std::vector<std::uint8_t> junk{1, 2, 3, 4};
  s.record_image(3, junk, {});
  auto err = s.take_error();
  ASSERT_TRUE(err.has_value());
  EXPECT_NE(err->find("frame 3"), std::string::npos);
}

TEST(SessionWriter, FolderNamesAreUnique) {
  skytrack::test::TempDir dir;
  const WallTime t{std::chrono::seconds{1765690801}};
  const auto a = SessionWriter::new_folder(dir.path(), t, "run");
  std::filesystem::create_directories(a);
  const auto b = SessionWriter::new_folder(dir.path(), t, "run");
  EXPECT_NE(a, b);
  EXPECT_EQ(a.filename().string(), "20251214-054001-run");
  EXPECT_EQ(SessionWriter::iso_time(WallTime{std::chrono::milliseconds{1765690801123}}),
            "2025-12-14T05:40:01.123Z");
}

}  // namespace
}  // namespace skytrack::gcs
