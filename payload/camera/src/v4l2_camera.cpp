// v4l2: camera: OpenCV's V4L2 backend named explicitly (never the GStreamer fallback, which can hang
// in open). A capture thread keeps the newest frame; read() waits for a newer one at most timeout_ms,
// so a camera that stops delivering yields a timeout error instead of blocking the frame loop.
//
// When the device fails (three failed grabs in a row: unplugged, driver error), the thread ends and
// read() says so once (read_failed); each later read() tries the device again from the start (is it
// there, is it a character device, does V4L2 open it) and fails with why it could not. It never spins:
// the caller paces the retries (the frame loop backs off, camera_backoff.hpp).
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <thread>

#include "cameras.hpp"

namespace skytrack::camera::detail {
namespace {

std::string kind_of(std::filesystem::file_type t) {
  switch (t) {
    case std::filesystem::file_type::regular: return "a regular file";
    case std::filesystem::file_type::directory: return "a directory";
    case std::filesystem::file_type::fifo: return "a FIFO";
    case std::filesystem::file_type::socket: return "a socket";
    case std::filesystem::file_type::block: return "a block device";
    default: return "not a device";
  }
}

// Checks before OpenCV sees the path: opening a FIFO would block, and a missing device deserves
// its own error.
expected<cv::VideoCapture, CameraError> open_device(const std::string& uri, const std::string& device,
                                                    const CameraOptions& options) {
  std::error_code ec;
  const auto st = std::filesystem::status(device, ec);
  if (!std::filesystem::exists(st)) {
    return unexpected(CameraError{CameraErrc::missing_source, uri, "no device " + device});
  }
  if (!std::filesystem::is_character_file(st)) {
    return unexpected(CameraError{CameraErrc::open_failed, uri,
                                  device + " is " + kind_of(st.type()) + ", not a character device"});
  }
  cv::VideoCapture cap;
  if (!cap.open(device, cv::CAP_V4L2) || !cap.isOpened()) {
    return unexpected(CameraError{CameraErrc::open_failed, uri, "V4L2 cannot open " + device});
  }
  if (options.fps > 0) cap.set(cv::CAP_PROP_FPS, options.fps);
  return cap;
}

class V4l2Camera final : public Camera {
 public:
  V4l2Camera(std::string uri, std::string device, cv::VideoCapture cap, const CameraOptions& o, const Clock& clock)
      : uri_{std::move(uri)}, device_{std::move(device)}, options_{o}, cap_{std::move(cap)}, clock_{clock} {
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
    if (worker_.joinable()) worker_.join();  // bounded by the backend's own select() timeout
  }

  expected<Frame, CameraError> read() override {
    if (gave_up_) {
      if (auto again = restart(); !again) return unexpected(again.error());
    }
    std::unique_lock lock{mutex_};
    const bool fresh = changed_.wait_for(lock, std::chrono::milliseconds{options_.timeout_ms},
                                         [&] { return count_ > delivered_ || failed_; });
    if (failed_ && count_ <= delivered_) {
      gave_up_ = true;  // the capture thread has ended; the next read() opens the device anew
      return unexpected(CameraError{CameraErrc::read_failed, uri_, "the device stopped delivering frames"});
    }
    if (!fresh) {
      return unexpected(
          CameraError{CameraErrc::timeout, uri_, "no frame within " + std::to_string(options_.timeout_ms) + " ms"});
    }
    delivered_ = count_;
    Frame f{count_, latest_time_, latest_wall_, latest_};
    latest_ = cv::Mat{};
    lock.unlock();
    if (options_.grey && f.image.channels() == 3) cv::cvtColor(f.image, f.image, cv::COLOR_BGR2GRAY);
    return f;
  }

  CameraInfo info() const override { return info_; }

 private:
  // On the caller's thread, with the capture thread ended.
  expected<void, CameraError> restart() {
    if (worker_.joinable()) worker_.join();
    cap_.release();
    auto cap = open_device(uri_, device_, options_);
    if (!cap) return unexpected(cap.error());
    cap_ = std::move(*cap);
    {
      std::lock_guard lock{mutex_};
      failed_ = false;
    }
    gave_up_ = false;
    worker_ = std::thread{[this] { run(); }};
    return {};
  }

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
        ++count_;  // ids keep increasing across a reopen
      } else if (++failures >= 3) {
        failed_ = true;
        changed_.notify_all();
        return;
      }
      changed_.notify_all();
    }
  }

  std::string uri_;
  std::string device_;
  CameraOptions options_;
  cv::VideoCapture cap_;  // the worker's while it runs; the caller's in restart()
  const Clock& clock_;
  CameraInfo info_;
  bool gave_up_ = false;  // the caller's: the worker has ended after a failure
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
  auto cap = open_device(uri, device, options);
  if (!cap) return unexpected(cap.error());
  return std::unique_ptr<Camera>{
      std::make_unique<V4l2Camera>(std::move(uri), device, std::move(*cap), options, clock)};
}

}  // namespace skytrack::camera::detail
