// The payload's video stream (skytrack::video) decoded by the receiver (skytrack::videolink), both real
// GStreamer pipelines over 127.0.0.1: frame ids and pictures arrive together, at the configured rate, with the
// box burned in or not, over RTP/UDP and RTSP; an encoder that falls behind makes offer() drop, not wait.
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include <opencv2/imgproc.hpp>

#include <skytrack/test/ports.hpp>
#include <skytrack/video/stream.hpp>
#include <skytrack/videolink/receiver.hpp>

namespace skytrack {
namespace {

using namespace std::chrono_literals;

std::uint16_t free_tcp_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  (void)bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  (void)getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  close(fd);
  return ntohs(a.sin_port);
}

// Frame `id`: a flat grey whose level changes a lot from one pushed frame to the next, so a picture handed
// out with the wrong stamp shows.
int grey_of(std::uint64_t id) { return static_cast<int>((id * 37) % 200) + 28; }

camera::Frame make_frame(std::uint64_t id, MonoTime t0, double camera_fps, cv::Size size) {
  camera::Frame f;
  f.id = id;
  const auto dt = std::chrono::duration_cast<MonoTime::duration>(std::chrono::duration<double>{(id - 1) / camera_fps});
  f.capture_time = t0 + dt;
  f.capture_wall = std::chrono::system_clock::now();
  f.image = cv::Mat(size, CV_8UC3, cv::Scalar::all(grey_of(id)));
  return f;
}

video::VideoConfig udp_config(std::uint16_t port) {
  video::VideoConfig c;
  c.enabled = true;
  c.udp_port = port;
  c.fps = 10;
  c.width_px = 320;
  c.height_px = 240;
  c.bitrate_kbps = 800;
  c.burn_in = false;
  return c;
}

// Offers camera frames at `camera_fps` of capture time (paced a little in real time so the encoder keeps up)
// until `enough` says stop or `max_frames` were offered.
void feed(video::VideoStream& s, double camera_fps, cv::Size size, int max_frames, const std::function<bool()>& enough,
          const video::Overlay& overlay = {}) {
  const MonoTime t0 = std::chrono::steady_clock::now();
  for (int i = 1; i <= max_frames && !enough(); ++i) {
    s.offer(make_frame(static_cast<std::uint64_t>(i), t0, camera_fps, size), overlay);
    std::this_thread::sleep_for(10ms);
  }
}

// Up to `want` frames; gives up after `patience` without one (rtspsrc waits 5 s for RTP over UDP before it
// asks for the interleaved TCP transport, so an RTSP viewer's first frame may take longer than that).
std::vector<videolink::DecodedFrame> receive(videolink::VideoReceiver& r, std::size_t want, std::atomic<bool>& done,
                                             std::chrono::milliseconds patience = 5s) {
  std::vector<videolink::DecodedFrame> got;
  for (int idle = 0; got.size() < want && idle < patience / 100ms;) {
    auto f = r.next(100ms);
    if (!f) {
      ++idle;
      continue;
    }
    idle = 0;
    got.push_back(std::move(*f));
  }
  done = true;
  return got;
}

TEST(VideoStream, UdpFramesDecodeWithTheirIdsAtTheConfiguredRate) {
  SystemClock clock;
  const auto port = test::free_udp_port();
  auto rx = videolink::VideoReceiver::open({"udp://127.0.0.1:" + std::to_string(port)}, clock);
  ASSERT_TRUE(rx) << rx.error();
  auto tx = video::VideoStream::open(udp_config(port), {640, 480}, clock);
  ASSERT_TRUE(tx) << tx.error();
  std::atomic<bool> done{false};
  std::vector<videolink::DecodedFrame> got;
  std::thread reader{[&] { got = receive(**rx, 25, done); }};
  feed(**tx, 30.0, {640, 480}, 300, [&] { return done.load(); });
  reader.join();

  ASSERT_GE(got.size(), 20U) << (*rx)->error();
  std::vector<std::uint64_t> ids;
  for (const auto& f : got) {
    ASSERT_TRUE(f.stamp.has_value()) << "a decoded picture without its frame stamp";
    EXPECT_EQ(f.image.size(), cv::Size(320, 240));
    // The picture is the frame the stamp names (flat grey of that id, give or take the codec).
    EXPECT_NEAR(cv::mean(f.image)[0], grey_of(f.stamp->frame_id), 6.0) << "frame " << f.stamp->frame_id;
    ids.push_back(f.stamp->frame_id);
  }
  // 30 fps offered, 10 fps configured: every third camera frame, in order.
  int thirds = 0;
  for (std::size_t i = 1; i < ids.size(); ++i) {
    ASSERT_GT(ids[i], ids[i - 1]);
    thirds += ids[i] - ids[i - 1] == 3 ? 1 : 0;
  }
  EXPECT_GE(thirds, static_cast<int>(ids.size()) - 3) << "frames skipped beyond the rate decimation";
  const auto s = (*tx)->stats();
  EXPECT_GE(s.skipped_rate, s.pushed) << "30 fps into a 10 fps stream skips two of three";
}

TEST(VideoStream, BurnInDrawsTheTrackBoxOnlyWhenAsked) {
  SystemClock clock;
  for (const bool burn : {true, false}) {
    const auto port = test::free_udp_port();
    auto rx = videolink::VideoReceiver::open({"udp://127.0.0.1:" + std::to_string(port)}, clock);
    ASSERT_TRUE(rx) << rx.error();
    auto cfg = udp_config(port);
    cfg.burn_in = burn;
    cfg.width_px = 640;
    cfg.height_px = 480;
    auto tx = video::VideoStream::open(cfg, {640, 480}, clock);
    ASSERT_TRUE(tx) << tx.error();
    video::Overlay o;
    o.box = cv::Rect2d{200, 150, 120, 90};
    o.found = true;
    std::atomic<bool> done{false};
    std::vector<videolink::DecodedFrame> got;
    std::thread reader{[&] { got = receive(**rx, 5, done); }};
    feed(**tx, 10.0, {640, 480}, 200, [&] { return done.load(); }, o);
    reader.join();
    ASSERT_FALSE(got.empty());
    const cv::Mat& img = got.back().image;
    // The box's left edge, and a point inside it: green only on the edge, and only with burn-in.
    const auto edge = img.at<cv::Vec3b>(200, 201);
    const auto inside = img.at<cv::Vec3b>(195, 260);
    const bool green_edge = edge[1] > edge[2] + 60 && edge[1] > edge[0] + 60;
    EXPECT_EQ(green_edge, burn) << "burn_in " << burn << ": edge pixel " << edge;
    EXPECT_LT(std::abs(inside[1] - inside[2]), 30) << "inside the box stays the frame's grey";
  }
}

TEST(VideoStream, RtspServerPlaysToAViewer) {
  SystemClock clock;
  auto cfg = udp_config(0);
  cfg.udp_port = 5600;
  cfg.transport = video::Transport::rtsp;
  cfg.rtsp_address = "127.0.0.1";
  cfg.rtsp_port = free_tcp_port();
  auto tx = video::VideoStream::open(cfg, {640, 480}, clock);
  ASSERT_TRUE(tx) << tx.error();
  std::atomic<bool> done{false};
  std::thread feeder{[&] { feed(**tx, 10.0, {640, 480}, 3000, [&] { return done.load(); }); }};
  auto rx = videolink::VideoReceiver::open({(*tx)->uri()}, clock);
  if (!rx) {
    done = true;
    feeder.join();
  }
  ASSERT_TRUE(rx) << rx.error();
  const auto got = receive(**rx, 8, done, 15s);
  done = true;
  feeder.join();
  ASSERT_GE(got.size(), 8U) << (*rx)->error();
  for (const auto& f : got) {
    ASSERT_TRUE(f.stamp.has_value());
    EXPECT_NEAR(cv::mean(f.image)[0], grey_of(f.stamp->frame_id), 6.0);
  }
  EXPECT_GE((*tx)->stats().viewers, 1U);
}

TEST(VideoStream, AnEncoderThatFallsBehindDropsInsteadOfWaiting) {
  SystemClock clock;
  auto cfg = udp_config(test::free_udp_port());  // nobody listens: udpsink sends into the void
  cfg.width_px = 1920;
  cfg.height_px = 1080;
  cfg.fps = 60;
  auto tx = video::VideoStream::open(cfg, {1920, 1080}, clock);
  ASSERT_TRUE(tx) << tx.error();
  // 200 frames of 60 fps capture time offered back to back (microseconds apart in real time): the
  // worker and the encoder cannot take them all, so offer() must replace and drop.
  const MonoTime t0 = std::chrono::steady_clock::now();
  auto frame = make_frame(1, t0, 60.0, {1920, 1080});
  for (std::uint64_t i = 1; i <= 200; ++i) {  // one picture shared by all (as a camera's frames share nothing
    frame.id = i;                              // with the stream, the pixels are never written)
    frame.capture_time = t0 + std::chrono::microseconds{16667 * static_cast<std::int64_t>(i - 1)};
    (*tx)->offer(frame, {});
  }
  const auto s = (*tx)->stats();
  EXPECT_EQ(s.offered, 200U);
  EXPECT_EQ(s.skipped_rate, 0U) << "60 fps offered into a 60 fps stream";
  EXPECT_GT(s.dropped_busy, 0U) << "pushed " << s.pushed;
}

}  // namespace
}  // namespace skytrack
