#pragma once
// A live stream for the ground station's tests: the payload's own sender (skytrack::video::VideoStream, real
// GStreamer: x264enc → RTP/UDP with the SEI frame stamp) fed from a thread with frames numbered from
// `first_id`, a textured picture with a bright square that moves, until the feeder goes.
#include <atomic>
#include <memory>
#include <stdexcept>
#include <thread>

#include <opencv2/imgproc.hpp>

#include <skytrack/video/stream.hpp>

namespace skytrack::test {

class VideoFeeder {
 public:
  VideoFeeder(std::uint16_t port, cv::Size size, std::uint64_t first_id, double fps = 15) {
    video::VideoConfig c;
    c.enabled = true;
    c.udp_host = "127.0.0.1";
    c.udp_port = port;
    c.fps = fps;
    c.width_px = size.width;
    c.height_px = size.height;
    c.bitrate_kbps = 400;
    c.burn_in = false;
    auto s = video::VideoStream::open(c, size, clock_);
    if (!s) throw std::runtime_error("video stream: " + s.error());
    stream_ = std::move(*s);
    thread_ = std::jthread{[this, size, first_id, fps](std::stop_token stop) { feed(stop, size, first_id, fps); }};
  }
  ~VideoFeeder() {
    thread_.request_stop();
    if (thread_.joinable()) thread_.join();
  }
  VideoFeeder(const VideoFeeder&) = delete;
  VideoFeeder& operator=(const VideoFeeder&) = delete;
  [[nodiscard]] std::uint64_t last_id() const { return last_id_.load(); }

 private:
  void feed(const std::stop_token& stop, cv::Size size, std::uint64_t first_id, double fps) {
    cv::Mat ground(size, CV_8UC3);
    for (int y = 0; y < size.height; ++y) {
      for (int x = 0; x < size.width; ++x) {
        ground.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<std::uint8_t>(x * 255 / size.width),
                                               static_cast<std::uint8_t>(y * 255 / size.height),
                                               static_cast<std::uint8_t>(((x / 8 + y / 8) % 2) * 120));
      }
    }
    for (std::uint64_t id = first_id; !stop.stop_requested(); ++id) {
      camera::Frame f;
      f.id = id;
      f.capture_time = clock_.now();
      f.capture_wall = clock_.wall_now();
      f.image = ground.clone();
      const int side = size.height / 4;
      const int x = static_cast<int>(id * 3 % static_cast<std::uint64_t>(size.width - side));
      cv::rectangle(f.image, cv::Rect{x, size.height / 3, side, side}, cv::Scalar{255, 255, 255}, cv::FILLED);
      stream_->offer(f, {});
      last_id_ = id;
      std::this_thread::sleep_for(std::chrono::duration<double>{1.0 / fps});
    }
  }

  SystemClock clock_;
  std::unique_ptr<video::VideoStream> stream_;
  std::atomic<std::uint64_t> last_id_{0};
  std::jthread thread_;
};

}  // namespace skytrack::test
