// v4l2: camera: OpenCV's V4L2 backend named explicitly (never the GStreamer fallback, which can hang
// in open). A capture thread keeps the newest frame; read() waits for a newer one at most timeout_ms,
// so a camera that stops delivering yields a timeout error instead of blocking the frame loop.
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "cameras.hpp"

namespace skytrack::camera::detail {
namespace {

class V4l2Camera final : public Camera {
 public:
  V4l2Camera(std::string uri, cv::VideoCapture cap, const CameraOptions& o, const Clock& clock)
      : uri_{std::move(uri)}, cap_{std::move(cap)}, clock_{clock}, timeout_ms_{o.timeout_ms}, grey_{o.grey} {
    info_ = {CameraKind::v4l2,
             uri_,
             static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_WIDTH)),
             static_cast<int>(cap_.get(cv::CAP_PROP_FRAME_HEIGHT)),
             cap_.get(cv::CAP_PROP_FPS),
             0.0};
    worker_ = std::thread{[this] { run(); }};
  }
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;
  ~V4l2Camera() override {
    {
      std::lock_guard lock{mutex_};
      stop_ = true;
    }
    worker_.join();  // bounded by the backend's own select() timeout
  }

  expected<Frame, CameraError> read() override {
    std::unique_lock lock{mutex_};
    const bool fresh = changed_.wait_for(lock, std::chrono::milliseconds{timeout_ms_},
                                         [&] { return count_ > delivered_ || failed_; });
    if (failed_ && count_ <= delivered_) {
      return unexpected(CameraError{CameraErrc::read_failed, uri_, "the device stopped delivering frames"});
    }
    if (!fresh) {
      return unexpected(
          CameraError{CameraErrc::timeout, uri_, "no frame within " + std::to_string(timeout_ms_) + " ms"});
    }
    delivered_ = count_;
    Frame f{count_, latest_time_, latest_wall_, latest_};
    latest_ = cv::Mat{};
    lock.unlock();
    if (grey_ && f.image.channels() == 3) cv::cvtColor(f.image, f.image, cv::COLOR_BGR2GRAY);
    return f;
  }

  CameraInfo info() const override { return info_; }

 private:
  void run() {
    int failures = 0;
    while (true) {
      {
        std::lock_guard lock{mutex_};
        if (stop_) return;
      }
      cv::Mat image;
      const bool ok = cap_.read(image) && !image.empty();
      std::lock_guard lock{mutex_};
      if (ok) {
        failures = 0;
        latest_ = std::move(image);
        latest_time_ = clock_.now();
        latest_wall_ = clock_.wall_now();
        ++count_;
      } else if (++failures >= 3) {
        failed_ = true;
        changed_.notify_all();
        return;
      }
      changed_.notify_all();
    }
  }

  std::string uri_;
  cv::VideoCapture cap_;  // used by the worker only, after construction
  const Clock& clock_;
  int timeout_ms_;
  bool grey_;
  CameraInfo info_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool stop_ = false;
  bool failed_ = false;
  cv::Mat latest_;
  MonoTime latest_time_{};
  WallTime latest_wall_{};
  std::uint64_t count_ = 0;
  std::uint64_t delivered_ = 0;
  std::thread worker_;
};

}  // namespace

expected<std::unique_ptr<Camera>, CameraError> make_v4l2_camera(std::string uri, const std::string& device,
                                                                const CameraOptions& options,
                                                                const Clock& clock) {
  std::error_code ec;
  if (!std::filesystem::exists(device, ec)) {
    return unexpected(CameraError{CameraErrc::missing_source, uri, "no device " + device});
  }
  if (!std::filesystem::is_character_file(device, ec)) {
    return unexpected(CameraError{CameraErrc::open_failed, uri, device + " is not a character device"});
  }
  cv::VideoCapture cap;
  if (!cap.open(device, cv::CAP_V4L2) || !cap.isOpened()) {
    return unexpected(CameraError{CameraErrc::open_failed, uri, "V4L2 cannot open " + device});
  }
  if (options.fps > 0) cap.set(cv::CAP_PROP_FPS, options.fps);
  return std::unique_ptr<Camera>{
      std::make_unique<V4l2Camera>(std::move(uri), std::move(cap), options, clock)};
}

}  // namespace skytrack::camera::detail
